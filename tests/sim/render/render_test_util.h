#pragma once
// Scenes and reference computations shared by the renderer tests.

#include <cmath>
#include <random>
#include <vector>

#include "cell/camera_model.h"
#include "sim/render/triangle_mesh.h"

namespace cb::sim::testing {

/// The overhead camera (1 m above the table, thesis 3.3) with deliberately awkward intrinsics:
/// fx != fy and a principal point away from the image centre, off the half-pixel grid.
inline CameraModel AwkwardOverhead(int width = 640, int height = 480) {
  CameraModel c = CameraModel::DefaultOverhead(width, height);
  const double s = width / 640.0;
  c.fx = 575.0 * s;
  c.fy = 532.0 * s;
  c.cx = 0.43 * width + 0.31;
  c.cy = 0.56 * height - 0.17;
  return c;
}

/// A large flat square (2 triangles) at height z, centred on the origin, half side `half`.
inline TriangleMesh Quad(double z, double half, MeshLabel label) {
  TriangleMesh m;
  m.label = label;
  const float h = static_cast<float>(half), zf = static_cast<float>(z);
  m.vertices = {{-h, -h, zf}, {h, -h, zf}, {h, h, zf}, {-h, h, zf}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

/// The thesis's 54 x 45-particle cloth (3.3) as a 0.6 x 0.5 m grid with sinusoidal folds and a
/// few random smooth bumps (seeded, so deterministic), lifted `base` above the table. The folds'
/// slope stays below tan(60 deg), so a camera within 30 deg of vertical sees no self-occlusion.
inline TriangleMesh WavyCloth(uint64_t seed, double base = 0.03) {
  TriangleMesh m = TriangleMesh::Grid(54, 45, 0.6f, 0.5f, MeshLabel::kCloth);
  m.color = {40, 90, 200};
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(-0.3, 0.3), uy(-0.25, 0.25), ua(-0.015, 0.015);
  struct Bump {
    double x, y, a;
  };
  std::vector<Bump> bumps;
  for (int k = 0; k < 6; ++k) bumps.push_back({ux(rng), uy(rng), ua(rng)});
  constexpr double kPi = 3.14159265358979323846;
  for (auto& v : m.vertices) {
    const double x = v.x(), y = v.y();
    double z = base + 0.012 * std::sin(2 * kPi * x / 0.15) * std::cos(2 * kPi * y / 0.2);
    for (const Bump& b : bumps)
      z += b.a * std::exp(-((x - b.x) * (x - b.x) + (y - b.y) * (y - b.y)) / (2 * 0.04 * 0.04));
    v.z() = static_cast<float>(z);
  }
  return m;
}

/// z-depth at pixel (u, v) of the world plane z = plane_z, by ray-plane intersection through the
/// camera model; NaN when the ray misses it (parallel or behind the camera).
inline double AnalyticPlaneDepth(const CameraModel& c, double u, double v, double plane_z) {
  const Eigen::Vector3d d_cam((u - c.cx) / c.fx, (v - c.cy) / c.fy, 1.0);
  const Eigen::Vector3d d = c.world_T_camera.linear() * d_cam;
  const Eigen::Vector3d o = c.world_T_camera.translation();
  if (std::abs(d.z()) < 1e-12) return std::nan("");
  const double t = (plane_z - o.z()) / d.z();  // d_cam.z = 1, so t is the z-depth
  return t > 0 ? t : std::nan("");
}

}  // namespace cb::sim::testing
