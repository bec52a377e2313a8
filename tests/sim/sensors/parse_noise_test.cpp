// The parse under the Xtion model (docs/sensors.md, "Thresholds"): the false-wrinkle rate on a
// flat cloth with the ideal sensor and with the xtion model, with the noise-aware thresholds
// off (as before) and on; a real wrinkle is still found; the depth-only mask of a raised cloth.
#include <gtest/gtest.h>

#include <iostream>

#include "perception/parse.h"
#include "sim/sensors/xtion.h"
#include "tests/support/synthetic_depth.h"

namespace cb::sim {
namespace {

using perception::ParseFrame;
using perception::ParseOptions;

CameraModel Cam() { return XtionCamera(CameraModel::DefaultOverhead().world_T_camera); }

cb::testing::SyntheticOptions Shallow() {
  cb::testing::SyntheticOptions o;
  o.z_max = 0.03;
  return o;
}

ParseOptions Options(bool follow) {
  ParseOptions o;
  o.compute_grasps = false;
  o.keep_maps = false;
  o.follow_noise_model = follow;
  return o;
}

Frame Xtion(const Frame& ideal, std::uint64_t seed) {
  Frame f = ideal;
  const XtionOptions o;
  f.depth = ApplyXtionNoise(ideal.depth, ideal.camera, o, seed, 0);
  f.noise = o.NoiseModel(ideal.camera.fx);
  return f;
}

// A flat 0.5 x 0.4 m cloth 5 mm thick, 1 m below the sensor, 8 noise seeds: no wrinkle on the
// ideal frame; the xtion frames give false wrinkles with the noise-free thresholds (printed) and
// none with the noise-aware ones.
TEST(ParseUnderXtion, FlatClothHasNoFalseWrinkles) {
  const Frame ideal = cb::testing::RenderHeightField(
      Cam(), [](double, double) { return 0.005; }, cb::testing::Rectangle(0.5, 0.4),
      Shallow());
  EXPECT_EQ(ParseFrame(ideal, Options(true)).wrinkles.size(), 0u);
  int before = 0, after = 0;
  const int seeds = 8;
  for (int s = 0; s < seeds; ++s) {
    const Frame f = Xtion(ideal, 100 + s);
    before += static_cast<int>(ParseFrame(f, Options(false)).wrinkles.size());
    after += static_cast<int>(ParseFrame(f, Options(true)).wrinkles.size());
  }
  std::cout << "flat cloth, xtion, " << seeds << " seeds: false wrinkles before " << before
            << " (" << double(before) / seeds << " per frame), after " << after << "\n";
  EXPECT_EQ(after, 0);
  EXPECT_GT(before, after);
}

// A 2 cm Gaussian ridge (sigma 1.5 cm) on the cloth survives the noise-aware thresholds.
TEST(ParseUnderXtion, ARealWrinkleIsStillFound) {
  const Frame ideal = cb::testing::RenderHeightField(
      Cam(), cb::testing::GaussianRidge(0.02, 0.015, 0.5, 0.02, -0.01),
      cb::testing::Rectangle(0.5, 0.4), Shallow());
  for (std::uint64_t s : {1, 2, 3}) {
    const auto p = ParseFrame(Xtion(ideal, s), Options(true));
    ASSERT_GE(p.wrinkles.size(), 1u) << "seed " << s;
    EXPECT_GT(p.wrinkles.front().mean_height, 0.005) << "seed " << s;
    EXPECT_GT(p.wrinkles.front().length, 0.2) << "seed " << s;
  }
}

// The depth-only mask of a cloth raised 3 cm (a folded garment) under the xtion model.
TEST(ParseUnderXtion, DepthOnlyMaskOfANoisyCloth) {
  const Frame ideal = cb::testing::RenderHeightField(
      Cam(), [](double, double) { return 0.03; }, cb::testing::Rectangle(0.4, 0.3),
      cb::testing::SyntheticOptions{});
  const Frame f = Xtion(ideal, 9);
  const perception::TableMask m = perception::SegmentClothFromDepth(f.depth, f.camera, f.noise);
  ASSERT_TRUE(m.ok) << m.reason;
  const double i = cv::countNonZero(m.mask & ideal.mask), u = cv::countNonZero(m.mask | ideal.mask);
  std::cout << "depth-only mask under xtion noise: IoU " << i / u << "\n";
  EXPECT_GT(i / u, 0.95);
}

}  // namespace
}  // namespace cb::sim
