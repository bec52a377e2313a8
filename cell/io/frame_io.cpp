#include "cell/io/frame_io.h"

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "cell/error.h"
#include "cell/io/camera_yaml.h"
#include "cell/io/depth_png.h"
#include "cell/io/ply.h"

namespace cb::io {

namespace fs = std::filesystem;

void SaveFrame(const std::string& dir, const Frame& frame, bool write_cloud) {
  std::string why;
  if (!frame.IsValid(&why)) throw Error(dir + ": refusing to save an invalid frame: " + why);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error(dir + ": cannot create folder: " + ec.message());
  const fs::path d(dir);
  WriteDepthPng16((d / FrameFiles::kDepth).string(), frame.depth);
  WriteCameraYaml((d / FrameFiles::kCamera).string(), frame.camera);
  if (!frame.mask.empty()) WriteMaskPng((d / FrameFiles::kMask).string(), frame.mask);
  if (!frame.rgb.empty() && !cv::imwrite((d / FrameFiles::kRgb).string(), frame.rgb))
    throw Error((d / FrameFiles::kRgb).string() + ": cannot write PNG");
  if (write_cloud) WritePly((d / FrameFiles::kCloud).string(), FrameToWorldCloud(frame));
}

Frame LoadFrame(const std::string& depth_png, const std::string& camera_yaml,
                const std::string& mask_png) {
  Frame f;
  f.camera = ReadCameraYaml(camera_yaml);
  f.depth = ReadDepthPng16(depth_png);
  if (f.depth.cols != f.camera.width || f.depth.rows != f.camera.height)
    throw Error(depth_png + ": depth is " + std::to_string(f.depth.cols) + "x" +
                std::to_string(f.depth.rows) + " but camera file " + camera_yaml + " says " +
                std::to_string(f.camera.width) + "x" + std::to_string(f.camera.height));
  if (!mask_png.empty()) {
    f.mask = ReadMaskPng(mask_png);
    if (f.mask.size() != f.depth.size())
      throw Error(mask_png + ": mask is " + std::to_string(f.mask.cols) + "x" +
                  std::to_string(f.mask.rows) + " but the depth map " + depth_png + " is " +
                  std::to_string(f.depth.cols) + "x" + std::to_string(f.depth.rows));
  }
  return f;
}

Frame LoadFrameDir(const std::string& dir) {
  const fs::path d(dir);
  const fs::path mask = d / FrameFiles::kMask;
  Frame f = LoadFrame((d / FrameFiles::kDepth).string(), (d / FrameFiles::kCamera).string(),
                      fs::exists(mask) ? mask.string() : "");
  const fs::path rgb = d / FrameFiles::kRgb;
  if (fs::exists(rgb)) {
    f.rgb = cv::imread(rgb.string(), cv::IMREAD_COLOR);
    if (f.rgb.size() != f.depth.size()) throw Error(rgb.string() + ": size differs from depth");
  }
  return f;
}

}  // namespace cb::io
