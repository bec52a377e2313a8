#pragma once
// Streams joint trajectories to the MotoROS motion server (port 50240 by default): checks the
// motion against the robot model's limits before anything is sent, then CHECK_MOTION_READY,
// START_TRAJ_MODE, one JOINT_TRAJ_PT_FULL (one arm) or JOINT_TRAJ_PT_FULL_EX (both arms) per
// time point with bounded, backed-off resends on BUSY, waits for the arms to arrive, and
// STOP_TRAJ_MODE (docs/hardware.md). Arm i is control group i.
//
// Safety: a lost connection, a timeout, a stale or failed state stream, an alarm or e-stop in
// ROBOT_STATUS, or any reply other than SUCCESS/BUSY abandons the trajectory: STOP_MOTION is
// sent when the link still works, the connection is closed, and the result says why. Nothing is
// ever resent after that: each Execute opens its own connection and streams only its own
// points, and a motion that does not start where the arm now is gets refused.

#include <cstdint>
#include <string>
#include <vector>

#include "cell/action.h"
#include "cell/outcome.h"
#include "hardware/motoman/gripper_io.h"
#include "hardware/motoman/state_reader.h"
#include "robot/collision.h"
#include "robot/robot_model.h"

namespace cb::hardware::motoman {

struct MotionClientOptions {
  std::string host = "127.0.0.1";
  int port = 50240;              ///< MotoROS motion server
  double connect_timeout = 2.0;  ///< [s]
  double reply_timeout = 1.0;    ///< [s] for each reply, and for each write
  int busy_retries = 50;         ///< resends of one point answered BUSY before giving up
  double busy_backoff = 0.005;   ///< [s] first wait after a BUSY, doubled per resend ...
  double busy_backoff_max = 0.1;  ///< [s] ... up to this
  double start_tolerance = 0.01;  ///< [rad] first waypoint vs the arm's feedback (per joint)
  double goal_tolerance = 0.01;   ///< [rad] last waypoint vs feedback to call a motion done
  double finish_margin = 2.0;     ///< [s] beyond the trajectory's duration to get there
  double stale_after = 0.5;       ///< [s] state stream silence that abandons a motion
  /// Validate and log every point, never connect or send (`state` may be null then: the
  /// start is checked against the feedback only when a state reader is given).
  bool dry_run = false;
  robot::CollisionOptions collision;  ///< for the arm-arm and arm-table check of every motion
  bool IsValid(std::string* why) const;
};

/// Where the client is.
enum class MotionState {
  kIdle,       ///< nothing executed yet
  kDone,       ///< the last motion reached its goal
  kRefused,    ///< the last motion failed validation: nothing was sent
  kAborted,    ///< the last motion was abandoned part-way (see reason); the arm was stopped
  kDryRun,     ///< the last motion was validated and logged, not sent
};

const char* ToString(MotionState s);

/// One logged event of a motion.
struct MotionEvent {
  double unix_time = 0;  ///< [s] since 1970 (system clock), for matching with other logs
  double t = 0;          ///< [s] since Execute began (steady clock)
  std::string what;      ///< "send JOINT_TRAJ_PT_FULL seq 3 t=0.40", "reply BUSY", ...
};

/// The result of one Execute.
struct MotionResult {
  MotionState state = MotionState::kIdle;
  std::string reason;       ///< why refused or aborted; empty otherwise
  int points_total = 0;     ///< trajectory points of the motion
  int points_accepted = 0;  ///< answered SUCCESS by the controller
  int busy_replies = 0;     ///< BUSY answers (each followed by a resend)
  double duration = 0;      ///< [s] wall time of Execute
  /// Per arm after the motion, the grippers' tactile signal (empty without gripper I/O, or in
  /// a dry run).
  std::vector<bool> touch;
  std::vector<MotionEvent> log;
  /// ok (done or dry run), refused, or failed (aborted), with the reason.
  Outcome ToOutcome() const;
};

/// The controller messages of a motion: one per distinct waypoint time of the arms (merged on a
/// common time line, an arm without a waypoint at a time is interpolated), JOINT_TRAJ_PT_FULL
/// for one arm, JOINT_TRAJ_PT_FULL_EX for two; sequence 0, 1, ...; velocities are the mean of
/// the adjacent segments' slopes (zero at both ends), accelerations zero. No checks here.
std::vector<sm::Message> TrajectoryMessages(const RobotMotionAction& motion);

/// The points as the controller gets them are float32: rounding can put a segment planned at
/// a velocity limit a few ppm over it (which MotoROS would refuse as INVALID_DATA_SPEED). Scales
/// every point's time by the smallest factor that brings the float32 values within the limits
/// and returns it (1 when nothing was needed); -1 when they exceed a limit by more than
/// rounding (1e-4), which validation in doubles has already excluded.
double FitVelocityLimitsOnTheWire(const robot::RobotModel& model,
                                  std::vector<sm::Message>* points);

/// A motion cut where a gripper acts: the trajectory up to a gripper command (re-timed from 0,
/// arms without a waypoint there interpolated), then the commands to apply on arrival. MotoROS
/// streams whole trajectories, so the grippers act between trajectories (docs/hardware.md).
struct MotionSegment {
  RobotMotionAction motion;  ///< no gripper commands left; no arms when nothing moves first
  std::vector<std::pair<int, GripperCommand>> commands;  ///< (arm, command) at its end
};
std::vector<MotionSegment> SplitAtGripperCommands(const RobotMotionAction& motion);

class MotionClient {
 public:
  /// `model` gives the joint and velocity limits; `state` (not owned, may be null only in
  /// dry-run mode) the arms' positions and the controller's status; `gripper` (not owned, may
  /// be null: motions with gripper commands are then refused) the grippers' I/O. Throws
  /// cb::Error for invalid options.
  MotionClient(const robot::RobotModel& model, MotionClientOptions options,
               const StateReader* state, GripperIo* gripper = nullptr);

  /// Validates, then (unless dry-run) streams the motion and waits for it to finish; where a
  /// waypoint commands a gripper, the motion is streamed in segments and the gripper acts in
  /// between (SplitAtGripperCommands); the touch signals are read at the end. Never throws for
  /// a bad motion, a controller or an I/O fault: the result says what happened.
  MotionResult Execute(const RobotMotionAction& motion);
  MotionState state() const { return state_; }
  const MotionClientOptions& options() const { return options_; }

  /// Why the motion must not be sent (empty when it may): arms, times, joint and velocity
  /// limits, gripper commands without gripper I/O, collisions along the motion, the start vs
  /// the feedback.
  std::string Validate(const RobotMotionAction& motion) const;

 private:
  MotionResult ExecuteTrajectory(const RobotMotionAction& motion);
  const robot::RobotModel& model_;
  MotionClientOptions options_;
  const StateReader* state_reader_;
  GripperIo* gripper_;
  MotionState state_ = MotionState::kIdle;
};

}  // namespace cb::hardware::motoman
