#pragma once
// Point clouds as binary little-endian PLY: float x, y, z [m] and optional uchar red, green, blue.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "cell/frame.h"

namespace cb::io {

struct PointCloud {
  std::vector<Eigen::Vector3f> points;                ///< [m]
  std::vector<std::array<uint8_t, 3>> colors;         ///< RGB, empty or one per point
};

/// The frame's valid depth pixels (inside the mask when it is non-empty) as points in the world
/// frame, coloured from the frame's RGB when present.
PointCloud FrameToWorldCloud(const Frame& frame);

/// Writes a cloud. Throws cb::Error naming the file when it cannot be written.
void WritePly(const std::string& path, const PointCloud& cloud);
/// Reads a PLY written by WritePly (binary little endian, float xyz, optional uchar rgb).
/// Truncated files and unsupported headers throw cb::Error naming the file and the problem.
PointCloud ReadPly(const std::string& path);

}  // namespace cb::io
