#pragma once
// Renderer-facing geometry: plain triangle meshes with a label, no physics types.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace cb::sim {

/// What a mesh is, for the mask and the colours of the shaded image.
enum class MeshLabel : uint8_t { kTable = 1, kCloth = 2, kRobot = 3, kOther = 4 };

/// A triangle mesh in the world frame [m].
struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<std::array<uint32_t, 3>> triangles;
  MeshLabel label = MeshLabel::kOther;
  std::array<uint8_t, 3> color{200, 200, 200};  ///< RGB for the shaded image

  /// An axis-aligned box centred at `centre` with full extents `size` (12 triangles).
  static TriangleMesh Box(const Eigen::Vector3f& centre, const Eigen::Vector3f& size,
                          MeshLabel label);
};

}  // namespace cb::sim
