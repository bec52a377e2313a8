// Latency of the MotoROS link on loopback against the emulated controller (docs/hardware.md):
//  1. request -> reply: MOTO_MOTION_CTRL CHECK_MOTION_READY round trips on the motion port;
//  2. command -> first feedback: from sending a trajectory point that moves group 0 to the
//     first state-stream update (StateReader) whose position shows the move;
//  3. the state-stream rate the reader measures for several publishing rates;
//  4. MotionClient::Execute of a 0.2 s motion: wall time beyond the motion's own duration.
// A plain timing program (not Google Benchmark): each figure is a distribution over trials.
//
//   cmake --build build -j 1 --target hardware_latency && build/benchmarks/speed/hardware/hardware_latency

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <random>
#include <thread>
#include <vector>

#include "hardware/emulator/controller_emulator.h"
#include "hardware/motoman/motion_client.h"
#include "hardware/motoman/state_reader.h"
#include "robot/robot_model.h"

#include <spdlog/spdlog.h>

namespace {

using namespace cb::hardware;
using Clock = std::chrono::steady_clock;

double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

double CpuSeconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + t.tv_nsec * 1e-9;
}

void Print(const char* what, std::vector<double> v) {
  std::sort(v.begin(), v.end());
  auto q = [&](double p) { return v[static_cast<size_t>(p * (v.size() - 1))]; };
  double mean = 0;
  for (double x : v) mean += x / v.size();
  std::printf("%-44s n=%4zu  median %7.3f  mean %7.3f  p90 %7.3f  max %7.3f ms\n", what,
              v.size(), q(0.5), mean, q(0.9), v.back());
  std::fflush(stdout);
}

sm::MotionReply Exchange(sm::Link& link, const sm::Message& m) {
  link.Send(m, 1.0);
  const auto r = link.Receive(1.0);
  if (!r) throw cb::Error("no reply");
  return std::get<sm::MotionReply>(r->body);
}

sm::Message Ctrl(sm::Command c) {
  return sm::Request(sm::MotionCtrl{0, 0, static_cast<int32_t>(c), {}});
}

}  // namespace

int main() {
  spdlog::set_level(spdlog::level::warn);  // the motion log would drown the figures
  const double cpu0 = CpuSeconds();
  const Clock::time_point wall0 = Clock::now();
  const cb::robot::RobotModel model = cb::robot::RobotModel::LoadDefault();
  emulator::EmulatorOptions eo;
  eo.feedback_rate = 100;
  for (int a = 0; a < 2; ++a) {
    emulator::Joints j{};
    for (int i = 0; i < 6; ++i) j[i] = model.arm(a).home[i];
    eo.initial.push_back(j);
  }
  std::printf("emulated controller on loopback, 2 groups\n");

  {  // 1 and 2 at 100 Hz
    emulator::ControllerEmulator emu(eo);
    motoman::StateReaderOptions so;
    so.port = emu.state_port();
    motoman::StateReader reader(so);
    reader.Start();
    reader.WaitForUpdate(0, 1.0);
    sm::Link link(net::TcpStream::Connect("127.0.0.1", emu.motion_port(), 1.0, "motion"));
    std::vector<double> rtt;
    for (int k = 0; k < 2000; ++k) {
      const Clock::time_point t = Clock::now();
      Exchange(link, Ctrl(sm::Command::kCheckMotionReady));
      rtt.push_back(Ms(Clock::now() - t));
    }
    Print("CHECK_MOTION_READY request -> reply", rtt);

    Exchange(link, Ctrl(sm::Command::kStartTrajMode));
    std::vector<double> first;
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> phase(0.0, 1.0 / eo.feedback_rate);
    for (int k = 0; k < 100; ++k) {
      // a fresh update taken after the previous move ended
      reader.WaitForUpdate(reader.Snapshot().updates, 1.0);
      // then a random phase within the feedback period, or every trial would start just
      // after a feedback and wait a whole period
      std::this_thread::sleep_for(std::chrono::duration<double>(phase(rng)));
      const motoman::ControllerState s = reader.Snapshot();
      sm::JointTrajPtFull p;
      p.group = 0;
      p.valid_fields = sm::kValidTime | sm::kValidPosition | sm::kValidVelocity;
      for (int i = 0; i < 6; ++i) p.pos[i] = static_cast<float>(s.groups[0].pos[i]);
      const float start = p.pos[0];
      p.sequence = 0;
      p.time = 0;
      if (const sm::MotionReply r = Exchange(link, sm::Request(p)); r.result != 0)
        throw cb::Error("point 0 refused: " + sm::DescribeResult(r.result, r.subcode));
      p.sequence = 1;
      p.time = 0.02f;
      p.pos[0] = start + ((k % 2) ? -0.01f : 0.01f);
      const Clock::time_point t = Clock::now();
      if (Exchange(link, sm::Request(p)).result != 0) throw cb::Error("point 1 refused");
      uint64_t n = reader.Snapshot().updates;
      for (;;) {
        n = reader.WaitForUpdate(n, 1.0);
        if (std::abs(reader.Snapshot().groups[0].pos[0] - start) > 1e-6) break;
      }
      first.push_back(Ms(Clock::now() - t));
      std::this_thread::sleep_for(std::chrono::milliseconds(30));  // let the move end
    }
    Print("point sent -> first feedback showing it (100 Hz)", first);
    Exchange(link, Ctrl(sm::Command::kStopTrajMode));
  }

  for (double rate : {25.0, 50.0, 100.0, 250.0, 1000.0}) {  // 3
    emulator::EmulatorOptions o = eo;
    o.feedback_rate = rate;
    emulator::ControllerEmulator emu(o);
    motoman::StateReaderOptions so;
    so.port = emu.state_port();
    so.rate_window = 1000;
    motoman::StateReader reader(so);
    reader.Start();
    const uint64_t n0 = reader.WaitForUpdate(0, 1.0);
    const Clock::time_point t0 = Clock::now();
    std::this_thread::sleep_for(std::chrono::seconds(2));
    const motoman::ControllerState s = reader.Snapshot();
    const double span = std::chrono::duration<double>(Clock::now() - t0).count();
    std::printf("state stream at %6.0f Hz: %5.0f updates in %.2f s = %7.1f Hz (reader's "
                "rate_hz %7.1f)\n",
                rate, static_cast<double>(s.updates - n0), span, (s.updates - n0) / span,
                s.rate_hz);
    std::fflush(stdout);
  }

  {  // 4
    emulator::ControllerEmulator emu(eo);
    motoman::StateReaderOptions so;
    so.port = emu.state_port();
    motoman::StateReader reader(so);
    reader.Start();
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    motoman::MotionClientOptions mo;
    mo.port = emu.motion_port();
    motoman::MotionClient client(model, mo, &reader);
    std::vector<double> extra;
    for (int k = 0; k < 10; ++k) {
      cb::RobotMotionAction m;
      cb::ArmTrajectory t;
      t.arm = 0;
      const double base = reader.Snapshot().groups[0].pos[0];
      for (int s = 0; s <= 10; ++s) {
        cb::JointWaypoint w;
        w.time = 0.02 * s;
        w.q = model.arm(0).home;
        w.q[0] = base + ((k % 2) ? -0.002 : 0.002) * s;
        t.points.push_back(w);
      }
      m.arms = {t};
      const motoman::MotionResult r = client.Execute(m);
      if (r.state != motoman::MotionState::kDone) throw cb::Error("motion failed: " + r.reason);
      extra.push_back((r.duration - 0.2) * 1e3);
    }
    Print("Execute of a 0.2 s motion, beyond 0.2 s", extra);
  }
  std::printf("process CPU %.2f s over %.2f s wall\n", CpuSeconds() - cpu0,
              std::chrono::duration<double>(Clock::now() - wall0).count());
  return 0;
}
