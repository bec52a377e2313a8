#pragma once
// Carrying out cell actions (cell/action.h) on a ClothWorld: grasp-lift-drop, in-plane pull,
// settle. Each returns an Outcome with the settle status; health failures give kFailed.

#include "cell/action.h"
#include "cell/outcome.h"
#include "sim/cloth_world.h"

namespace cb::sim {

/// How actions are carried out (not part of the action itself).
struct ActionOptions {
  /// Rest criterion after the action (docs/simulation.md). 2 s caps a settle: a dropped cloth
  /// comes to rest within ~1 s (measured), a cap only bounds pathological cases.
  SettleOptions settle{0.005, 0.1, 2.0};
  /// [s] the gripper holds still this long after a pull before opening (lets the cloth stop
  /// sliding under the gripper).
  double pause_before_release = 0.0;
  bool IsValid(std::string* why) const;
};

/// Grasp-lift-drop (docs/simulation.md "Actions and settling"): grasp the nodes within
/// `grasp_radius` of the grasp point (top layer), lift by `lift_height` at `speed`, move by
/// `sideways`, release, settle.
/// Refused (state unchanged) when no cloth is under the grasp point.
Outcome ExecuteGraspLiftDrop(ClothWorld* world, const GraspLiftDropAction& action,
                             const ActionOptions& options = {});

/// In-plane pull (thesis 3.7.1): grasp at the point, drag by `displacement` in
/// the table plane at `speed` keeping the grasped nodes' height, release, settle.
Outcome ExecutePull(ClothWorld* world, const PullAction& action, const ActionOptions& options = {});

/// Settle (docs/simulation.md "Actions and settling"): step until at rest or `max_time`.
Outcome ExecuteSettle(ClothWorld* world, const SettleAction& action,
                      const ActionOptions& options = {});

/// Validates (cb::ValidateAction), then dispatches on the action's kind.
Outcome ExecuteAction(ClothWorld* world, const Action& action, const ActionOptions& options = {});

}  // namespace cb::sim
