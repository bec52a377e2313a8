// Google Benchmark: the whole parse on a cloth-like synthetic depth map.
//
// The map: a 0.5 x 0.4 m cloth 5 mm thick on the table, seen from 1 m by the default overhead
// camera, with six Gaussian ridges (1-3 cm high, sigma 1-2 cm) at different orientations and
// 0.5 mm Gaussian depth noise (seed 1); the table around it is masked out. Depth is 1 m - h at the
// pixel's table point (parallax ignored: content, not geometry accuracy, matters here).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "perception/parse.h"
#include "perception/surface/surface.h"

namespace {

using namespace cb;
using namespace cb::perception;

Frame ClothFrame(int width, int height) {
  Frame f;
  f.camera = CameraModel::DefaultOverhead(width, height);
  f.depth = cv::Mat(height, width, CV_32F);
  f.mask = cv::Mat::zeros(height, width, CV_8U);
  struct Ridge {
    double angle, offset, height, sigma;
  };
  const Ridge ridges[] = {{0.2, -0.12, 0.03, 0.02},  {0.9, 0.05, 0.02, 0.015},
                          {1.6, 0.10, 0.015, 0.01}, {2.3, -0.04, 0.025, 0.02},
                          {2.8, 0.14, 0.01, 0.012}, {1.2, -0.15, 0.02, 0.015}};
  std::mt19937_64 rng(1);
  std::normal_distribution<double> noise(0.0, 0.0005);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      // Table point of the pixel: image right = +x, image up = +y, 1 m below the camera.
      const double x = (u - f.camera.cx) / f.camera.fx, y = -(v - f.camera.cy) / f.camera.fy;
      double h = 0;
      if (std::abs(x) <= 0.25 && std::abs(y) <= 0.2) {
        h = 0.005;
        for (const Ridge& r : ridges) {
          const double s = -std::sin(r.angle) * x + std::cos(r.angle) * y - r.offset;
          h += r.height * std::exp(-0.5 * s * s / (r.sigma * r.sigma));
        }
        f.mask.at<uint8_t>(v, u) = 255;
      }
      f.depth.at<float>(v, u) = float(1.0 - h + noise(rng));
    }
  return f;
}

const Frame& Cached(int width) {
  static Frame f640 = ClothFrame(640, 480), f1280 = ClothFrame(1280, 960),
               f2464 = ClothFrame(2464, 1632);
  return width == 640 ? f640 : width == 1280 ? f1280 : f2464;
}

// Per-stage wall times of the last iteration (ms), so a slow stage can be found.
void Report(benchmark::State& state, const Parse& p) {
  state.counters["surface_ms"] = p.timings.surface_ms;
  state.counters["wrinkles_ms"] = p.timings.wrinkles_ms;
  state.counters["grasps_ms"] = p.timings.grasps_ms;
  state.counters["flatness_ms"] = p.timings.flatness_ms;
  state.counters["wrinkles"] = double(p.wrinkles.size());
  state.counters["grasps"] = double(p.grasps.size());
  state.counters["global_%"] = p.flatness.global_percent;
}

// One whole parse with `method`, repeated; its last result's figures become counters.
void RunParse(benchmark::State& state, ParseMethod method) {
  const Frame& f = Cached(int(state.range(0)));
  ParseOptions o;
  o.method = method;
  o.keep_maps = false;
  Parse p;
  for (auto _ : state) {
    p = ParseFrame(f, o);
    benchmark::DoNotOptimize(p.wrinkles.data());
  }
  Report(state, p);
}

// The whole geometry parse: surface stages, wrinkles, grasp candidates and flatness.
void BM_GeometryParse(benchmark::State& state) { RunParse(state, ParseMethod::kGeometry); }

// The clustering baseline alone (thesis 3.4, Alg. 1).
void BM_ClusteringBaseline(benchmark::State& state) {
  const Frame& f = Cached(int(state.range(0)));
  std::vector<Wrinkle> w;
  for (auto _ : state) {
    w = DetectWrinklesClustering(f, {});
    benchmark::DoNotOptimize(w.data());
  }
  state.counters["wrinkles"] = double(w.size());
}

// The whole clustering parse (baseline + flatness).
void BM_ClusteringParse(benchmark::State& state) { RunParse(state, ParseMethod::kClustering); }

// Global flatness, local flatness and coverage alone.
void BM_Flatness(benchmark::State& state) {
  const Frame& f = Cached(int(state.range(0)));
  const FlatnessCalibration cal = DefaultFlatnessCalibration();
  for (auto _ : state) benchmark::DoNotOptimize(ComputeFlatness(f, {}, cal).global_instability);
}

#define CB_SIZES ->Arg(640)->Arg(1280)->Arg(2464)->Unit(benchmark::kMillisecond)
BENCHMARK(BM_GeometryParse) CB_SIZES;
BENCHMARK(BM_ClusteringBaseline) CB_SIZES;
BENCHMARK(BM_ClusteringParse) CB_SIZES;
BENCHMARK(BM_Flatness) CB_SIZES;

}  // namespace

// Like the clothbench app, keep freed memory in the process: a parse allocates ~30 MB of maps,
// which glibc would otherwise hand back and page-fault in again on every call
// (perception/surface/surface.h, KeepFreedMemory).
int main(int argc, char** argv) {
  cb::perception::KeepFreedMemory();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
