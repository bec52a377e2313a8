#pragma once
// Actions a cell executes. Plain data: a policy builds them, a backend carries them out.

#include <Eigen/Core>
#include <array>
#include <string>
#include <variant>
#include <vector>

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

/// What a gripper does when its arm reaches a waypoint.
enum class GripperCommand {
  kNone,   ///< keep its state
  kOpen,   ///< open fully (releases what it holds)
  kClose,  ///< close: holds the cloth between the fingers (the touch signal says whether)
};

/// Six joint angles of one arm [rad], in the URDF's joint order (S, L, U, R, B, T).
using ArmJoints = std::array<double, 6>;

/// One point of an arm's joint trajectory.
struct JointWaypoint {
  double time = 0.0;  ///< [s] from the start of the motion; strictly increasing along a path
  ArmJoints q{};      ///< [rad]
  GripperCommand gripper = GripperCommand::kNone;  ///< applied when the point is reached
};

/// One arm's part of a motion. The joints move linearly between waypoints in time; the first
/// waypoint (time 0) must be the arm's current configuration.
struct ArmTrajectory {
  int arm = 0;  ///< 0 = left, 1 = right (the robot's view, docs/robot.md)
  std::vector<JointWaypoint> points;
};

/// A motion of one or both arms (thesis 4.5: the poses of a grasp or of a flattening action,
/// interpolated by the planner). Backends refuse, without moving, a motion that leaves the
/// joint or velocity limits, collides (arm-arm, arm-table) or does not start where the arm is.
/// Cloth held when the motion ends stays held (the next motion may continue it).
struct RobotMotionAction {
  std::vector<ArmTrajectory> arms;  ///< each arm at most once
  double hold_time = 0.0;       ///< [s] keep still after the last waypoint (thesis: hold 1 s)
  bool settle_after = false;    ///< let the cloth come to rest afterwards (after a release)
  std::string label;            ///< what the motion is for ("grasp", "lift", ...), for records
};

using Action = std::variant<PullAction, GraspLiftDropAction, SettleAction, RobotMotionAction>;

/// Short name of the action's kind: "pull", "grasp_lift_drop", "settle", "robot_motion".
std::string ActionKind(const Action& action);

}  // namespace cb
