#include "sim/render/triangle_mesh.h"

namespace cb::sim {

TriangleMesh TriangleMesh::Box(const Eigen::Vector3f& centre, const Eigen::Vector3f& size,
                               MeshLabel label) {
  TriangleMesh m;
  m.label = label;
  const Eigen::Vector3f h = 0.5f * size;
  // One face per (axis, sign): corners ordered counter-clockwise seen from outside, so that
  // (b - a) x (c - a) points along the outward normal.
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign = -1; sign <= 1; sign += 2) {
      const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
      // With s = +1, (a1, a2, axis) is a right-handed cycle, so walking +a1 then +a2 turns
      // counter-clockwise about +axis; for s = -1 swap the walk.
      const Eigen::Vector2f corners[4] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
      const auto base = static_cast<uint32_t>(m.vertices.size());
      for (int k = 0; k < 4; ++k) {
        Eigen::Vector3f p;
        p[axis] = sign * h[axis];
        const Eigen::Vector2f c = sign > 0 ? corners[k] : corners[3 - k];
        p[a1] = c.x() * h[a1];
        p[a2] = c.y() * h[a2];
        m.vertices.push_back(centre + p);
      }
      m.triangles.push_back({base, base + 1, base + 2});
      m.triangles.push_back({base, base + 2, base + 3});
    }
  }
  return m;
}

TriangleMesh TriangleMesh::Grid(int nx, int ny, float size_x, float size_y, MeshLabel label) {
  TriangleMesh m;
  m.label = label;
  if (nx < 2 || ny < 2) return m;
  m.vertices.reserve(static_cast<size_t>(nx) * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      m.vertices.emplace_back(size_x * (static_cast<float>(i) / (nx - 1) - 0.5f),
                              size_y * (static_cast<float>(j) / (ny - 1) - 0.5f), 0.0f);
  m.triangles.reserve(2 * static_cast<size_t>(nx - 1) * (ny - 1));
  for (int j = 0; j + 1 < ny; ++j) {
    for (int i = 0; i + 1 < nx; ++i) {
      const auto v00 = static_cast<uint32_t>(j * nx + i);
      const uint32_t v10 = v00 + 1, v01 = v00 + nx, v11 = v01 + 1;
      m.triangles.push_back({v00, v10, v11});  // counter-clockwise seen from +z
      m.triangles.push_back({v00, v11, v01});
    }
  }
  return m;
}

}  // namespace cb::sim
