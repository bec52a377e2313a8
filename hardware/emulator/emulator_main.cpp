// cb_motoros_emulator: runs the emulated MotoROS controller (controller_emulator.h) on
// 127.0.0.1 until Ctrl-C, so that the clients can be tried without a robot
// (docs/hardware.md, "Running the emulator").
//
//   cb_motoros_emulator --motion-port 50240 --state-port 50241 --rate 25 [--fault alarm --after 5]

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <map>
#include <thread>

#include "hardware/emulator/controller_emulator.h"

namespace {
volatile std::sig_atomic_t g_stop = 0;
}

int main(int argc, char** argv) {
  using namespace cb::hardware::emulator;
  CLI::App app{"Emulated MotoROS controller (simple_message on loopback)"};
  EmulatorOptions o;
  o.motion_port = 50240;
  o.state_port = 50241;
  o.feedback_rate = 25;
  std::string fault = "none";
  Fault f;
  app.add_option("--motion-port", o.motion_port, "motion server port (0: any)");
  app.add_option("--state-port", o.state_port, "state server port (0: any)");
  app.add_option("--rate", o.feedback_rate, "state stream rate [Hz]");
  app.add_option("--groups", o.groups, "control groups (arms)")->check(CLI::Range(1, 4));
  app.add_flag("--feedback-ex", o.feedback_ex, "publish JOINT_FEEDBACK_EX");
  app.add_option("--queue", o.queue_capacity, "points queued before BUSY");
  const std::map<std::string, FaultKind> kinds = {
      {"none", FaultKind::kNone},           {"drop", FaultKind::kDropConnection},
      {"busy", FaultKind::kBusyStorm},      {"alarm", FaultKind::kAlarm},
      {"estop", FaultKind::kEStop},         {"stall", FaultKind::kStallState},
      {"malformed-state", FaultKind::kMalformedState},
      {"truncated-state", FaultKind::kTruncatedState},
      {"malformed-reply", FaultKind::kMalformedReply}};
  app.add_option("--fault", fault, "fault to inject")
      ->check(CLI::IsMember({"none", "drop", "busy", "alarm", "estop", "stall", "malformed-state",
                             "truncated-state", "malformed-reply"}));
  app.add_option("--after", f.after_points, "points accepted before the fault fires");
  app.add_option("--count", f.count, "BUSY replies of a busy storm");
  CLI11_PARSE(app, argc, argv);
  try {
    ControllerEmulator emu(o);
    f.kind = kinds.at(fault);
    if (f.kind != FaultKind::kNone) emu.Inject(f);
    std::printf("emulated controller: motion 127.0.0.1:%d, state 127.0.0.1:%d, %g Hz, fault %s\n",
                emu.motion_port(), emu.state_port(), o.feedback_rate, fault.c_str());
    std::fflush(stdout);
    std::signal(SIGINT, [](int) { g_stop = 1; });
    std::signal(SIGTERM, [](int) { g_stop = 1; });
    while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const EmulatorStats s = emu.stats();
    std::printf("points received %d, accepted %d, BUSY %d, STOP_MOTION %d\n", s.points_received,
                s.points_accepted, s.busy_replies, s.stop_motion);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cb_motoros_emulator: %s\n", e.what());
    return 1;
  }
  return 0;
}
