#pragma once
// The controller's state stream (MotoROS state server, port 50241 by default): JOINT_FEEDBACK,
// JOINT_FEEDBACK_EX and ROBOT_STATUS read on a thread of their own, with the update rate and
// the age of the last message tracked so that a stalled or silent stream is noticed
// (docs/hardware.md, "Safety").

#include <array>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "hardware/simple_message/link.h"

namespace cb::hardware::motoman {

struct StateReaderOptions {
  std::string host = "127.0.0.1";
  int port = 50241;              ///< MotoROS state server
  double connect_timeout = 2.0;  ///< [s]
  /// [s] a stream without feedback (or status) for longer is stale: motion is abandoned.
  /// MotoROS publishes every 40 ms, so 0.5 s is more than ten missed updates.
  double stale_after = 0.5;
  int rate_window = 20;  ///< updates over which rate_hz is measured
  bool IsValid(std::string* why) const;
};

/// One control group's last feedback (SI: rad, rad/s; float32 on the wire).
struct GroupState {
  bool seen = false;
  int valid_fields = 0;
  double time = 0;                 ///< [s] the controller's time stamp
  std::array<double, 10> pos{};    ///< [rad]
  std::array<double, 10> vel{};    ///< [rad/s], when valid_fields says so
};

/// What the stream has said so far, and how fresh it is.
struct ControllerState {
  bool connected = false;
  std::string fault;  ///< why the stream stopped (connection lost, malformed packet); empty
                      ///< while it runs
  std::array<GroupState, 4> groups{};  ///< by group number
  std::optional<sm::RobotStatus> status;
  double feedback_age = 1e300;  ///< [s] since the last feedback message
  double status_age = 1e300;    ///< [s] since the last ROBOT_STATUS
  double rate_hz = 0;           ///< state updates per second over the last rate_window
  uint64_t updates = 0;         ///< state updates (a group-0 JOINT_FEEDBACK or a _EX) so far
  uint64_t status_count = 0;
};

/// Empty when the state allows motion; otherwise why not: "state stream: <fault>", "state
/// stream stale: no feedback for 0.62 s (limit 0.50 s)", "controller e-stop is pressed",
/// "controller alarm (error code 4321)", "servo power is off", "controller: motion not
/// possible", "no ROBOT_STATUS received yet".
std::string StateProblem(const ControllerState& state, double stale_after);

/// Reads the state stream on a background thread. Thread-safe.
class StateReader {
 public:
  explicit StateReader(StateReaderOptions options = {});
  ~StateReader();
  StateReader(const StateReader&) = delete;
  StateReader& operator=(const StateReader&) = delete;

  /// Connects (throws cb::Error "state host:port: connect: ..." when it cannot) and starts the
  /// reading thread. A lost connection is not re-established: the state says why it stopped.
  void Start();
  /// Stops the thread and closes the connection.
  void Stop();
  /// A copy of the state with ages computed now.
  ControllerState Snapshot() const;
  /// Waits until `updates` exceeds `after` (or `timeout` [s] passed); returns the count.
  uint64_t WaitForUpdate(uint64_t after, double timeout) const;
  const StateReaderOptions& options() const { return options_; }

 private:
  void Run();
  void OnMessage(const sm::Message& m);

  using Clock = std::chrono::steady_clock;
  StateReaderOptions options_;
  sm::Link link_;
  std::thread thread_;
  mutable std::mutex mutex_;
  mutable std::condition_variable updated_;
  bool stop_ = false;
  ControllerState state_;
  std::optional<Clock::time_point> last_feedback_, last_status_;
  std::deque<Clock::time_point> arrivals_;
};

}  // namespace cb::hardware::motoman
