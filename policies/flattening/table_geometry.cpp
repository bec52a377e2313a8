#include "policies/flattening/table_geometry.h"

#include <cmath>

namespace cb::policies {

std::optional<Eigen::Vector3d> PixelOnPlane(const CameraModel& camera, const Eigen::Vector2d& px,
                                            double plane_z) {
  const Eigen::Vector3d o = camera.world_T_camera.translation();
  const Eigen::Vector3d d = camera.world_T_camera.linear() * camera.Backproject(px.x(), px.y(), 1.0);
  if (std::abs(d.z()) < 1e-12) return std::nullopt;
  const double t = (plane_z - o.z()) / d.z();
  if (!(t > 0)) return std::nullopt;
  return o + t * d;
}

}  // namespace cb::policies
