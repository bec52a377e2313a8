#pragma once
// One shape for every policy: the episode loop (benchmarks/episode/) shows the
// policy an Observation, the policy answers with a Decision: actions to execute in order, or a
// halt with its reason. Policies see what a real robot can know (frames, the parse, joints,
// touch signals, the outcomes of their own actions), never simulator state.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cell/action.h"
#include "cell/cell.h"
#include "cell/frame.h"
#include "cell/outcome.h"
#include "perception/parse.h"

namespace cb::policies {

/// Why an episode ended. The names (HaltName) are stable: they are written into trial records
/// (docs/trials_format.md) and read back by the reports.
enum class HaltReason {
  kNone,                  ///< "" the episode goes on
  // the episode loop's own
  kOutOfView,             ///< "out_of_view": cloth on the image border
  kMaxIterations,         ///< "max_iterations": the action budget is spent
  kActionRefused,         ///< "action_refused": the cell refused an action
  kActionFailed,          ///< "action_failed": an action went wrong (the trial failed)
  kError,                 ///< "error": an exception ended the trial (the trial failed)
  // flattening policies
  kNoWrinkle,             ///< "no_wrinkle": perception found no wrinkle
  kTarget,                ///< "target": the global-flatness target is reached
  kFlat,                  ///< "flat": every flattening distance is below the halting one
  kNoAction,              ///< "no_action": no pull can be made (no border point, ...)
  kNoGeometry,            ///< "no_geometry": the wrinkle does not lie over the cloth
  kNoRobot,               ///< "no_robot": the cell has no arms
  kNoPlan,                ///< "no_plan": nothing the planner accepts
  // grasping
  kSuccess,               ///< "success": the grasp held
  kNoCandidates,          ///< "no_candidates": the parse found no grasp candidate
  kNoPlannableCandidate,  ///< "no_plannable_candidate": every candidate was refused
  kRetreatFailed,         ///< "retreat_failed": the arm could not go home
  kMaxAttempts,           ///< "max_attempts": the policy's attempts are spent
};

/// The stable name of a halt reason ("" for kNone).
const char* HaltName(HaltReason reason);
/// The halt reason of a name; throws cb::Error naming the accepted names for an unknown one.
HaltReason HaltFromName(const std::string& name);

/// What the policy sees before a decision.
struct Observation {
  const Frame* frame = nullptr;               ///< the latest capture (never null)
  const perception::Parse* parse = nullptr;   ///< its parse (never null)
  bool fresh = true;  ///< the frame was captured for this decision (else an earlier one)
  RobotState robot;   ///< joints, gripper openings, touch signals now (empty: no arms)
  const robot::RobotModel* model = nullptr;   ///< the cell's arms (null: none)
  /// Outcomes of the previous decision's actions, in order (empty at the first decision).
  std::vector<Outcome> last_outcomes;
  int iteration = 0;  ///< decisions made before this one
  /// False once the episode's action budget is spent: the policy then only says whether its
  /// task is done (a halt) or returns no action, and the loop ends "max_iterations".
  bool may_act = true;
};

/// What the policy decided.
struct Decision {
  std::vector<Action> actions;  ///< executed in order; the first one not ok stops the rest
  HaltReason halt = HaltReason::kNone;  ///< set: the episode ends, `actions` are ignored
  std::string why;    ///< human-readable reason (of the halt, or of the choice)
  std::string kind;   ///< the policy's short label ("pull", "dual", "single", "approach", ...)
  /// Capture and parse a new frame before the next decision (false: the next decision sees
  /// the same frame, e.g. closing the gripper right after the approach).
  bool observe_next = true;
  /// A refused action ends the episode ("action_refused"); false: the policy sees the refusal
  /// in its next observation and decides what to do.
  bool stop_on_refusal = true;
  /// The policy's own account of the decision, written into the iteration record
  /// (docs/trials_format.md documents each policy's fields).
  nlohmann::json details = nlohmann::json::object();
};

/// A policy. One object per episode thread; Reset() before each episode.
class Policy {
 public:
  virtual ~Policy() = default;
  /// A short stable name ("single-arm-pull", "dual-arm", "grasping", ...).
  virtual std::string Name() const = 0;
  /// Forgets everything of the previous episode.
  virtual void Reset() {}
  /// Decides from what a robot can know. Never throws for bad input (it halts with a reason).
  virtual Decision Decide(const Observation& observation) = 0;
  /// What the policy makes of the outcomes of its last decision's actions (it may update its
  /// state, e.g. count missed grasps); written into the iteration record. Default: nothing.
  virtual nlohmann::json Judge(const std::vector<Outcome>& outcomes) {
    (void)outcomes;
    return nlohmann::json::object();
  }
};

}  // namespace cb::policies
