#include "policies/grasping/grasp_poses.h"

#include <algorithm>
#include <cmath>

#include "cell/error.h"

namespace cb::policies {
namespace {

bool Fail(std::string* why, const char* m) {
  if (why) *why = m;
  return false;
}

bool Finite(const Eigen::Vector3d& v) { return v.allFinite(); }

}  // namespace

bool GraspPoseOptions::IsValid(std::string* why) const {
  if (!(approach_distance > 0 && approach_distance < 1.0))
    return Fail(why, "grasp poses: approach_distance must be in (0, 1) m");
  if (!(opening > 0 && opening < 0.5))
    return Fail(why, "grasp poses: opening must be in (0, 0.5) m");
  if (!(finger_thickness >= 0 && finger_thickness < 0.1 && finger_width >= 0 && finger_width < 0.2))
    return Fail(why,
                "grasp poses: finger_thickness must be in [0, 0.1) m, finger_width in [0, 0.2) m");
  if (!(min_tool_height >= 0 && min_tool_height < 0.5))
    return Fail(why, "grasp poses: min_tool_height must be in [0, 0.5) m");
  if (!(min_depth >= 0 && min_depth < 0.2))
    return Fail(why, "grasp poses: min_depth must be in [0, 0.2) m");
  if (!(min_normal_z >= 0 && min_normal_z <= 1))
    return Fail(why, "grasp poses: min_normal_z must be in [0, 1]");
  return true;
}

Eigen::Matrix3d ToolRotation(const Eigen::Vector3d& normal, const Eigen::Vector3d& closing) {
  const Eigen::Vector3d z = -normal.normalized();
  const Eigen::Vector3d x = (closing - closing.dot(z) * z).normalized();
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = z.cross(x);
  r.col(2) = z;
  return r;
}

Eigen::Vector3d ClosingDirectionCamera(const perception::GraspCandidate& candidate) {
  const Eigen::Vector3d n = candidate.normal.normalized();
  // Same tangent frame as perception/wrinkles/grasp.cpp: e1 = camera x on the plane.
  Eigen::Vector3d e1 = Eigen::Vector3d::UnitX() - n.x() * n;
  if (e1.norm() < 1e-6) e1 = Eigen::Vector3d::UnitY() - n.y() * n;
  e1.normalize();
  const Eigen::Vector3d e2 = n.cross(e1);
  const double a = candidate.gripper_rotation;
  return std::cos(a) * e1 + std::sin(a) * e2;
}

std::vector<Eigen::Vector3d> FingertipCornersTool(const GraspPoseOptions& o) {
  std::vector<Eigen::Vector3d> c;
  for (double x : {0.5 * o.opening, 0.5 * o.opening + o.finger_thickness})
    for (double sx : {-1.0, 1.0})
      for (double sy : {-1.0, 1.0}) c.emplace_back(sx * x, sy * 0.5 * o.finger_width, 0.0);
  return c;
}

GraspPoses ComputeGraspPoses(const perception::GraspCandidate& candidate, const CameraModel& camera,
                             const GraspPoseOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(why);
  if (!Finite(candidate.position) || !Finite(candidate.normal) ||
      !(candidate.normal.norm() > 1e-9) || !std::isfinite(candidate.gripper_rotation) ||
      !std::isfinite(candidate.height) || !std::isfinite(candidate.width))
    throw Error("grasp poses: candidate has non-finite or zero fields");
  const Eigen::Matrix3d r_wc = camera.world_T_camera.linear();
  GraspPoses g;
  g.point = camera.world_T_camera * candidate.position;
  g.normal = (r_wc * candidate.normal).normalized();
  Eigen::Vector3d closing = r_wc * ClosingDirectionCamera(candidate);
  if (g.normal.z() < options.min_normal_z) {
    g.normal = Eigen::Vector3d::UnitZ();
    g.normal_replaced = true;
  }
  closing -= closing.dot(g.normal) * g.normal;
  if (closing.norm() < 1e-6) {
    // The closing direction was along the replacement normal: keep its horizontal heading
    // undefined, so fall back to world x (any direction is a guess then).
    closing = Eigen::Vector3d::UnitX() - g.normal.x() * g.normal;
  }
  g.closing = closing.normalized();
  const Eigen::Matrix3d rot = ToolRotation(g.normal, g.closing);

  // After-grasp depth below the ridge (file comment): the triangle's flank at +-opening/2.
  const double h = std::max(0.0, candidate.height);
  const double w = candidate.width;
  double depth = (w > options.opening) ? h * options.opening / w : h;
  depth = std::max(depth, options.min_depth);
  // The lowest tip corner lies `drop` below tool0 (rotation only, so the same for any depth).
  double drop = 0;
  for (const auto& c : FingertipCornersTool(options)) drop = std::max(drop, -(rot * c).z());
  Eigen::Vector3d after = g.point - depth * g.normal;
  const double lowest = after.z() - drop;
  if (lowest < options.min_tool_height) {
    // Shorten the descent along the normal until the lowest corner is at min_tool_height (a
    // normal with z >= min_normal_z > 0 always rises towards that plane).
    depth -= (options.min_tool_height - lowest) / g.normal.z();
    if (depth < 0) {
      g.fits = false;
      depth = 0;
    }
    after = g.point - depth * g.normal;
  }
  g.lowest_tip = after.z() - drop;
  g.depth = depth;
  g.before.linear() = rot;
  g.before.translation() = g.point + options.approach_distance * g.normal;
  g.after.linear() = rot;
  g.after.translation() = after;
  return g;
}

}  // namespace cb::policies
