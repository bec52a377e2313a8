#pragma once
// Synthetic cloth scenes for the flatness measures: the benchmark's 0.5 x 0.4 m cloth (cotton,
// scenes/materials/cotton.yaml) lying flat 5 mm above the table, seen by the benchmark's overhead
// camera (CameraModel::DefaultOverhead: 640 x 480, 60 deg, 1 m above the table, 1.8 mm pixels),
// with one wrinkle across its whole length. Rendered by exact ray casting
// (tests/support/synthetic_depth.h), noise-free like the simulated camera unless asked.
//
//   ridge(A):  h = 5 mm + A exp(-s^2 / (2 sigma^2)), sigma = 10 mm, s = distance across the crest;
//              steepest slope A / sigma e^{-1/2} (at s = +-sigma).
//   fold:      a creased tent h = 5 mm + A max(0, 1 - |s| / (w / 2)), A = 6 mm, w = 40 mm:
//              both flanks at atan(2 A / w) = 16.7 deg, a sharp crest line.
// The crest runs at 20 deg from world x through the cloth centre (no image-axis alignment, so
// the flanks' azimuths sit inside the 45-deg sectors rather than on their edges).

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "cell/camera_model.h"
#include "cell/frame.h"
#include "tests/support/synthetic_depth.h"

namespace cb::testing {

inline constexpr double kSceneAngle = 20.0 * 3.14159265358979323846 / 180.0;
inline constexpr double kSceneBase = 0.005;      ///< [m] cloth height over the table
inline constexpr double kRidgeSigma = 0.010;     ///< [m]
inline constexpr double kFoldHeight = 0.006;     ///< [m]
inline constexpr double kFoldWidth = 0.040;      ///< [m] base of the tent

/// Signed distance across the crest [m] at world (x, y).
inline double AcrossCrest(double x, double y) {
  return -std::sin(kSceneAngle) * x + std::cos(kSceneAngle) * y;
}

inline HeightField RidgeField(double amplitude, double sigma = kRidgeSigma) {
  return [=](double x, double y) {
    const double s = AcrossCrest(x, y);
    return kSceneBase + amplitude * std::exp(-0.5 * s * s / (sigma * sigma));
  };
}

inline HeightField FoldField(double height = kFoldHeight, double width = kFoldWidth) {
  return [=](double x, double y) {
    const double s = std::abs(AcrossCrest(x, y));
    return kSceneBase + height * std::max(0.0, 1.0 - s / (0.5 * width));
  };
}

/// Renders a field on the 0.5 x 0.4 m cloth through `camera` (default: the benchmark camera).
inline Frame RenderCloth(const HeightField& h, double noise_sigma = 0.0,
                         const CameraModel& camera = CameraModel::DefaultOverhead()) {
  SyntheticOptions o;
  o.z_max = 0.04;         // above every scene here (5 mm + 20 mm)
  o.march_step = 0.0005;  // half the finest feature's scale, then bisection
  o.noise_sigma = noise_sigma;
  return RenderHeightField(camera, h, Rectangle(0.5, 0.4), o);
}

/// The scenes of the response table (docs/perception.md): flat, ridges of 1-20 mm, the fold.
struct Scene {
  std::string name;
  double amplitude;  ///< [m] ridge amplitude (0 = flat); the fold's height for the fold
  HeightField field;
};

inline std::vector<Scene> ResponseScenes() {
  std::vector<Scene> s;
  s.push_back({"flat", 0.0, [](double, double) { return kSceneBase; }});
  for (double a : {0.001, 0.002, 0.005, 0.010, 0.020})
    s.push_back({"ridge " + std::to_string(int(std::lround(a * 1e3))) + " mm", a, RidgeField(a)});
  s.push_back({"fold 6 x 40 mm", kFoldHeight, FoldField()});
  return s;
}

}  // namespace cb::testing
