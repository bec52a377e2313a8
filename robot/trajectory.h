#pragma once
// Motion planning primitives: Cartesian interpolation between tool poses through IK, and joint
// trajectories timed within the velocity limits. The planner's answers become the cell's
// RobotMotionAction (cell/action.h); failures are reasons, never exceptions.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "robot/collision.h"
#include "robot/ik.h"

namespace cb::robot {

struct TrajectoryOptions {
  double cartesian_step = 0.01;  ///< [m] between interpolated tool positions
  double angular_step = 0.05;    ///< [rad] between interpolated tool orientations
  double max_tool_speed = 0.2;   ///< [m/s] Cartesian speed cap of the tool
  double velocity_scale = 0.5;   ///< fraction of the URDF joint velocity limits used
  double max_joint_jump = 0.3;   ///< [rad] between consecutive IK solutions (a flip fails)
  IkOptions ik;
  CollisionOptions collision;
  bool IsValid(std::string* why) const;
};

/// A tool pose with the gripper command applied when it is reached.
struct ToolWaypoint {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< world_T_tool0
  GripperCommand gripper = GripperCommand::kNone;
};

/// A planned motion of one arm, or why there is none.
struct PlannedPath {
  bool ok = false;
  std::string why;           ///< "waypoint 2: unreachable: ...", "collision: ...", ...
  ArmTrajectory trajectory;  ///< joint waypoints, times within the velocity limits
};

/// Joint path from `start` through the tool waypoints, linearly interpolated in Cartesian space
/// (position lerp, orientation slerp) every cartesian_step, each point solved by IK seeded with
/// the previous one, checked against limits and collisions (`other_arms`: the other arms'
/// joints, held still), then timed. Deterministic.
PlannedPath PlanCartesianPath(const RobotModel& model, int arm, const ArmJoints& start,
                              const std::vector<ToolWaypoint>& waypoints,
                              const std::vector<ArmJoints>& other_arms,
                              const TrajectoryOptions& options = {});

/// Joint-space move from `start` to `goal` (linear in joints), timed within the velocity limits
/// and checked for collisions along the way.
PlannedPath PlanJointMove(const RobotModel& model, int arm, const ArmJoints& start,
                          const ArmJoints& goal, const std::vector<ArmJoints>& other_arms,
                          const TrajectoryOptions& options = {});

/// Times an already-sampled joint path: each segment takes the longest of its joints'
/// |dq| / (velocity_scale x limit) (and the tool-speed cap), so no joint exceeds its limit.
ArmTrajectory TimeJointPath(const RobotModel& model, int arm, const std::vector<ArmJoints>& path,
                            const std::vector<GripperCommand>& gripper,
                            const TrajectoryOptions& options = {});

/// Checks a trajectory against the joint and velocity limits (`why` names the waypoint).
bool WithinVelocityLimits(const RobotModel& model, const ArmTrajectory& trajectory,
                          std::string* why = nullptr);

/// Merges two arms' trajectories into one dual-arm motion on a common time line, checking
/// arm-arm collisions at every sample (`why` when they collide).
bool CheckDualMotion(const RobotModel& model, const std::vector<ArmTrajectory>& arms,
                     const std::vector<ArmJoints>& start, const CollisionOptions& options,
                     std::string* why = nullptr);

}  // namespace cb::robot
