// Speed and success of the robot/ kinematics (docs/robot.md): IK on 1000 random reachable
// targets (FK of random in-limit configurations, seed 1) solved from home, gripper-down targets
// over the cloth area from home, IK tracking a Cartesian path (seeded with the previous answer),
// FK and the collision check. Per-solve times are measured one by one so that the median is
// reported (counters median_ms, p90_ms, max_ms) beside the success rate; they are the thread's
// CPU time (CLOCK_THREAD_CPUTIME_ID), which a machine shared with other jobs does not inflate.
//
//   ninja -C build-robot robot_speed && build-robot/benchmarks/speed/robot/robot_speed

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <random>
#include <vector>

#include "robot/collision.h"
#include "robot/ik.h"
#include "robot/trajectory.h"

namespace cb::robot {
namespace {

constexpr double kPi = 3.14159265358979323846;

const RobotModel& Model() {
  static const RobotModel m = RobotModel::LoadDefault();
  return m;
}

struct Target {
  int arm;
  Eigen::Isometry3d pose;
};

std::vector<Target> RandomTargets(int n) {
  const RobotModel& m = Model();
  std::mt19937_64 rng(1);
  std::vector<Target> t;
  for (int k = 0; k < n; ++k) {
    const int arm = k % 2;
    ArmJoints q;
    for (int i = 0; i < 6; ++i) {
      const JointLimit& l = m.arm(arm).limits[i];
      q[i] = std::uniform_real_distribution<double>(l.lower, l.upper)(rng);
    }
    t.push_back({arm, m.ForwardKinematics(arm, q)});
  }
  return t;
}

Eigen::Isometry3d Down(double x, double y, double z, double yaw) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(Eigen::Vector3d(x, y, z));
  t.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  t.rotate(Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitY()));
  return t;
}

std::vector<Target> ClothAreaTargets() {
  std::vector<Target> t;
  for (int arm = 0; arm < 2; ++arm)
    for (double x = -0.35; x <= 0.351; x += 0.05)
      for (double y = -0.30; y <= 0.301; y += 0.05)
        for (double z : {0.0, 0.1, 0.25})
          for (double yaw : {0.0, kPi / 4, kPi / 2, -3 * kPi / 4})
            t.push_back({arm, Down(x, y, z, yaw)});
  return t;
}

double ThreadCpuMs() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

/// Solves every target from home, one timing per solve; counters: success rate and the
/// median / 90th percentile / max / mean solve time.
void SolveAll(benchmark::State& state, const std::vector<Target>& targets) {
  const RobotModel& m = Model();
  std::vector<double> ms;
  int ok = 0, n = 0;
  for (auto _ : state) {
    for (const Target& t : targets) {
      const double t0 = ThreadCpuMs();
      IkResult r = SolveIk(m, t.arm, t.pose, m.arm(t.arm).home);
      benchmark::DoNotOptimize(r);
      ms.push_back(ThreadCpuMs() - t0);
      ok += r.ok;
      ++n;
    }
  }
  std::sort(ms.begin(), ms.end());
  double sum = 0;
  for (double v : ms) sum += v;
  state.counters["targets"] = static_cast<double>(targets.size());
  state.counters["success_rate"] = static_cast<double>(ok) / n;
  state.counters["median_ms"] = ms[ms.size() / 2];
  state.counters["p90_ms"] = ms[ms.size() * 9 / 10];
  state.counters["max_ms"] = ms.back();
  state.counters["mean_ms"] = sum / n;
}

void BM_IkRandomReachableFromHome(benchmark::State& state) {
  static const std::vector<Target> targets = RandomTargets(1000);
  SolveAll(state, targets);
}
BENCHMARK(BM_IkRandomReachableFromHome)->Unit(benchmark::kMillisecond)->Iterations(2);

void BM_IkGripperDownClothAreaFromHome(benchmark::State& state) {
  static const std::vector<Target> targets = ClothAreaTargets();
  SolveAll(state, targets);
}
BENCHMARK(BM_IkGripperDownClothAreaFromHome)->Unit(benchmark::kMillisecond)->Iterations(2);

/// IK along a 0.5 m straight gripper-down line in 1 cm steps, each seeded with the previous
/// solution (what PlanCartesianPath does): time per step.
void BM_IkTrackingLine(benchmark::State& state) {
  const RobotModel& m = Model();
  const IkResult first = SolveIk(m, 0, Down(-0.3, -0.2, 0.05, 0), m.arm(0).home);
  int ok = 0, n = 0;
  for (auto _ : state) {
    ArmJoints q = first.q;
    for (int k = 0; k <= 50; ++k) {
      IkResult r = SolveIk(m, 0, Down(-0.3 + 0.01 * k, -0.2 + 0.004 * k, 0.05, 0), q);
      ok += r.ok;
      ++n;
      if (r.ok) q = r.q;
    }
  }
  state.counters["success_rate"] = static_cast<double>(ok) / n;
  state.counters["steps"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_IkTrackingLine)->Unit(benchmark::kMillisecond);

/// PlanCartesianPath over the same kind of line (0.5 m, 1 cm samples, collision checks against
/// the other arm at home, timing): the whole plan.
void BM_PlanCartesianLine(benchmark::State& state) {
  const RobotModel& m = Model();
  const IkResult first = SolveIk(m, 0, Down(-0.3, -0.2, 0.05, 0), m.arm(0).home);
  const std::vector<ToolWaypoint> w = {{Down(0.2, 0.0, 0.05, 0.5), GripperCommand::kClose}};
  int ok = 0, n = 0;
  for (auto _ : state) {
    PlannedPath p = PlanCartesianPath(m, 0, first.q, w, {m.arm(1).home});
    ok += p.ok;
    ++n;
    benchmark::DoNotOptimize(p);
  }
  state.counters["success_rate"] = static_cast<double>(ok) / n;
}
BENCHMARK(BM_PlanCartesianLine)->Unit(benchmark::kMillisecond);

void BM_ForwardKinematics(benchmark::State& state) {
  const RobotModel& m = Model();
  ArmJoints q = {0.1, 0.5, -0.2, 0.3, 1.0, 0.4};
  for (auto _ : state) {
    q[0] += 1e-9;
    benchmark::DoNotOptimize(m.ForwardKinematics(0, q));
  }
}
BENCHMARK(BM_ForwardKinematics);

void BM_InCollisionDualArm(benchmark::State& state) {
  const RobotModel& m = Model();
  const IkResult l = SolveIk(m, 0, Down(-0.1, 0.0, 0.05, 0), m.arm(0).home);
  const IkResult r = SolveIk(m, 1, Down(0.1, 0.0, 0.05, 0), m.arm(1).home);
  const std::vector<ArmJoints> q = {l.q, r.q};
  for (auto _ : state) benchmark::DoNotOptimize(InCollision(m, q));
}
BENCHMARK(BM_InCollisionDualArm)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace cb::robot

BENCHMARK_MAIN();
