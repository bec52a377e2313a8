// Speed of the OSMesa depth camera (docs/rendering.md "Speed"): a 54 x 45-node cloth
// (thesis 3.3; 4664 triangles) on a table box, at 640 x 480, 1280 x 960 and 2048 x 1536.
//   render_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "sim/render/depth_renderer.h"

namespace cb::sim {
namespace {

// The cloth as the physics hands it over: the thesis grid with a few folds, 3 cm above the table.
TriangleMesh Cloth() {
  TriangleMesh m = TriangleMesh::Grid(54, 45, 0.6f, 0.5f, MeshLabel::kCloth);
  for (auto& v : m.vertices)
    v.z() = 0.03f + 0.012f * std::sin(41.9f * v.x()) * std::cos(31.4f * v.y());
  return m;
}

TriangleMesh Table() {
  return TriangleMesh::Box({0, 0, -0.05f}, {1.6f, 1.2f, 0.1f}, MeshLabel::kTable);
}

// Args: width, height, rgb (0/1), moving (0/1: every cloth vertex moves each frame, as after a
// simulation step; 0: nothing changes, no upload).
void BM_Render(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  DepthRendererOptions o;
  o.render_rgb = state.range(2) != 0;
  const bool moving = state.range(3) != 0;
  DepthRenderer r(CameraModel::DefaultOverhead(w, h), o);
  const TriangleMesh table = Table();
  TriangleMesh cloth = Cloth();
  r.Render({&table, &cloth});  // the first frame (shader JIT) is measured by BM_FirstFrame
  float dz = 0;
  int64_t bytes = 0;
  for (auto _ : state) {
    if (moving) {
      dz = dz > 0 ? -1e-4f : 1e-4f;
      for (auto& v : cloth.vertices) v.z() += dz;
    }
    Frame f = r.Render({&table, &cloth});
    benchmark::DoNotOptimize(f.depth.data);
    bytes += r.last_stats().bytes_uploaded;
  }
  state.counters["upload_kB"] =
      benchmark::Counter(static_cast<double>(bytes) / 1e3, benchmark::Counter::kAvgIterations);
  state.SetLabel(std::string(o.render_rgb ? "depth+mask+rgb" : "depth+mask") +
                 (moving ? ", cloth moving" : ", static"));
}
BENCHMARK(BM_Render)
    ->ArgNames({"w", "h", "rgb", "moving"})
    ->Args({640, 480, 0, 1})
    ->Args({640, 480, 1, 1})
    ->Args({640, 480, 0, 0})
    ->Args({1280, 960, 0, 1})
    ->Args({1280, 960, 1, 1})
    ->Args({2048, 1536, 0, 1})
    ->Args({2048, 1536, 1, 1})
    ->MeasureProcessCPUTime()  // CPU column: all threads (llvmpipe rasterises in its own)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// Fixed costs: clearing and reading back an empty frame (no geometry).
void BM_EmptyFrame(benchmark::State& state) {
  DepthRendererOptions o;
  o.render_rgb = state.range(2) != 0;
  DepthRenderer r(CameraModel::DefaultOverhead(static_cast<int>(state.range(0)),
                                               static_cast<int>(state.range(1))),
                  o);
  r.Render({});
  for (auto _ : state) {
    Frame f = r.Render({});
    benchmark::DoNotOptimize(f.depth.data);
  }
}
BENCHMARK(BM_EmptyFrame)
    ->ArgNames({"w", "h", "rgb"})
    ->Args({640, 480, 0})
    ->Args({640, 480, 1})
    ->Args({2048, 1536, 0})
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// A new renderer and its first frame (context, FBO, shader compile and JIT, first upload).
// Later iterations may profit from Mesa's shader caches; the cold figure is the custom context
// "cold_first_frame_ms" printed in the header.
void BM_FirstFrame(benchmark::State& state) {
  const TriangleMesh table = Table();
  const TriangleMesh cloth = Cloth();
  for (auto _ : state) {
    DepthRenderer r(CameraModel::DefaultOverhead());
    Frame f = r.Render({&table, &cloth});
    benchmark::DoNotOptimize(f.depth.data);
  }
}
BENCHMARK(BM_FirstFrame)
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(10);

// Depth precision of each DepthSource: largest error against ray-plane intersection over a
// table plane seen obliquely from 1.0 to 3.5 m (counter max_err_um), and the time per frame.
void BM_DepthSource(benchmark::State& state) {
  CameraModel cam = CameraModel::LookAt(640, 480, 1.0, {0.3, -1.2, 1.0}, {0, 0, 0}, {0, 0, 1});
  DepthRendererOptions o;
  o.render_rgb = false;
  o.depth_source = static_cast<DepthSource>(state.range(0));
  DepthRenderer r(cam, o);
  TriangleMesh plane;
  plane.label = MeshLabel::kTable;
  plane.vertices = {{-6, -6, 0}, {6, -6, 0}, {6, 6, 0}, {-6, 6, 0}};
  plane.triangles = {{0, 1, 2}, {0, 2, 3}};
  Frame f;
  for (auto _ : state) {
    f = r.Render({&plane});
    benchmark::DoNotOptimize(f.depth.data);
  }
  double worst = 0, zmin = 1e9, zmax = 0;
  const Eigen::Vector3d o_w = cam.world_T_camera.translation();
  for (int v = 0; v < f.depth.rows; ++v) {
    for (int u = 0; u < f.depth.cols; ++u) {
      const Eigen::Vector3d d = cam.world_T_camera.linear() *
                                Eigen::Vector3d((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
      const double t = -o_w.z() / d.z();
      const float got = f.depth.at<float>(v, u);
      if (!(t > 0 && t < o.far_clip)) continue;
      if (!std::isfinite(got)) {
        worst = std::numeric_limits<double>::infinity();
        continue;
      }
      worst = std::max(worst, std::abs(got - t));
      zmin = std::min(zmin, t);
      zmax = std::max(zmax, t);
    }
  }
  state.counters["max_err_um"] = worst * 1e6;
  state.counters["z_min_m"] = zmin;
  state.counters["z_max_m"] = zmax;
  static const char* kNames[] = {"eye-z float (R32F)", "depth buffer 32F", "depth buffer 24"};
  state.SetLabel(kNames[state.range(0)]);
}
BENCHMARK(BM_DepthSource)
    ->DenseRange(0, 2)
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cb::sim

int main(int argc, char** argv) {
  // Cold first frame of the process, before any benchmark has warmed Mesa up.
  {
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    cb::sim::DepthRenderer r(cb::CameraModel::DefaultOverhead());
    const auto t1 = Clock::now();
    const cb::sim::TriangleMesh table = cb::sim::Table(), cloth = cb::sim::Cloth();
    r.Render({&table, &cloth});
    const auto t2 = Clock::now();
    r.Render({&table, &cloth});
    const auto t3 = Clock::now();
    auto ms = [](auto d) {
      return std::to_string(std::chrono::duration<double, std::milli>(d).count());
    };
    benchmark::AddCustomContext("cold_construct_ms", ms(t1 - t0));
    benchmark::AddCustomContext("cold_first_frame_ms", ms(t2 - t1));
    benchmark::AddCustomContext("second_frame_ms", ms(t3 - t2));
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
