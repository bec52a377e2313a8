#pragma once
// The dual-arm flattening policy (thesis 4.5.2): per iteration the largest wrinkle by volume
// (Eq. 4.6) is flattened by both arms, each grasping the garment contour where the perpendicular
// through the centre of its half of the wrinkle meets it and pulling it by the flattening
// distance (Eq. 4.7) perpendicular to the wrinkle, through the seven poses of Fig. 4.7. When the
// ideal grasping directions cannot be planned, Alg. 7 explores offset directions; when no pair is
// planable, one arm flattens along the bisector, the arm chosen by the pulling direction
// (footnote 9). A single-arm mode (the comparison of Table 4.4) always uses that one arm.
//
// "Planable" means: every pose of the arm's action is reached by robot::PlanCartesianPath (IK
// within the joint limits, no collision with the table or the other arm at rest, no joint jump),
// the moves to the plan pose and back home by robot::PlanJointMove, and, for two arms, the
// simultaneous motion is free of arm-arm collisions (robot::CheckDualMotion). Every refusal is
// recorded with its reason; nothing refused is ever executed.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "cell/action.h"
#include "cell/cell.h"
#include "cell/frame.h"
#include "perception/types.h"
#include "policies/dual_arm/flattening_poses.h"
#include "policies/dual_arm/pose_exploration.h"
#include "policies/dual_arm/wrinkle_geometry.h"
#include "robot/robot_model.h"
#include "robot/trajectory.h"

namespace cb::policies {

/// How many arms the policy may use.
enum class DualArmMode {
  kDual,    ///< thesis 4.5.2: both arms (Alg. 7), one arm as the fallback
  kSingle,  ///< one arm always, chosen by the pulling direction (Table 4.4 "Single-Arm")
};

/// "dual" or "single".
const char* DualArmModeName(DualArmMode mode);
/// Parses "dual" / "single"; throws cb::Error naming the accepted names otherwise.
DualArmMode DualArmModeFromName(const std::string& name);

/// Options of the policy.
struct DualArmOptions {
  /// Plans with 1 cm clearance, 5 mm more than the cell checks (sim/robot/sim_arms.h), because
  /// the cell checks at every simulation step and the planner every 0.01 rad of joint motion
  /// (robot/trajectory.cpp): between two planner samples the wrists come closer by up to
  /// ~4 mm each. With equal clearances the cell refused 2 of 79 planned dual-arm pulls of the
  /// towel suite (arms holding the cloth) for "left link_b vs right link_b".
  DualArmOptions() { trajectory.collision.clearance = 0.01; }
  DualArmMode mode = DualArmMode::kDual;
  /// [m] thesis 4.6.2: the garment is flat when every detected wrinkle's flattening distance
  /// (Eq. 4.7) is below 0.5 cm. Wrinkles below it are also never chosen (pulling them would
  /// not change the halting decision).
  double halt_distance = 0.005;
  GraspGeometryOptions geometry;
  PoseExplorationOptions exploration;  ///< Alg. 7 (d_I, N_E)
  FlatteningPoseOptions poses;         ///< Fig. 4.7
  robot::TrajectoryOptions trajectory;
  /// [s] keep still after closing the grippers before pulling (the thesis holds 1 s on the real
  /// robot for the tactile signal; in simulation the hold is immediate, 0.2 s is enough).
  double grasp_hold_time = 0.2;
  /// Which wrinkle by volume among those worth flattening: 0 the largest (thesis 4.5.2). The
  /// flattening loop raises it by one after each action whose grasp missed (a touch signal
  /// off): the cloth is then as it was, and the same decision would only miss again; like the
  /// grasping of 4.5.1 ("candidates tried in rank order until the touch signal confirms").
  int wrinkle_rank = 0;
  bool IsValid(std::string* why) const;
};

/// One refused plan (never executed): which arm(s), which direction offsets, why.
struct PlanRefusal {
  std::vector<int> arms;          ///< 0 left, 1 right; two entries for an arm-arm check
  std::vector<double> offsets;    ///< [rad] Alg. 7 offsets, per entry of `arms`
  std::string why;                ///< the planner's reason ("pose 3 (pull): unreachable ...")
};

/// One arm's planned flattening motion: to the grasp (plan, touch-table, grasping; gripper
/// closed at the end), then the rest (pulling ... leave-table, and back to the start joints).
struct ArmFlatteningPlan {
  bool ok = false;
  std::string why;
  ArmTrajectory to_grasp;
  ArmTrajectory from_grasp;
};

/// What the policy decided, and why.
struct DualArmDecision {
  /// "dual", "single" (an action), or "halt" (no action: see `halt`).
  std::string kind = "halt";
  /// When kind is "halt": "flat" (4.6.2 rule), "no_wrinkle", "no_geometry" (the wrinkle does
  /// not lie over the cloth region), "no_robot" (the cell has no arms), "no_plan" (nothing
  /// planable); `why` says more.
  std::string halt;
  std::string why;
  int wrinkle_index = -1;   ///< chosen wrinkle
  double wrinkle_volume = 0;
  double wrinkle_distance = 0;  ///< [m] Eq. 4.7
  double max_distance = 0;      ///< [m] largest Eq. 4.7 distance over all wrinkles
  GraspGeometry geometry;       ///< image-space geometry of the chosen wrinkle
  /// World parameters per arm: dual_params[0] left, [1] right (the half whose grasp point has
  /// the smaller world x goes to the left arm); single_params for the bisector grasp.
  std::array<std::optional<FlatteningParameters>, 2> dual_params;
  std::optional<FlatteningParameters> single_params;
  /// 0: the halves assigned by x as above; 1: swapped, tried when no pair was planable with 0
  /// (a wrinkle along the robot's viewing direction puts both grasps on one side).
  int dual_assignment = 0;
  int single_arm = -1;            ///< the arm the pulling direction selects (footnote 9)
  PoseExplorationResult exploration;         ///< Alg. 7 (dual mode)
  PoseExplorationResult single_exploration;  ///< single arm (fallback or single mode)
  bool dual_planned = false;      ///< Alg. 7 found a planable pair
  std::vector<int> arms;          ///< arms of the action
  std::vector<double> offsets;    ///< [rad] chosen direction offsets, per entry of `arms`
  /// The seven poses per entry of `arms` (Fig. 4.7), for records and pictures.
  std::vector<std::array<robot::ToolWaypoint, 7>> poses;
  std::vector<PlanRefusal> refusals;  ///< every refused plan, in the order they were tried
  /// The motions to execute in order: [0] to the grasp and close; [1] pull, release, leave and
  /// back home (settling afterwards).
  std::vector<RobotMotionAction> motions;
  double planning_ms = 0;  ///< wall time of planning (reported, never used in a decision)
};

/// Plans one arm's flattening motion through `poses` from joints `start`, with the other arms
/// still at `others`. Deterministic.
ArmFlatteningPlan PlanArmFlattening(const robot::RobotModel& model, int arm,
                                    const ArmJoints& start,
                                    const std::array<robot::ToolWaypoint, 7>& poses,
                                    const std::vector<ArmJoints>& others,
                                    const DualArmOptions& options);

/// Decides one flattening action. `state` is the cell's robot (Cell::Robot()); a cell without
/// arms gives halt "no_robot". Never throws for bad input (it halts with the reason).
DualArmDecision DecideDualArm(const Frame& frame, const std::vector<perception::Wrinkle>& wrinkles,
                              const robot::RobotModel& model, const RobotState& state,
                              const DualArmOptions& options = {});

/// Appends `b` to `a` on one time line (b's first point must be a's last configuration; its
/// gripper command is kept on the joined point). Used to join planned segments.
void AppendTrajectory(ArmTrajectory* a, const ArmTrajectory& b);

/// Stretches the times of `t` by `factor` >= 1 (slower, so still within the velocity limits).
void StretchTrajectory(ArmTrajectory* t, double factor);

}  // namespace cb::policies
