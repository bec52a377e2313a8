#pragma once
// The simulated two-finger gripper (thesis 2.1.2: a thin-fingered pinch gripper; opening at most
// 5 cm, thesis 6.5.2): which cloth nodes a closing gripper holds, and the touch signal.
// docs/simulation.md, "Arms and grippers", explains the model and its constants.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "robot/robot_model.h"

namespace cb::sim {

/// Constants of the grasp model (not of the gripper's geometry, which is the URDF's).
struct GripperSimOptions {
  /// [m] added to the fingers' half width (the |y| bound of the held volume): about half a node
  /// spacing of the default cloth (0.5 m / 53 = 9.4 mm), so that a row of a ~1 cm grid cannot
  /// slip between the finger edges when it lies just outside the 2 cm finger width.
  double width_margin = 0.005;
  /// Fewest held nodes that count as a grasp: with fewer the gripper releases them and its touch
  /// signal is false (a single node at the rim of the volume is no pinch).
  int min_touch_nodes = 2;
  bool IsValid(std::string* why) const;
};

/// Indices of the nodes inside the volume between the fingers of a gripper at `world_T_tool0`
/// with opening `opening` [m]: in tool0 coordinates |x| <= opening / 2, |y| <= finger_width / 2
/// + width_margin and -finger_length <= z <= 0 (tool0 sits between the fingertips, z points
/// out of the gripper). Ascending order.
std::vector<int> NodesBetweenFingers(const std::vector<Eigen::Vector3f>& nodes,
                                     const Eigen::Isometry3d& world_T_tool0, double opening,
                                     const robot::GripperGeometry& gripper,
                                     const GripperSimOptions& options = {});

/// The four outer corners of the fingertips (tool0 z = 0, x = +-(opening / 2 + thickness),
/// y = +-finger_width / 2) in the world frame: the lowest points of a gripper pointing down.
std::vector<Eigen::Vector3d> FingertipCorners(const Eigen::Isometry3d& world_T_tool0,
                                              double opening,
                                              const robot::GripperGeometry& gripper);

}  // namespace cb::sim
