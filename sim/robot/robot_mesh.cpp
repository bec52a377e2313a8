#include "sim/robot/robot_mesh.h"

#include <algorithm>
#include <cmath>

namespace cb::sim {
namespace {

// A mesh in the shape's own frame, posed into the world.
TriangleMesh Posed(TriangleMesh m, const Eigen::Isometry3d& pose) {
  const Eigen::Isometry3f p = pose.cast<float>();
  for (Eigen::Vector3f& v : m.vertices) v = p * v;
  return m;
}

TriangleMesh Cylinder(double r, double len, int n) {
  TriangleMesh m;
  const float h = static_cast<float>(0.5 * len), rf = static_cast<float>(r);
  // side: a ring at each end (shared along the side so the shading is smooth)
  for (int end = 0; end < 2; ++end)
    for (int k = 0; k < n; ++k) {
      const double a = 2 * M_PI * k / n;
      m.vertices.emplace_back(rf * static_cast<float>(std::cos(a)),
                              rf * static_cast<float>(std::sin(a)), end == 0 ? -h : h);
    }
  for (int k = 0; k < n; ++k) {
    const uint32_t a = k, b = (k + 1) % n, c = n + (k + 1) % n, d = n + k;
    m.triangles.push_back({a, b, c});  // counter-clockwise seen from outside
    m.triangles.push_back({a, c, d});
  }
  // caps with their own vertices (flat normals) and a centre each
  for (int end = 0; end < 2; ++end) {
    const float z = end == 0 ? -h : h;
    const auto centre = static_cast<uint32_t>(m.vertices.size());
    m.vertices.emplace_back(0.0f, 0.0f, z);
    for (int k = 0; k < n; ++k) {
      const double a = 2 * M_PI * k / n;
      m.vertices.emplace_back(rf * static_cast<float>(std::cos(a)),
                              rf * static_cast<float>(std::sin(a)), z);
    }
    for (int k = 0; k < n; ++k) {
      const uint32_t a = centre + 1 + k, b = centre + 1 + (k + 1) % n;
      if (end == 1)
        m.triangles.push_back({centre, a, b});  // normal +z
      else
        m.triangles.push_back({centre, b, a});  // normal -z
    }
  }
  return m;
}

TriangleMesh Sphere(double r, int n) {
  TriangleMesh m;
  const int rings = std::max(2, n / 2);
  for (int i = 0; i <= rings; ++i) {
    const double th = M_PI * i / rings;  // from +z (i = 0) to -z
    for (int k = 0; k < n; ++k) {
      const double ph = 2 * M_PI * k / n;
      m.vertices.emplace_back(static_cast<float>(r * std::sin(th) * std::cos(ph)),
                              static_cast<float>(r * std::sin(th) * std::sin(ph)),
                              static_cast<float>(r * std::cos(th)));
    }
  }
  for (int i = 0; i < rings; ++i)
    for (int k = 0; k < n; ++k) {
      const uint32_t a = i * n + k, b = i * n + (k + 1) % n;
      const uint32_t c = (i + 1) * n + (k + 1) % n, d = (i + 1) * n + k;
      // walking down (i+1) then around (+phi) is counter-clockwise seen from outside
      m.triangles.push_back({a, d, c});
      m.triangles.push_back({a, c, b});
    }
  return m;
}

}  // namespace

TriangleMesh ShapeMesh(const robot::VisualShape& s, int segments) {
  segments = std::max(segments, 3);
  TriangleMesh m;
  switch (s.type) {
    case robot::VisualShape::Type::kBox:
      m = TriangleMesh::Box(Eigen::Vector3f::Zero(), s.size.cast<float>(), MeshLabel::kRobot);
      break;
    case robot::VisualShape::Type::kCylinder:
      m = Cylinder(s.size.x(), s.size.z(), segments);
      break;
    case robot::VisualShape::Type::kSphere:
      m = Sphere(s.size.x(), segments);
      break;
  }
  m = Posed(std::move(m), s.pose);
  m.label = MeshLabel::kRobot;
  m.color = {230, 140, 40};  // Motoman orange in the shaded image
  return m;
}

void AppendMesh(const TriangleMesh& part, TriangleMesh* mesh) {
  const auto base = static_cast<uint32_t>(mesh->vertices.size());
  mesh->vertices.insert(mesh->vertices.end(), part.vertices.begin(), part.vertices.end());
  for (const auto& t : part.triangles)
    mesh->triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

bool ShapeContains(const robot::VisualShape& s, const Eigen::Vector3d& point, double margin) {
  const Eigen::Vector3d p = s.pose.inverse() * point;
  switch (s.type) {
    case robot::VisualShape::Type::kBox:
      return (p.cwiseAbs() - 0.5 * s.size).maxCoeff() <= margin;
    case robot::VisualShape::Type::kCylinder:
      return p.head<2>().norm() <= s.size.x() + margin &&
             std::abs(p.z()) <= 0.5 * s.size.z() + margin;
    case robot::VisualShape::Type::kSphere:
      return p.norm() <= s.size.x() + margin;
  }
  return false;
}

TriangleMesh RobotMesh(const robot::RobotModel& model, const std::vector<ArmJoints>& joints,
                       const std::vector<double>& openings, const Eigen::Vector3d& camera_centre,
                       double camera_margin) {
  TriangleMesh mesh;
  mesh.label = MeshLabel::kRobot;
  mesh.color = {230, 140, 40};
  std::vector<robot::VisualShape> shapes = model.FixedVisualShapes();
  const int arms = std::min<int>(model.ArmCount(), static_cast<int>(joints.size()));
  for (int a = 0; a < arms; ++a) {
    const double o = a < static_cast<int>(openings.size()) ? openings[a] : 0.0;
    const std::vector<robot::VisualShape> arm = model.VisualShapes(a, joints[a], o);
    shapes.insert(shapes.end(), arm.begin(), arm.end());
  }
  for (const robot::VisualShape& s : shapes)
    if (!ShapeContains(s, camera_centre, camera_margin)) AppendMesh(ShapeMesh(s), &mesh);
  return mesh;
}

}  // namespace cb::sim
