#pragma once
// Outcome of an executed action.

#include <string>
#include <utility>
#include <vector>

namespace cb {

enum class OutcomeStatus {
  kOk,       ///< carried out
  kRefused,  ///< not carried out (unreachable, invalid parameters, ...): the state is unchanged
  kFailed,   ///< attempted but went wrong (simulation exploded, lost connection, ...)
};

/// How the cloth came to rest after an action.
struct SettleStatus {
  bool settled = false;        ///< the rest criterion was met before the time cap
  double time = 0.0;           ///< [s] simulated (or real) time spent settling
  double max_speed = 0.0;      ///< [m/s] largest node speed when settling stopped
};

struct Outcome {
 public:
  OutcomeStatus status = OutcomeStatus::kOk;
  std::string reason;       ///< why it was refused or failed; empty when ok
  SettleStatus settle;
  double action_time = 0.0;  ///< [s] simulated (or real) time of the action, settling included
  double wall_time = 0.0;    ///< [s] wall-clock time to execute; for reports, never for decisions
  /// Per arm after the action (empty for a cell without arms): the gripper's tactile signal,
  /// true when cloth is held between the fingers (thesis 4.6.1's halting feedback).
  std::vector<bool> touch;
  /// Friction-limited grasps (sim: ClothWorldOptions::grip_normal_force > 0): held nodes that
  /// slipped out of a gripper during the action, and whether a gripper lost every node it held.
  /// A lost grasp is an outcome of the physics, not a failure: status stays kOk.
  int slipped_nodes = 0;
  bool grasp_lost = false;

  bool ok() const { return status == OutcomeStatus::kOk; }
  static Outcome Refused(std::string why) { return Make(OutcomeStatus::kRefused, std::move(why)); }
  static Outcome Failed(std::string why) { return Make(OutcomeStatus::kFailed, std::move(why)); }

 private:
  static Outcome Make(OutcomeStatus s, std::string why) {
    Outcome o;
    o.status = s;
    o.reason = std::move(why);
    return o;
  }
};

/// "ok", "refused" or "failed".
const char* ToString(OutcomeStatus status);

}  // namespace cb
