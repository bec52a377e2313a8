#pragma once
// A whole Frame on disk: depth PNG16 + camera YAML (+ mask PNG, RGB PNG, PLY cloud).

#include <string>

#include "cell/frame.h"

namespace cb::io {

/// File names written by SaveFrame inside its folder.
struct FrameFiles {
  static constexpr const char* kDepth = "depth.png";
  static constexpr const char* kMask = "mask.png";
  static constexpr const char* kRgb = "rgb.png";
  static constexpr const char* kCamera = "camera.yaml";
  static constexpr const char* kCloud = "cloud.ply";
};

/// Writes depth.png, camera.yaml, mask.png (if any), rgb.png (if any) and cloud.ply into `dir`
/// (created if missing). Throws cb::Error naming the file on failure.
void SaveFrame(const std::string& dir, const Frame& frame, bool write_cloud = true);

/// Loads a frame from a depth PNG16 and a camera YAML, with an optional mask PNG ("" = none).
/// Throws cb::Error naming the file when a size disagrees with the camera.
Frame LoadFrame(const std::string& depth_png, const std::string& camera_yaml,
                const std::string& mask_png = "");

/// Loads a folder written by SaveFrame (mask and RGB when present).
Frame LoadFrameDir(const std::string& dir);

}  // namespace cb::io
