// Speed of the clothing-recognition features (docs/recognition.md, "Features" / "Speed"): the
// L-S-T-B vector (surface chain + LBP + SI + TSD + BSP/LLC) per depth map of a synthetic
// crumpled cloth (tests/support/crumpled_depth.h) at VGA (640 x 480, Xtion) and at 4928 x 3264
// (16 MP, the stereo head; thesis 5.4.1), with a K = 256 codebook trained on the VGA map's
// descriptors. Wall and CPU (process) time per map, the median of the repetitions, and the
// per-stage wall times of the last repetition. Targets: <= 50 ms (VGA), <= 2 s (16 MP), CPU.
//
//   feature_speed [vga_repetitions] [16mp_repetitions]

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "perception/recognition/features/dataset.h"
#include "perception/recognition/features/features.h"
#include "perception/surface/surface.h"
#include "tests/support/crumpled_depth.h"

namespace rc = cb::perception::recognition;

namespace {

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void Measure(const char* name, const cb::Frame& frame, const rc::Codebook& codebook, int reps,
             double target_ms) {
  std::vector<double> wall, cpu;
  rc::FeatureVector v;
  for (int r = 0; r < reps; ++r) {
    const auto w0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    v = rc::ComputeFeatures(frame, codebook);
    cpu.push_back(1e3 * double(std::clock() - c0) / CLOCKS_PER_SEC);
    wall.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - w0).count());
  }
  const double c = Median(cpu);
  std::printf("%-12s %5d x %-5d  wall %9.1f ms  cpu %9.1f ms  (median of %d; target %.0f ms cpu: %s)\n",
              name, frame.depth.cols, frame.depth.rows, Median(wall), c, reps, target_ms,
              c <= target_ms ? "met" : "MISSED");
  std::printf("             ridge px %d, BSP descriptors %d; stages (wall): %s\n", v.ridge_points,
              v.bsp_descriptors, v.timings.Summary().c_str());
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  cb::perception::KeepFreedMemory();  // as the clothbench app does (surface.h)
  const int reps_vga = argc > 1 ? std::atoi(argv[1]) : 20;
  const int reps_16mp = argc > 2 ? std::atoi(argv[2]) : 3;
  const cb::Frame vga = cb::testing::CrumpledClothFrame(rc::NominalCamera(640, 480), 1);
  const cb::perception::SurfaceMaps maps = cb::perception::ComputeSurfaceMaps(vga);
  const Eigen::MatrixXf d = rc::BspDescriptors(maps, {});
  std::printf("codebook: k-means K = 256 on %ld BSP descriptors of the VGA map\n", long(d.rows()));
  const rc::Codebook codebook = rc::TrainCodebook(d, {});
  Measure("VGA", vga, codebook, reps_vga, 50);
  if (reps_16mp > 0) {
    const cb::Frame big = cb::testing::CrumpledClothFrame(rc::NominalCamera(4928, 3264), 1);
    Measure("16 MP", big, codebook, reps_16mp, 2000);
  }
  return 0;
}
