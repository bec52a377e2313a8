// Fuzzes depth and mask PNG loading (cell/io/depth_png.h) and LoadFrame (cell/io/frame_io.h).
// An input is a depth PNG followed by a mask PNG: it is split at the second PNG signature
// (no second signature: no mask). Only cb::Error may leave the readers.

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "cell/error.h"
#include "cell/io/camera_yaml.h"
#include "cell/io/depth_png.h"
#include "cell/io/frame_io.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  static const std::string_view kSignature("\x89PNG\r\n\x1a\n", 8);
  const size_t split = size > 8 ? all.find(kSignature, 8) : std::string_view::npos;
  const size_t depth_size = split == std::string_view::npos ? size : split;
  const std::string depth = cb::fuzz::WriteTemp("depth.png", data, depth_size);
  const std::string mask =
      cb::fuzz::WriteTemp("mask.png", data + depth_size, size - depth_size);
  cv::Mat d;
  try {
    d = cb::io::ReadDepthPng16(depth);
  } catch (const cb::Error&) {
  }
  try {
    cb::io::ReadMaskPng(mask);
  } catch (const cb::Error&) {
  }
  if (d.empty()) return 0;
  // a camera of the depth map's size, so that LoadFrame reaches the mask checks
  static std::string camera;
  static cv::Size camera_size;
  if (camera.empty() || camera_size != d.size()) {
    camera = cb::fuzz::TempDir() + "/camera.yaml";
    cb::io::WriteCameraYaml(camera, cb::CameraModel::DefaultOverhead(d.cols, d.rows));
    camera_size = d.size();
  }
  try {
    cb::io::LoadFrame(depth, camera, depth_size < size ? mask : "");
  } catch (const cb::Error&) {
  }
  return 0;
}
