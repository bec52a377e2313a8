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

/// Options of the planners. The thesis leaves these to MoveIt (4.5.2); ours are chosen so that
/// a Cartesian line stays within 1 mm of itself and a cloth-handling motion is slow.
struct TrajectoryOptions {
  double cartesian_step = 0.01;  ///< [m] between interpolated tool positions
  double angular_step = 0.05;    ///< [rad] between interpolated tool orientations, and between
                                 ///< the samples of PlanJointMove (largest joint change)
  double max_tool_speed = 0.2;   ///< [m/s] Cartesian speed cap of the tool (chord per segment)
  double velocity_scale = 0.5;   ///< fraction of the URDF joint velocity limits used
  double max_joint_jump = 0.3;   ///< [rad] between consecutive IK solutions (a flip fails)
  IkOptions ik;                  ///< for every sample's IK
  CollisionOptions collision;    ///< for every collision check
  /// False, with the reason in `why`, for non-positive steps or speeds, velocity_scale
  /// outside (0, 1], or invalid ik / collision options.
  bool IsValid(std::string* why) const;
};

/// A tool pose with the gripper command applied when it is reached.
struct ToolWaypoint {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< world_T_tool0
  GripperCommand gripper = GripperCommand::kNone;
};

/// A planned motion of one arm, or why there is none.
struct PlannedPath {
  bool ok = false;           ///< a trajectory was found
  std::string why;           ///< "waypoint 2 (step 3 of 10): unreachable: ...", "step 4 of 9:
                             ///< collision: left gripper vs table", ...
  ArmTrajectory trajectory;  ///< joint waypoints, times within the velocity limits
};

/// Joint path from `start` through the tool waypoints, linearly interpolated in Cartesian space
/// (position lerp, orientation slerp) every cartesian_step, each point solved by IK seeded with
/// the previous one, checked against limits, max_joint_jump and collisions (`other_arms`: the
/// other arms' joints, held still: either one entry per arm, `arm`'s ignored, or one per other
/// arm in order), then timed. Each waypoint's gripper command is put on its last sample. The
/// trajectory's first point is `start` at time 0. Deterministic; never throws (`why`, naming
/// the 0-based waypoint and sample, when not ok).
PlannedPath PlanCartesianPath(const RobotModel& model, int arm, const ArmJoints& start,
                              const std::vector<ToolWaypoint>& waypoints,
                              const std::vector<ArmJoints>& other_arms,
                              const TrajectoryOptions& options = {});

/// Joint-space move from `start` to `goal` (linear in joints, sampled every angular_step),
/// timed within the velocity limits and checked for collisions along the way (`other_arms` as
/// for PlanCartesianPath).
PlannedPath PlanJointMove(const RobotModel& model, int arm, const ArmJoints& start,
                          const ArmJoints& goal, const std::vector<ArmJoints>& other_arms,
                          const TrajectoryOptions& options = {});

/// Times an already-sampled joint path: each segment takes the longest of its joints'
/// |dq| / (velocity_scale x limit) (and the tool-speed cap), at least 1 ms, so no joint exceeds
/// its limit. `gripper` is empty or one command per point. Empty for invalid options.
ArmTrajectory TimeJointPath(const RobotModel& model, int arm, const std::vector<ArmJoints>& path,
                            const std::vector<GripperCommand>& gripper,
                            const TrajectoryOptions& options = {});

/// Checks a trajectory against the joint and velocity limits (the URDF's, unscaled), and that
/// its times start at 0 and increase (`why` names the waypoint and joint).
bool WithinVelocityLimits(const RobotModel& model, const ArmTrajectory& trajectory,
                          std::string* why = nullptr);

/// Plays the arms' trajectories together on a common time line (arms without one hold their
/// `start`, one entry per arm), checking InCollision every 0.02 rad of joint motion. True when
/// the motion is free; false with `why` ("t = 1.2 s: left link_b vs right link_t", or a
/// trajectory that does not start at its arm's start).
bool CheckDualMotion(const RobotModel& model, const std::vector<ArmTrajectory>& arms,
                     const std::vector<ArmJoints>& start, const CollisionOptions& options,
                     std::string* why = nullptr);

}  // namespace cb::robot
