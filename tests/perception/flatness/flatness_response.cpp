// Response table of the global flatness measure (docs/perception.md, "Global flatness"):
// renders the scenes of flatness_scenes.h through the benchmark camera and prints, as Markdown,
// the global instability [nats] of each under
//   - the old options (smoothing 1 cm, normal step 5 mm, cap and rings 10 deg), for comparison;
//   - FlatnessOptions::ForDepthNoise(0) (the defaults: the noise-free simulated camera);
//   - ForDepthNoise(0.5 mm) on the same scenes with 0.5 mm Gaussian depth noise (seed 1).
// and then the local figure (Eq. 4.6 volume of the geometry parser's largest wrinkle, the same
// for both methods' parses) of each noise-free scene.
// Usage: flatness_response            (no arguments; ~20 s)
#include <cmath>
#include <cstdio>

#include "perception/flatness/flatness.h"
#include "perception/parse.h"
#include "tests/perception/flatness/flatness_scenes.h"

int main() {
  using namespace cb::perception;
  namespace testing = cb::testing;
  FlatnessOptions old_options;
  old_options.smoothing_sigma = 0.01;
  old_options.normal_step = 0.005;
  old_options.cap = old_options.inclination_bin = 10.0 * 3.14159265358979323846 / 180.0;
  const FlatnessOptions sim = FlatnessOptions::ForDepthNoise(0.0);
  constexpr double kNoise = 0.0005;
  const FlatnessOptions noisy = FlatnessOptions::ForDepthNoise(kNoise);
  std::printf("| scene | steepest slope | old: 1 cm, 10 deg [nats] | ForDepthNoise(0) [nats] | "
              "ForDepthNoise(0.5 mm), 0.5 mm noise [nats] |\n|---|---|---|---|---|\n");
  for (const testing::Scene& sc : testing::ResponseScenes()) {
    const double slope_deg =
        sc.name.rfind("fold", 0) == 0
            ? std::atan(2 * testing::kFoldHeight / testing::kFoldWidth) * 180 / 3.14159265358979
            : std::atan(sc.amplitude / testing::kRidgeSigma * std::exp(-0.5)) * 180 /
                  3.14159265358979;
    const cb::Frame f = testing::RenderCloth(sc.field);
    const cb::Frame fn = testing::RenderCloth(sc.field, kNoise);
    std::printf("| %s | %.1f deg | %.3f | %.3f | %.3f |\n", sc.name.c_str(), slope_deg,
                GlobalInstability(f, old_options), GlobalInstability(f, sim),
                GlobalInstability(fn, noisy));
  }
  std::printf("\nForDepthNoise(0): smoothing %.2f mm, step %.2f mm, cap %.2f deg, rings %.2f deg; "
              "ForDepthNoise(0.5 mm): smoothing %.2f mm, step %.2f mm, cap %.2f deg\n",
              sim.smoothing_sigma * 1e3, sim.normal_step * 1e3, sim.cap * 180 / 3.14159265358979,
              sim.inclination_bin * 180 / 3.14159265358979, noisy.smoothing_sigma * 1e3,
              noisy.normal_step * 1e3, noisy.cap * 180 / 3.14159265358979);

  std::printf("\n| scene | geometry wrinkles | largest: length x mean w x mean h | local volume "
              "(Eq. 4.6) | ln(volume / mm^3) | clustering parse: same local volume |\n"
              "|---|---|---|---|---|---|\n");
  ParseOptions geo, clu;
  geo.compute_grasps = false;
  geo.keep_maps = clu.keep_maps = false;
  clu.method = ParseMethod::kClustering;
  for (const testing::Scene& sc : testing::ResponseScenes()) {
    const cb::Frame f = testing::RenderCloth(sc.field);
    const Parse g = ParseFrame(f, geo), c = ParseFrame(f, clu);
    char largest[96] = "-";
    if (!g.wrinkles.empty()) {
      const Wrinkle& w = g.wrinkles[0];
      std::snprintf(largest, sizeof(largest), "%.0f x %.1f x %.2f mm", w.length * 1e3,
                    w.mean_width * 1e3, w.mean_height * 1e3);
    }
    char log_volume[32] = "-";
    if (g.flatness.local_volume > 0)
      std::snprintf(log_volume, sizeof(log_volume), "%.2f",
                    std::log(g.flatness.local_volume * 1e9));
    std::printf("| %s | %zu | %s | %.0f mm^3 | %s | %s |\n", sc.name.c_str(), g.wrinkles.size(),
                largest, g.flatness.local_volume * 1e9, log_volume,
                c.flatness.local_volume == g.flatness.local_volume ? "yes" : "NO");
  }
  return 0;
}
