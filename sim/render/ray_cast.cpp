#include "sim/render/ray_cast.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cb::sim {

RayCastResult RayCastDepth(const CameraModel& camera,
                           const std::vector<const TriangleMesh*>& meshes, double near_clip,
                           double far_clip) {
  const int w = camera.width, h = camera.height;
  RayCastResult r;
  r.depth = cv::Mat(h, w, CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  r.mask = cv::Mat::zeros(h, w, CV_8U);
  r.mesh_index = cv::Mat(h, w, CV_32S, cv::Scalar(-1));
  cv::Mat best(h, w, CV_64F, cv::Scalar(std::numeric_limits<double>::infinity()));
  const Eigen::Isometry3d camera_T_world = camera.world_T_camera.inverse();

  for (size_t mi = 0; mi < meshes.size(); ++mi) {
    const TriangleMesh* mesh = meshes[mi];
    if (mesh == nullptr) continue;
    std::vector<Eigen::Vector3d> pc(mesh->vertices.size());
    for (size_t i = 0; i < pc.size(); ++i)
      pc[i] = camera_T_world * mesh->vertices[i].cast<double>();
    for (const auto& tri : mesh->triangles) {
      if (tri[0] >= pc.size() || tri[1] >= pc.size() || tri[2] >= pc.size()) continue;
      const Eigen::Vector3d& a = pc[tri[0]];
      const Eigen::Vector3d& b = pc[tri[1]];
      const Eigen::Vector3d& c = pc[tri[2]];
      if (!a.allFinite() || !b.allFinite() || !c.allFinite()) continue;
      // Pixel bounding box of the projection; a triangle reaching behind the camera may project
      // anywhere, so it is tested against the whole image.
      int u0 = 0, u1 = w - 1, v0 = 0, v1 = h - 1;
      constexpr double kMinZ = 1e-9;
      if (a.z() > kMinZ && b.z() > kMinZ && c.z() > kMinZ) {
        const Eigen::Vector2d pa = camera.Project(a), pb = camera.Project(b),
                              pc2 = camera.Project(c);
        const double umin = std::min({pa.x(), pb.x(), pc2.x()});
        const double umax = std::max({pa.x(), pb.x(), pc2.x()});
        const double vmin = std::min({pa.y(), pb.y(), pc2.y()});
        const double vmax = std::max({pa.y(), pb.y(), pc2.y()});
        if (umax < -1 || vmax < -1 || umin > w || vmin > h) continue;
        u0 = std::max(0, static_cast<int>(std::floor(umin)) - 1);
        u1 = std::min(w - 1, static_cast<int>(std::ceil(umax)) + 1);
        v0 = std::max(0, static_cast<int>(std::floor(vmin)) - 1);
        v1 = std::min(h - 1, static_cast<int>(std::ceil(vmax)) + 1);
      } else if (a.z() <= kMinZ && b.z() <= kMinZ && c.z() <= kMinZ) {
        continue;
      }
      const Eigen::Vector3d e1 = b - a, e2 = c - a;
      for (int v = v0; v <= v1; ++v) {
        double* best_row = best.ptr<double>(v);
        for (int u = u0; u <= u1; ++u) {
          const Eigen::Vector3d d((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, 1.0);
          // Moller-Trumbore from the camera centre (origin): a + s e1 + t e2 = z d.
          const Eigen::Vector3d p = d.cross(e2);
          const double det = e1.dot(p);
          if (std::abs(det) < 1e-300) continue;
          const double inv = 1.0 / det;
          const Eigen::Vector3d tv = -a;
          const double s = tv.dot(p) * inv;
          if (s < 0.0 || s > 1.0) continue;
          const Eigen::Vector3d q = tv.cross(e1);
          const double t = d.dot(q) * inv;
          if (t < 0.0 || s + t > 1.0) continue;
          const double z = e2.dot(q) * inv;  // ray parameter; d.z() = 1 so this is the z-depth
          if (z < near_clip || z > far_clip || z >= best_row[u]) continue;
          best_row[u] = z;
          r.depth.at<float>(v, u) = static_cast<float>(z);
          r.mesh_index.at<int>(v, u) = static_cast<int>(mi);
          r.mask.at<uint8_t>(v, u) = mesh->label == MeshLabel::kCloth ? 255 : 0;
        }
      }
    }
  }
  return r;
}

}  // namespace cb::sim
