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

  /// An axis-aligned box centred at `centre` with full extents `size` (12 triangles, outward
  /// counter-clockwise winding). Each face has its own 4 vertices (24 in all) so that per-vertex
  /// normals stay those of the faces.
  static TriangleMesh Box(const Eigen::Vector3f& centre, const Eigen::Vector3f& size,
                          MeshLabel label);

  /// A regular grid of nx x ny nodes spanning size_x x size_y in the plane z = 0, centred at the
  /// origin; node (i, j) (i along x) is vertex j * nx + i; 2 (nx - 1)(ny - 1) triangles. This is
  /// the topology of the thesis's 54 x 45-particle cloth (3.3, Fig. 3.3). Empty when nx or ny < 2.
  static TriangleMesh Grid(int nx, int ny, float size_x, float size_y, MeshLabel label);
};

}  // namespace cb::sim
