#include "cell/frame.h"

namespace cb {

bool Frame::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  std::string cam_why;
  if (!camera.IsValid(&cam_why)) return fail("camera: " + cam_why);
  if (depth.empty()) return fail("depth is empty");
  if (depth.type() != CV_32FC1) return fail("depth must be CV_32F (metres)");
  const std::string cam_size = std::to_string(camera.width) + "x" + std::to_string(camera.height);
  if (depth.cols != camera.width || depth.rows != camera.height)
    return fail("depth is " + std::to_string(depth.cols) + "x" + std::to_string(depth.rows) +
                " but the camera is " + cam_size);
  if (!mask.empty() && (mask.type() != CV_8UC1 || mask.size() != depth.size()))
    return fail("mask must be CV_8U of the depth's size");
  if (!rgb.empty() && (rgb.type() != CV_8UC3 || rgb.size() != depth.size()))
    return fail("rgb must be CV_8UC3 of the depth's size");
  std::string noise_why;
  if (!noise.IsValid(&noise_why)) return fail(noise_why);
  return true;
}

}  // namespace cb
