// Self-collision study (docs/simulation.md "Self-collision"): for each layer contact model
// (off, node-node spheres, node-face), crumple the default cloth (54 x 45 nodes, 240 Hz) from
// design seeds, then measure
//   - layer penetration (fraction of nodes within 3 mm of another layer) after crumpling and
//     after one in-plane pull from the cloth's border,
//   - drift at rest: centroid displacement over 2 s of resting after the crumple's settle,
//   - step cost: CPU time per step over those 2 s (one thread), and wall time.
// Run: build/benchmarks/speed/sim/self_collision_speed [--seeds N] [--first S] [--only MODEL]
// Seeds 9001.. are design seeds: no benchmark state uses them.

#include <time.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "sim/actions.h"
#include "sim/crumple.h"

namespace {

using cb::sim::ClothWorld;
using cb::sim::SelfCollision;

double CpuSeconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

Eigen::Vector3d Centroid(const ClothWorld& w) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  const auto p = w.NodePositions();
  for (const auto& x : p) c += x.cast<double>();
  return c / static_cast<double>(p.size());
}

const char* Name(SelfCollision m) {
  switch (m) {
    case SelfCollision::kOff:
      return "off";
    case SelfCollision::kNodeNode:
      return "node-node";
    case SelfCollision::kNodeTriangle:
      return "node-face";
  }
  return "?";
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 4;
  uint64_t first = 9001;
  std::string only;  // one model: off, node-node or node-face
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--seeds") seeds = std::atoi(argv[i + 1]);
    if (a == "--first") first = std::strtoull(argv[i + 1], nullptr, 10);
    if (a == "--only") only = argv[i + 1];
  }
  std::printf("| contact | seed | crumple ok | pen. after crumple | drift 2 s [mm] | "
              "step CPU [ms] | step wall [ms] | pen. after pull | pull settled |\n");
  std::printf("|---|---:|---|---:|---:|---:|---:|---:|---|\n");
  for (SelfCollision mode :
       {SelfCollision::kOff, SelfCollision::kNodeNode, SelfCollision::kNodeTriangle}) {
    if (!only.empty() && only != Name(mode)) continue;
    for (int s = 0; s < seeds; ++s) {
      cb::sim::ClothMaterial mat;
      cb::sim::ClothWorldOptions opt;
      opt.self_collision = mode;
      ClothWorld w(mat, opt, 0.0);
      w.Settle(cb::sim::SettleOptions{});
      cb::sim::CrumpleOptions co;
      co.seed = first + s;
      co.drops = 3;
      const cb::sim::CrumpleResult cr = cb::sim::Crumple(&w, co);
      const double pen_crumple = cb::sim::LayerPenetration(mat, w.NodePositions(), 0.003);
      // rest for 2 s: drift and step cost
      const Eigen::Vector3d c0 = Centroid(w);
      const int steps = static_cast<int>(2.0 / opt.time_step);
      const double cpu0 = CpuSeconds();
      const auto wall0 = std::chrono::steady_clock::now();
      w.Step(steps);
      const double cpu = (CpuSeconds() - cpu0) / steps;
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count() / steps;
      const double drift = (Centroid(w) - c0).norm();
      // one pull of 0.15 m at 0.2 m/s from the +x-most node
      const auto p = w.NodePositions();
      size_t k = 0;
      for (size_t i = 0; i < p.size(); ++i)
        if (p[i].x() > p[k].x()) k = i;
      cb::PullAction pull;
      pull.grasp_point = p[k].cast<double>();
      pull.displacement = Eigen::Vector2d(0.15, 0.0);
      pull.speed = 0.2;
      const cb::Outcome out = cb::sim::ExecutePull(&w, pull);
      const double pen_pull = cb::sim::LayerPenetration(mat, w.NodePositions(), 0.003);
      std::printf("| %s | %llu | %s | %.4f | %.2f | %.3f | %.3f | %.4f | %s |\n", Name(mode),
                  static_cast<unsigned long long>(co.seed), cr.ok ? "yes" : cr.reason.c_str(),
                  pen_crumple, 1e3 * drift, 1e3 * cpu, 1e3 * wall, pen_pull,
                  out.settle.settled ? "yes" : "no");
      std::fflush(stdout);
    }
  }
  return 0;
}
