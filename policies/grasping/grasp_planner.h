#pragma once
// Planning one grasp attempt (thesis 4.5.1): candidates in the strategy's rank order, each
// turned into before/after-grasp poses (grasp_poses.h) and planned with the Cartesian planner
// (robot/trajectory.h) from the arm's current joints; candidates the planner refuses
// (unreachable, IK failure, collision, joint limits) are skipped and recorded with the reason.
// The answers are RobotMotionActions for the cell (cell/action.h).
//
// Arm choice: for each candidate, the arm whose base is nearer to the grasping point (in the
// table plane) is tried first, then the other (thesis 4.5.2 footnote 9 picks the arm on the
// side of the motion "to enhance the success rate of motion planning"; trying both keeps
// candidates the near arm cannot reach).

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "cell/action.h"
#include "cell/camera_model.h"
#include "cell/cell.h"
#include "perception/types.h"
#include "policies/grasping/grasp_poses.h"
#include "policies/grasping/strategy.h"
#include "robot/robot_model.h"
#include "robot/trajectory.h"

namespace cb::policies {

/// Options of the grasp planner.
struct GraspPlannerOptions {
  GraspPoseOptions poses;
  /// Legs near the cloth (before -> after descent, lift, rise after release): the planner's
  /// defaults (0.2 m/s at the tool, half the joint speed limits).
  robot::TrajectoryOptions trajectory;
  /// Free-space legs (current -> before pose, back home): the arm is away from the cloth, so
  /// the full URDF joint speeds (MA1400 data sheet, docs/robot.md) and 1 m/s at the tool, about
  /// what an industrial arm's planned transfer moves at. Each simulated second costs wall time.
  robot::TrajectoryOptions transfer = [] {
    robot::TrajectoryOptions t;
    t.max_tool_speed = 1.0;
    t.velocity_scale = 1.0;
    return t;
  }();
  /// [m] lift of the held cloth after closing (grasp protocol, docs/reports.md: lift 10 cm).
  double lift_height = 0.10;
  /// [s] hold still after the lift before judging the grasp (thesis 4.6.1 uses the tactile
  /// signal; grasp protocol, docs/reports.md: hold 1 s).
  double hold_time = 1.0;
  /// [s] the gripper closes (or opens) in place over this time: a small electric or pneumatic
  /// two-finger gripper's 0.2-0.5 s full stroke.
  double gripper_time = 0.3;
  /// Candidates planned at most per attempt (each costs IK solves; 30 covers the usual
  /// 10-40 candidates of a dropped garment's parse).
  int max_candidates = 30;
  /// [m] candidates within this distance (world, table plane) of a grasping point that already
  /// failed in this trial are skipped: re-parsing after a failed grasp mostly finds the same
  /// fold again, and the same pose would most likely fail the same way. A finger width.
  double exclusion_radius = 0.02;
  /// Try the other arm when the nearer one cannot plan a candidate.
  bool try_both_arms = true;

  bool IsValid(std::string* why) const;
};

/// One candidate (and arm) the planner refused, with the reason.
struct CandidateSkip {
  int candidate = -1;  ///< index into the candidate list
  int arm = -1;        ///< arm tried (-1: skipped before planning, e.g. excluded)
  std::string reason;  ///< "excluded: ...", "poses: ...", "approach: waypoint 2: unreachable"
};

/// A planned grasp: the chosen candidate, its poses, and the approach motion.
struct GraspPlan {
  bool ok = false;
  std::string why;  ///< when !ok: "no grasp candidates", "all 12 candidates refused"
  GraspStrategy strategy = GraspStrategy::kFlatnessPriority;
  int candidate = -1;    ///< index into the candidate list
  int rank = -1;         ///< the candidate's rank under the strategy
  int arm = -1;          ///< arm that grasps
  GraspPoses poses;      ///< world frame
  ArmJoints q_before{};  ///< [rad] at the before-grasp pose
  ArmJoints q_after{};   ///< [rad] at the after-grasp pose
  /// Current joints -> before (gripper opened at the start) -> after; label "approach".
  RobotMotionAction approach;
  bool approach_joint_move = false;  ///< first leg planned in joint space (Cartesian refused)
  std::vector<CandidateSkip> skips;  ///< refusals before the chosen one (or all, when !ok)
  int planned = 0;                   ///< candidates (x arms) the planner was asked about
};

/// The arms in the order they are tried for a grasping point: nearer base first (and the other
/// one when `try_both`). Ties go to arm 0.
std::vector<int> ArmOrderForPoint(const robot::RobotModel& model, const RobotState& state,
                                  const Eigen::Vector3d& point, bool try_both);

/// Plans the first candidate (strategy rank order) that the planner accepts for one of the
/// arms, starting from the cell's current joints. `failed_points` are grasping points (world)
/// that failed earlier in the trial (see GraspPlannerOptions::exclusion_radius). Never throws
/// for an unplannable candidate (it is a skip); throws cb::Error for invalid options or a robot
/// state that does not match the model.
GraspPlan PlanGrasp(const robot::RobotModel& model, const RobotState& state,
                    const std::vector<perception::GraspCandidate>& candidates,
                    const CameraModel& camera, GraspStrategy strategy,
                    const GraspPlannerOptions& options = {},
                    const std::vector<Eigen::Vector3d>& failed_points = {});

/// A motion of `arm` that stays at `q` for `options.gripper_time` and then applies `command`
/// (close: grasp; open: release). Label "close" or "open".
RobotMotionAction GripperInPlace(int arm, const ArmJoints& q, GripperCommand command,
                                 const GraspPlannerOptions& options);

/// A planned motion or why there is none.
struct PlannedMotion {
  bool ok = false;
  std::string why;
  RobotMotionAction motion;
};

/// Lift: from the arm's current joints straight up (world z) by `lift_height`, keeping the
/// orientation, then hold still `hold_time` (label "lift").
PlannedMotion PlanLift(const robot::RobotModel& model, const RobotState& state, int arm,
                       const GraspPlannerOptions& options = {});

/// Release and retreat: open the gripper in place, rise `poses.approach_distance` straight up,
/// then move (joint space) to the arm's home so the camera sees the cloth unoccluded; the cell
/// settles the cloth afterwards (label "retreat").
PlannedMotion PlanReleaseAndRetreat(const robot::RobotModel& model, const RobotState& state,
                                    int arm, const GraspPlannerOptions& options = {});

}  // namespace cb::policies
