#pragma once
// Actions a cell executes. Plain data: a policy builds them, a backend carries them out.

#include <Eigen/Core>
#include <string>
#include <variant>

namespace cb {

/// In-plane pull (thesis 3.7.1, the flattening benchmark's single actuator): grasp the cloth
/// at `grasp_point` (world frame, metres; z is ignored, the cloth under (x, y) is taken), drag
/// it by `displacement` in the table plane at `speed`, release, settle. No lifting: the grasped
/// nodes keep their height, so no use of gravity.
struct PullAction {
  Eigen::Vector3d grasp_point = Eigen::Vector3d::Zero();  ///< [m], world frame
  Eigen::Vector2d displacement = Eigen::Vector2d::Zero();  ///< [m], table plane (world x, y)
  double speed = 0.2;          ///< [m/s] drag speed
  double grasp_radius = 0.02;  ///< [m] nodes within this (x, y) distance of the point are held
};

/// Grasp the cloth near `grasp_point`, lift by `lift_height`, optionally move sideways by
/// `sideways`, release (the cloth falls), settle. The crumpling generator's primitive.
struct GraspLiftDropAction {
  Eigen::Vector3d grasp_point = Eigen::Vector3d::Zero();  ///< [m], world frame
  double grasp_radius = 0.02;   ///< [m]
  double lift_height = 0.25;    ///< [m] above the grasp point
  Eigen::Vector2d sideways = Eigen::Vector2d::Zero();  ///< [m] move in the table plane, lifted
  double speed = 0.3;           ///< [m/s] of the gripper while lifting and moving
};

/// Let the cloth come to rest without touching it (at most `max_time` of simulated time).
struct SettleAction {
  double max_time = 3.0;  ///< [s]
};

using Action = std::variant<PullAction, GraspLiftDropAction, SettleAction>;

/// Short name of the action's kind: "pull", "grasp_lift_drop", "settle".
std::string ActionKind(const Action& action);

}  // namespace cb
