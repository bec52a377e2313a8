// Speed of the simulated cell (docs/simulation.md): step time of the default cloth, settle time,
// one grasp-lift-drop cycle and one pull (+ settle) from a crumpled benchmark state; step time
// of the garments (scenes/garments/) against the grid.
// Targets: pull + settle <= 1.5 s wall median; grasp-lift-drop cycle <= 2 s wall median.
// Run: build-*/benchmarks/speed/sim/sim_speed --benchmark_repetitions=5
//        --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <string>

#include "sim/actions.h"
#include "sim/crumple.h"
#include "sim/snapshot.h"

namespace cb::sim {
namespace {

const std::string kState = std::string(CB_SOURCE_DIR) + "/scenes/flatten8/state3.snap";

ClothWorldOptions Options(const benchmark::State& state) {
  ClothWorldOptions o;
  o.solver_iterations = static_cast<int>(state.range(0));
  o.self_collision = static_cast<SelfCollision>(state.range(1));  // 0 off, 1 node-node, 2 node-face
  return o;
}

// One step of a crumpled cloth resting on the table (contacts everywhere).
void BM_Step(benchmark::State& state) {
  auto w = WorldFromSnapshot(LoadSnapshot(kState), Options(state));
  for (auto _ : state) w->Step(1);
  state.counters["layer_pen_3mm"] = LayerPenetration(w->material(), w->NodePositions(), 0.003);
}
BENCHMARK(BM_Step)
    ->ArgNames({"iters", "self"})
    ->Args({4, 0})
    ->Args({10, 0})
    ->Args({4, 1})
    ->Args({10, 2})
    ->Args({2, 0})
    ->Unit(benchmark::kMillisecond);

// A fresh world from a snapshot (what each flattening trial does first).
void BM_WorldFromSnapshot(benchmark::State& state) {
  const Snapshot s = LoadSnapshot(kState);
  for (auto _ : state) benchmark::DoNotOptimize(WorldFromSnapshot(s));
}
BENCHMARK(BM_WorldFromSnapshot)->Unit(benchmark::kMillisecond);

// Settle of a flat cloth dropped from 5 cm (the settle criterion's early exit).
void BM_SettleDrop(benchmark::State& state) {
  double sim = 0;
  for (auto _ : state) {
    state.PauseTiming();
    ClothWorld w(ClothMaterial{}, Options(state), 0.05);
    state.ResumeTiming();
    sim = w.Settle(SettleOptions{}).time;
  }
  state.counters["sim_s"] = sim;
}
BENCHMARK(BM_SettleDrop)
    ->ArgNames({"iters", "self"})
    ->Args({4, 0})
    ->Args({10, 0})
    ->Unit(benchmark::kMillisecond);

// One in-plane pull of 0.15 m at 0.2 m/s from a crumpled border, released and settled.
void BM_PullAndSettle(benchmark::State& state) {
  const Snapshot s = LoadSnapshot(kState);
  double sim = 0, settled = 0;
  for (auto _ : state) {
    state.PauseTiming();
    auto w = WorldFromSnapshot(s, Options(state));
    // the cloth's +x-most node: a border point
    const auto p = w->NodePositions();
    size_t k = 0;
    for (size_t i = 0; i < p.size(); ++i)
      if (p[i].x() > p[k].x()) k = i;
    PullAction pull;
    pull.grasp_point = p[k].cast<double>();
    pull.displacement = Eigen::Vector2d(0.15, 0.0);
    pull.speed = 0.2;
    state.ResumeTiming();
    const Outcome out = ExecutePull(w.get(), pull);
    sim = out.action_time;
    settled = out.settle.settled;
  }
  state.counters["sim_s"] = sim;
  state.counters["settled"] = settled;
}
BENCHMARK(BM_PullAndSettle)
    ->ArgNames({"iters", "self"})
    ->Args({4, 0})
    ->Args({10, 0})
    ->Args({4, 1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

// One grasp-lift-drop cycle (0.2 m lift at 0.5 m/s, 0.1 m sideways), released and settled.
void BM_GraspLiftDrop(benchmark::State& state) {
  const Snapshot s = LoadSnapshot(kState);
  double sim = 0, settled = 0;
  for (auto _ : state) {
    state.PauseTiming();
    auto w = WorldFromSnapshot(s, Options(state));
    GraspLiftDropAction a;
    a.grasp_point = w->NodePositions()[1000].cast<double>();
    a.lift_height = 0.2;
    a.sideways = Eigen::Vector2d(0.1, 0.0);
    a.speed = 0.5;
    state.ResumeTiming();
    const Outcome out = ExecuteGraspLiftDrop(w.get(), a);
    sim = out.action_time;
    settled = out.settle.settled;
  }
  state.counters["sim_s"] = sim;
  state.counters["settled"] = settled;
}
BENCHMARK(BM_GraspLiftDrop)
    ->ArgNames({"iters", "self"})
    ->Args({4, 0})
    ->Args({10, 0})
    ->Args({4, 1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

// Garments (scenes/garments/) against the grid cloth: one step (default 10 iterations) of a
// cloth crumpled by one random grasp-lift-drop (seed 1), resting on the table. Arg: 0 = grid
// cotton (2430 nodes), 1 = towel, 2 = t-shirt, 3 = shorts.
void BM_GarmentStep(benchmark::State& state) {
  static const char* kNames[] = {"", "towel", "tshirt", "shorts"};
  const std::string name = kNames[state.range(0)];
  const ClothMaterial m =
      name.empty()
          ? ClothMaterial{}
          : LoadMaterialYaml(std::string(CB_SOURCE_DIR) + "/scenes/garments/" + name + ".yaml");
  auto w = WorldFromSnapshot(MakeCrumpled(m, 1, 1));
  for (auto _ : state) w->Step(1);
  state.SetLabel(name.empty() ? "grid" : name);
  state.counters["nodes"] = w->NodeCount();
}
BENCHMARK(BM_GarmentStep)->ArgName("garment")->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cb::sim

BENCHMARK_MAIN();
