#pragma once
// An emulated MotoROS controller on loopback (docs/hardware.md, "Emulator"): a motion server and
// a state server speaking simple_message, for tests and for trying the clients without a robot.
// It accepts trajectories the way MotoROS does (sequence 0 at the current position, then
// increasing sequences and times, BUSY when its queue is full), moves the joints linearly
// between the points' times on the wall clock, and publishes JOINT_FEEDBACK (or _EX) and
// ROBOT_STATUS at a set rate. Faults are injected on demand. No Bullet, no simulation: a later
// step may drive it from the simulated cell.

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "hardware/simple_message/link.h"

namespace cb::hardware::emulator {

using Joints = std::array<double, 10>;  ///< [rad], one group

struct EmulatorOptions {
  int groups = 2;                ///< control groups (arms), numbered 0..groups-1
  std::vector<Joints> initial;   ///< per group; empty: all zero
  double feedback_rate = 50;     ///< [Hz] of the state stream (MotoROS: 25)
  bool feedback_ex = false;      ///< publish JOINT_FEEDBACK_EX instead of one JOINT_FEEDBACK per group
  int queue_capacity = 8;        ///< points ahead of the motion before BUSY
  double start_tolerance = 1e-3; ///< [rad] sequence 0 vs the current position
  int motion_port = 0;           ///< 0: an ephemeral port (see motion_port())
  int state_port = 0;
  int io_port = 0;               ///< the I/O server (MotoROS: 50242)
  /// Grippers wired to the I/O, group i on entry i: writing `close_value` to `output` closes
  /// the fingers, and `touch_input` then reads 1 when cloth is between them
  /// (SetClothBetweenFingers), else 0.
  struct Gripper {
    int32_t output = 10010;
    int32_t touch_input = 27010;
    int32_t close_value = 1;
  };
  std::vector<Gripper> grippers;

  /// A plant behind the controller (the emulated cell drives the simulation with these). Both
  /// are called on the server's thread with no lock held; empty functions: no plant.
  /// At STOP_TRAJ_MODE, the trajectory just played: per point its time [s] and each group's
  /// joints, ending with the arms held at the last point for as long as they stood there before
  /// STOP_TRAJ_MODE (the client's hold). A trajectory stopped part-way (STOP_MOTION, a dropped
  /// connection, an alarm) is handed over as far as the arms played it, so the plant stays
  /// where the controller's arms are. Returns "" when the plant did it, else why not: the emulator then raises an alarm
  /// (code 9000) and answers STOP_TRAJ_MODE with ALARM, as a controller whose arm hit something.
  std::function<std::string(const std::vector<double>& times,
                            const std::vector<std::vector<Joints>>& joints)>
      on_trajectory;
  /// After a gripper's output was written: (gripper, closed). Returns whether cloth is now
  /// between its fingers (its touch input).
  std::function<bool(int gripper, bool closed)> on_gripper;
};

/// Faults on demand. `after_points` counts the trajectory points accepted in the current
/// trajectory: the fault fires when that many have been accepted (0: at once).
enum class FaultKind {
  kNone,
  kDropConnection,  ///< the motion server hangs up instead of answering a point
  kBusyStorm,       ///< the next `count` trajectory points are answered BUSY
  kAlarm,           ///< ROBOT_STATUS in_error (code `code`), motion stopped, points NOT_READY
  kEStop,           ///< ROBOT_STATUS e_stopped, servo power off, motion stopped
  kStallState,      ///< the state stream stops sending (the connection stays open)
  kMalformedState,  ///< the state stream sends a frame with a bad length field
  kTruncatedState,  ///< the state stream sends half a frame and hangs up
  kMalformedReply,  ///< a point is answered by a MOTO_MOTION_REPLY of a wrong length
  kIoFailure,       ///< every I/O request is answered with result FAILURE
};

struct Fault {
  FaultKind kind = FaultKind::kNone;
  int after_points = 0;
  int count = 0;       ///< BUSY replies of a storm
  int32_t code = 4100; ///< the alarm code
};

/// What the emulator has seen (for tests).
struct EmulatorStats {
  int motion_connections = 0;
  int state_connections = 0;
  int points_received = 0;   ///< every trajectory point message, accepted or not
  int points_accepted = 0;
  int busy_replies = 0;
  int stop_motion = 0;       ///< STOP_MOTION commands
  int io_requests = 0;       ///< MOTO_READ/WRITE_SINGLE_IO requests
  std::vector<std::string> received;  ///< "MOTO_MOTION_CTRL CHECK_MOTION_READY", "JOINT_TRAJ_PT_FULL seq 0", ...
};

class ControllerEmulator {
 public:
  /// Binds both servers on 127.0.0.1 and starts their threads; throws cb::Error.
  explicit ControllerEmulator(EmulatorOptions options = {});
  ~ControllerEmulator();
  ControllerEmulator(const ControllerEmulator&) = delete;
  ControllerEmulator& operator=(const ControllerEmulator&) = delete;

  int motion_port() const { return motion_listener_.port(); }
  int state_port() const { return state_listener_.port(); }
  int io_port() const { return io_listener_.port(); }

  /// Whether cloth lies between group `arm`'s fingers (what its touch input reads once closed).
  void SetClothBetweenFingers(int arm, bool cloth);
  /// The I/O element at `address` now (0 if never written).
  int32_t Io(int32_t address) const;
  /// Why the plant refused the last trajectory (on_trajectory's answer); empty when it did not.
  std::string plant_fault() const;

  /// Arms a fault (replacing one not yet fired).
  void Inject(const Fault& fault);
  /// Clears alarm and e-stop and resumes a stalled stream (the reset a person does).
  void Reset();
  /// Each group's joints now.
  std::vector<Joints> Positions() const;
  /// True while a trajectory has points ahead of the current time.
  bool Moving() const;
  EmulatorStats stats() const;
  void Stop();

 private:
  using Clock = std::chrono::steady_clock;
  struct Point {
    double time = 0;        ///< [s] the point's trajectory time
    std::vector<Joints> q;  ///< per group; groups not in the point hold their position
    Clock::time_point start, end;  ///< when the segment to this point runs
  };
  void MotionLoop();
  void StateLoop();
  void IoLoop();
  sm::Message HandleIo(const sm::Message& m);
  void UpdateTouchLocked();
  void Serve(sm::Link* link);
  sm::MotionReply Handle(const sm::Message& m, bool* hang_up, bool* malformed);
  sm::MotionReply HandlePoint(int32_t type, int32_t sequence,
                              const std::vector<sm::GroupPoint>& groups, bool* hang_up,
                              bool* malformed);
  std::vector<Joints> PositionsLocked(Clock::time_point now) const;
  /// Stops the arms where they are; with a plant, what they played of the trajectory so far
  /// waits in pending_plant_ for DeliverToPlant (called with no lock held).
  void FreezeLocked();
  void DeliverToPlant();
  struct PlantMotion {
    std::vector<double> times;
    std::vector<std::vector<Joints>> joints;
  };
  std::vector<PlantMotion> pending_plant_;
  void MaybeFireLocked();
  sm::RobotStatus StatusLocked() const;

  EmulatorOptions options_;
  net::TcpListener motion_listener_, state_listener_, io_listener_;
  std::atomic<bool> stop_{false};
  std::thread motion_thread_, state_thread_, io_thread_;
  std::map<int32_t, int32_t> io_;     ///< the I/O elements written or set so far
  std::vector<bool> cloth_between_;   ///< per gripper
  std::string plant_fault_;

  mutable std::mutex mutex_;
  std::vector<Joints> held_;       ///< where the arms are when no trajectory runs
  std::vector<Point> trajectory_;  ///< accepted points of the running trajectory
  Clock::time_point t0_;           ///< when point 0 was accepted
  bool traj_mode_ = false;
  int32_t last_sequence_ = -1;
  int accepted_in_traj_ = 0;  ///< points accepted in the current trajectory
  Fault fault_;
  bool fault_fired_ = false;
  int busy_left_ = 0;
  bool alarm_ = false, estop_ = false, stalled_ = false;
  int32_t alarm_code_ = 0;
  bool send_malformed_state_ = false, send_truncated_state_ = false;
  EmulatorStats stats_;
  Clock::time_point started_;
};

}  // namespace cb::hardware::emulator
