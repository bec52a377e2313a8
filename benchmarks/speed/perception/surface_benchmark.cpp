// Speed of the surface stages on a wrinkled cloth (thesis 3.5 / App. A), one thread.
//
// Run: surface_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// (CB_BENCH_DEFAULT_MALLOC=1 keeps glibc's default trimming, see main()).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <opencv2/core.hpp>
#include <random>

#include "perception/surface/surface.h"

namespace {

// A 0.5 x 0.4 m cloth with a dozen crossing wrinkles (5-15 mm high) and 0.5 mm depth noise,
// seen from 1 m straight down at width x height (60 degree lens). The depth is written directly
// (z = 1 - h at the pixel's table point): geometry exactness does not matter for timing.
cb::Frame WrinkledCloth(int width, int height) {
  cb::Frame f;
  f.camera = cb::CameraModel::DefaultOverhead(width, height);
  f.depth = cv::Mat(height, width, CV_32F);
  f.mask = cv::Mat::zeros(height, width, CV_8U);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0, 5e-4);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const double x = (u - f.camera.cx) / f.camera.fx, y = -(v - f.camera.cy) / f.camera.fy;
      double h = 0.002;
      for (int k = 0; k < 12; ++k) {
        const double a = 0.7 * k,
                     s = (x - 0.02 * k + 0.1) * -std::sin(a) + (y + 0.015 * k - 0.08) * std::cos(a);
        h += (0.005 + 0.001 * (k % 10)) * std::exp(-0.5 * s * s / (0.012 * 0.012));
      }
      const bool cloth = std::abs(x) < 0.25 && std::abs(y) < 0.2;
      f.depth.at<float>(v, u) = static_cast<float>(1.0 - (cloth ? h : 0.0) + noise(rng));
      if (cloth) f.mask.at<uint8_t>(v, u) = 255;
    }
  }
  return f;
}

const cb::Frame& Cloth(int width) {
  static cb::Frame f640 = WrinkledCloth(640, 480), f1280 = WrinkledCloth(1280, 960),
                   f2464 = WrinkledCloth(2464, 1632);
  return width == 640 ? f640 : width == 1280 ? f1280 : f2464;
}

void BM_BSplineFit(benchmark::State& state) {
  cv::setNumThreads(1);
  const cb::Frame& f = Cloth(static_cast<int>(state.range(0)));
  const cb::perception::PreprocessedDepth pre = cb::perception::Preprocess(f, {});
  for (auto _ : state) {
    auto d = cb::perception::FitBSplineSurface(pre.depth, {});
    benchmark::DoNotOptimize(d.z.data);
  }
}
BENCHMARK(BM_BSplineFit)->Arg(640)->Arg(1280)->Arg(2464)->Unit(benchmark::kMillisecond);

void BM_SurfaceChain(benchmark::State& state) {
  cv::setNumThreads(1);
  const cb::Frame& f = Cloth(static_cast<int>(state.range(0)));
  cb::perception::StageTimings sum;
  for (auto _ : state) {
    const auto m = cb::perception::ComputeSurfaceMaps(f);
    benchmark::DoNotOptimize(m.ridges.data);
    sum.preprocess_ms += m.timings.preprocess_ms;
    sum.fit_ms += m.timings.fit_ms;
    sum.metric_ms += m.timings.metric_ms;
    sum.curvature_ms += m.timings.curvature_ms;
    sum.shape_index_ms += m.timings.shape_index_ms;
    sum.ridges_ms += m.timings.ridges_ms;
    sum.contours_ms += m.timings.contours_ms;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["pre_ms"] = sum.preprocess_ms / n;
  state.counters["fit_ms"] = sum.fit_ms / n;
  state.counters["metric_ms"] = sum.metric_ms / n;
  state.counters["curv_ms"] = sum.curvature_ms / n;
  state.counters["si_ms"] = sum.shape_index_ms / n;
  state.counters["ridge_ms"] = sum.ridges_ms / n;
  state.counters["cont_ms"] = sum.contours_ms / n;
}
BENCHMARK(BM_SurfaceChain)->Arg(640)->Arg(1280)->Arg(2464)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  // glibc hands large freed blocks back to the kernel (mmap threshold, heap trimming), so each
  // call's ~30 MB of fresh maps page-faults again; on a 2-core VM that costs more than the
  // computation itself (measured: chain 60 -> 17 ms CPU). Keep freed memory in the process,
  // as a perception loop should (docs/perception.md, "Speed").
  if (std::getenv("CB_BENCH_DEFAULT_MALLOC") == nullptr) cb::perception::KeepFreedMemory();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
