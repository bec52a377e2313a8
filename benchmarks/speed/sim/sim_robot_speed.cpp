// Speed of the simulated arms: one grasp cycle of the dual-arm cell's left arm on a crumpled
// benchmark state (home -> 10 cm above the highest cloth point -> down until the fingertips are
// 1 cm below it -> close -> lift 10 cm -> hold 1 s, thesis 4.5.1 height-priority grasp), wall
// time of the three RobotMotionActions through SimCell::Execute (planning and cell set-up are
// outside the timed region). Motions come from the test helpers' FK-based IK.
// Run: build-*/benchmarks/speed/sim/sim_robot_speed --benchmark_repetitions=5
//        --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "sim/sim_cell.h"
#include "sim/snapshot.h"
#include "tests/sim/robot/fk_motions.h"

namespace cb::sim {
namespace {

const std::string kState = std::string(CB_SOURCE_DIR) + "/scenes/flatten8/state3.snap";
const std::string kUrdf = std::string(CB_SOURCE_DIR) + "/urdf/clopema.urdf";

Eigen::Isometry3d Down(const Eigen::Vector3d& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
  t.translation() = p;
  return t;
}

// The cycle's three motions (empty when IK fails); every run starts from the same state, so
// the same joints.
std::vector<RobotMotionAction> PlanCycle(const Snapshot& snap, const SimCellOptions& options) {
  // the highest node (thesis 4.5.1, height priority)
  Eigen::Vector3d top(0, 0, -1);
  for (const Eigen::Vector3f& p : snap.state.positions)
    if (p.z() > top.z()) top = p.cast<double>();
  const Eigen::Vector3d grasp(top.x(), top.y(), std::max(0.0, top.z() - 0.01));

  std::vector<RobotMotionAction> cycle(3);
  {
    SimCell plan(snap, options);
    const robot::RobotModel& m = *plan.robot_model();
    const ArmJoints home = plan.Robot().joints[0];
    const ArmTrajectory approach =
        testing::JointMove(m, 0, home, Down(grasp + Eigen::Vector3d(0, 0, 0.1)));
    const ArmTrajectory down =
        testing::Line(m, 0, approach.points.back().q, Down(grasp), GripperCommand::kClose, 0.1);
    const ArmTrajectory lift =
        testing::Line(m, 0, down.points.back().q, Down(grasp + Eigen::Vector3d(0, 0, 0.1)));
    if (approach.points.empty() || down.points.empty() || lift.points.empty()) return {};
    cycle[0].arms = {approach};
    cycle[1].arms = {down};
    cycle[2].arms = {lift};
    cycle[2].hold_time = 1.0;
  }
  return cycle;
}

SimCellOptions ArmOptions() {
  SimCellOptions o;
  o.urdf = kUrdf;
  return o;
}

void BM_GraspCycle(benchmark::State& state) {
  const Snapshot snap = LoadSnapshot(kState);
  const SimCellOptions options = ArmOptions();
  const std::vector<RobotMotionAction> cycle = PlanCycle(snap, options);
  if (cycle.empty()) {
    state.SkipWithError("no IK solution for the grasp cycle");
    return;
  }
  double sim_time = 0;
  int held = 0;
  for (auto _ : state) {
    state.PauseTiming();
    SimCell cell(snap, options);
    state.ResumeTiming();
    sim_time = 0;
    for (const RobotMotionAction& a : cycle) {
      const Outcome out = cell.Execute(a);
      if (!out.ok()) {
        state.SkipWithError(out.reason.c_str());
        return;
      }
      sim_time += out.action_time;
    }
    held = static_cast<int>(cell.world().HeldNodes(0).size());
  }
  state.counters["sim_time_s"] = sim_time;
  state.counters["held_nodes"] = held;
}
BENCHMARK(BM_GraspCycle)->Iterations(1)->Unit(benchmark::kMillisecond);

// The validation part alone: limits, velocities, fingertips and robot::InCollision at every
// waypoint and simulation step of the approach (the longest motion of the cycle).
void BM_ValidateApproach(benchmark::State& state) {
  const Snapshot snap = LoadSnapshot(kState);
  const SimCellOptions options = ArmOptions();
  const std::vector<RobotMotionAction> cycle = PlanCycle(snap, options);
  if (cycle.empty()) {
    state.SkipWithError("no IK solution for the grasp cycle");
    return;
  }
  SimCell cell(snap, options);
  const double dt = cell.world().options().time_step;
  std::string why;
  for (auto _ : state) benchmark::DoNotOptimize(cell.arms()->Validate(cycle[0], dt, &why));
  state.counters["motion_s"] = cycle[0].arms[0].points.back().time;
}
BENCHMARK(BM_ValidateApproach)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cb::sim

BENCHMARK_MAIN();
