#include "sim/robot/gripper.h"

#include <cmath>

namespace cb::sim {

bool GripperSimOptions::IsValid(std::string* why) const {
  if (!(std::isfinite(width_margin) && width_margin >= 0)) {
    if (why) *why = "gripper options: width_margin must be >= 0";
    return false;
  }
  if (min_touch_nodes < 1) {
    if (why) *why = "gripper options: min_touch_nodes must be >= 1";
    return false;
  }
  return true;
}

std::vector<int> NodesBetweenFingers(const std::vector<Eigen::Vector3f>& nodes,
                                     const Eigen::Isometry3d& world_T_tool0, double opening,
                                     const robot::GripperGeometry& gripper,
                                     const GripperSimOptions& options) {
  const Eigen::Isometry3d tool0_T_world = world_T_tool0.inverse();
  const double hx = 0.5 * opening;
  const double hy = 0.5 * gripper.finger_width + options.width_margin;
  std::vector<int> inside;
  for (size_t k = 0; k < nodes.size(); ++k) {
    const Eigen::Vector3d p = tool0_T_world * nodes[k].cast<double>();
    if (std::abs(p.x()) <= hx && std::abs(p.y()) <= hy && p.z() <= 0.0 &&
        p.z() >= -gripper.finger_length)
      inside.push_back(static_cast<int>(k));
  }
  return inside;
}

std::vector<Eigen::Vector3d> FingertipCorners(const Eigen::Isometry3d& world_T_tool0,
                                              double opening,
                                              const robot::GripperGeometry& gripper) {
  const double hx = 0.5 * opening + gripper.finger_thickness;
  const double hy = 0.5 * gripper.finger_width;
  std::vector<Eigen::Vector3d> c;
  for (double sx : {-1.0, 1.0})
    for (double sy : {-1.0, 1.0}) c.push_back(world_T_tool0 * Eigen::Vector3d(sx * hx, sy * hy, 0));
  return c;
}

}  // namespace cb::sim
