#include "policies/dual_arm/flattening_poses.h"

#include <cmath>

namespace cb::policies {

bool FlatteningPoseOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(lean >= 0 && lean < 1.2)) return fail("lean must be in [0, 1.2) rad");
  if (!(plan_distance > 0)) return fail("plan_distance must be positive");
  if (!(touch_height >= 0)) return fail("touch_height must be >= 0");
  if (!(touch_outside >= 0 && grasp_inset >= 0)) return fail("touch_outside, grasp_inset >= 0");
  if (!(lift >= 0 && free_distance >= 0 && leave_height > 0))
    return fail("lift, free_distance >= 0 and leave_height > 0");
  if (!(std::isfinite(pull_gain) && pull_gain > 0)) return fail("pull_gain must be positive");
  return true;
}

double GaussianExcessWithinSigma() {
  const double pi = 3.14159265358979323846;
  return std::erf(1.0) - 2.0 / (std::exp(1.0) * std::sqrt(pi));
}

const std::array<const char*, 7>& FlatteningPoseNames() {
  static const std::array<const char*, 7> names = {
      "plan", "touch_table", "grasp", "pull", "put_on_table", "free_garment", "leave_table"};
  return names;
}

Eigen::Isometry3d GraspOrientation(const Eigen::Vector2d& g2, double lean,
                                   const Eigen::Vector2d& base_xy,
                                   const Eigen::Vector3d& position) {
  const Eigen::Vector3d g(g2.x(), g2.y(), 0.0);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  // b: perpendicular to g in the table plane, on the base's side of the grasp
  Eigen::Vector3d b = up.cross(g);
  const Eigen::Vector2d to_base = base_xy - position.head<2>();
  double side = b.head<2>().dot(to_base);
  if (std::abs(side) < 1e-9) side = b.x() * (base_xy.x() < 0 ? -1.0 : 1.0);  // base on the line
  if (side < 0) b = -b;
  const Eigen::Vector3d z = -std::cos(lean) * up - std::sin(lean) * b;  // approach
  const Eigen::Vector3d x = g;                                           // closing
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = position;
  return T;
}

std::array<robot::ToolWaypoint, 7> FlatteningPoses(const FlatteningParameters& p,
                                                   const FlatteningPoseOptions& o,
                                                   const robot::GripperGeometry& gripper,
                                                   const Eigen::Vector2d& base_xy,
                                                   double direction_offset) {
  const double c = std::cos(direction_offset), s = std::sin(direction_offset);
  Eigen::Vector2d g(c * p.grasp_dir.x() - s * p.grasp_dir.y(),
                    s * p.grasp_dir.x() + c * p.grasp_dir.y());
  g.normalize();
  const Eigen::Vector3d g3(g.x(), g.y(), 0.0);
  const Eigen::Vector3d f3(p.pull_dir.x(), p.pull_dir.y(), 0.0);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d base = p.grasp_point;
  // the leaning fingers' lower edge (y = -+finger_width / 2) drops by that x sin(lean)
  base.z() = o.touch_height + 0.5 * gripper.finger_width * std::sin(o.lean);
  const Eigen::Isometry3d R = GraspOrientation(g, o.lean, base_xy, base);
  const Eigen::Vector3d approach = R.linear().col(2);
  const double d = p.distance * o.pull_gain;

  const Eigen::Vector3d touch = base - o.touch_outside * g3;
  const Eigen::Vector3d grasp = base + o.grasp_inset * g3;
  const Eigen::Vector3d plan = touch - o.plan_distance * approach;
  const Eigen::Vector3d put = grasp + d * f3;
  const Eigen::Vector3d pull = put + o.lift * up;
  const Eigen::Vector3d free = put + o.free_distance * f3;
  const Eigen::Vector3d leave = free + o.leave_height * up;
  const std::array<Eigen::Vector3d, 7> pos = {plan, touch, grasp, pull, put, free, leave};
  const std::array<GripperCommand, 7> grip = {
      GripperCommand::kOpen, GripperCommand::kNone, GripperCommand::kClose, GripperCommand::kNone,
      GripperCommand::kOpen, GripperCommand::kNone, GripperCommand::kNone};
  std::array<robot::ToolWaypoint, 7> out;
  for (int i = 0; i < 7; ++i) {
    out[i].pose = R;
    out[i].pose.translation() = pos[i];
    out[i].gripper = grip[i];
  }
  return out;
}

}  // namespace cb::policies
