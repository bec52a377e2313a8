// Global / local flatness and coverage (thesis 3.7.2) on analytic surfaces.
#include "perception/flatness/flatness.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <random>

#include "cell/error.h"
#include "perception/baseline/clustering.h"
#include "tests/support/synthetic_depth.h"

namespace cb::perception {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The measures are metric, so a 320 x 240 image (3.5 mm pixels on the cloth) keeps tests fast.
Frame Render(const testing::HeightField& h, double z_max = 0.05, int width = 320) {
  testing::SyntheticOptions o;
  o.z_max = z_max;
  o.march_step = 0.001;  // finer than every feature here (sigma >= 2 cm), refined by bisection
  return testing::RenderHeightField(CameraModel::DefaultOverhead(width, width * 3 / 4), h,
                                    testing::Rectangle(0.5, 0.4), o);
}

// Parallel ridges 8 cm apart across the cloth: h = 5 mm + a (1 + sin(2 pi x / 8 cm)) / 2.
testing::HeightField Waves(double a) {
  return [a](double x, double) { return 0.005 + 0.5 * a * (1 + std::sin(2 * kPi * x / 0.08)); };
}

TEST(FlatnessTest, PlaneIsPerfectlyFlat) {
  const Frame f = Render([](double, double) { return 0.005; });
  int windows = 0;
  EXPECT_EQ(GlobalInstability(f, {}, nullptr, &windows), 0.0);
  // Windows of round(2 cm / pitch) px; at least (n - 1) x (m - 1) of them lie inside the cloth.
  const double pitch = 0.995 / f.camera.fx;
  const double win = std::round(0.02 / pitch) * pitch;
  EXPECT_GE(windows, (std::floor(0.5 / win) - 1) * (std::floor(0.4 / win) - 1));
  const Flatness fl = ComputeFlatness(f, {}, DefaultFlatnessCalibration());
  EXPECT_EQ(fl.global_percent, 100.0);
  EXPECT_EQ(fl.local_percent, 100.0);
  // Coverage: 0.5 x 0.4 m = 0.2 m^2 seen; pixel quantisation of the outline (perimeter 1.8 m x
  // half a 3.47 mm pixel) bounds the error by ~0.0031 m^2.
  EXPECT_NEAR(fl.visible_area, 0.2, 0.0031);
  EXPECT_NEAR(fl.coverage, fl.visible_area / DefaultFlatnessCalibration().flat_area, 1e-12);
}

TEST(FlatnessTest, TiltedPlaneIsFlatToo) {
  const double t = std::tan(20 * kPi / 180);
  const Frame f = Render([&](double x, double) { return 0.1 + t * x; }, 0.2, 320);
  EXPECT_EQ(GlobalInstability(f, {}), 0.0);
}

// Four Gaussian ridges (sigma 2 cm) of amplitude a at different orientations across the cloth.
testing::HeightField Ridges(double a) {
  return [a](double x, double y) {
    const double angle[4] = {0.3, 1.2, 2.0, 2.7}, offset[4] = {-0.1, 0.05, 0.12, -0.02};
    double h = 0.005;
    for (int k = 0; k < 4; ++k) {
      const double s = -std::sin(angle[k]) * x + std::cos(angle[k]) * y - offset[k];
      h += a * std::exp(-0.5 * s * s / (0.02 * 0.02));
    }
    return h;
  };
}

TEST(FlatnessTest, GlobalFlatnessFallsMonotonicallyWithWrinkleAmplitude) {
  // Slopes below the 10 deg cap bin count as flat by design: a 2 mm wave rises at most
  // atan(0.001 x 2 pi / 0.08) = 4.5 deg (less after the 1 cm smoothing).
  EXPECT_EQ(GlobalInstability(Render(Waves(0.002)), {}), 0.0);
  const FlatnessCalibration cal = DefaultFlatnessCalibration();
  double last_instability = 0, last_percent = 100;
  for (double a : {0.005, 0.01, 0.02, 0.04}) {
    const Frame f = Render(Ridges(a), 0.1);
    const Flatness fl = ComputeFlatness(f, {}, cal);
    SCOPED_TRACE(a);
    EXPECT_GT(fl.global_instability, last_instability);
    EXPECT_LE(fl.global_percent, last_percent);
    EXPECT_LT(fl.global_percent, 100.0);
    last_instability = fl.global_instability;
    last_percent = fl.global_percent;
  }
}

// A heavily crumpled synthetic cloth (40 Gaussian bumps 1-5 cm high, sigma 1-4 cm, seed 1)
// lies low on the simulator-calibrated global scale: well below the flat 100 % and within the
// range of the 20 grasp-drops (its instability is of the order of the worst drop's).
TEST(FlatnessTest, CrumpledSyntheticClothIsLowOnTheCalibratedScale) {
  std::mt19937_64 rng(1);
  auto uniform = [&](double a, double b) { return a + (b - a) * double(rng() >> 11) * 0x1.0p-53; };
  struct Bump {
    double x, y, h, s;
  };
  std::vector<Bump> bumps;
  for (int i = 0; i < 40; ++i) {
    const double x = uniform(-0.25, 0.25), y = uniform(-0.2, 0.2);
    const double h = uniform(0.01, 0.05), s = uniform(0.01, 0.04);
    bumps.push_back({x, y, h, s});
  }
  auto field = [&](double x, double y) {
    double z = 0.005;
    for (const Bump& b : bumps)
      z += b.h * std::exp(-0.5 * ((x - b.x) * (x - b.x) + (y - b.y) * (y - b.y)) / (b.s * b.s));
    return std::min(z, 0.099);
  };
  testing::SyntheticOptions o;
  o.z_max = 0.1;
  o.march_step = 0.001;
  const Frame f = testing::RenderHeightField(CameraModel::DefaultOverhead(320, 240), field,
                                             testing::Rectangle(0.5, 0.4), o);
  const Flatness fl = ComputeFlatness(f, {}, DefaultFlatnessCalibration());
  EXPECT_LT(fl.global_percent, 50.0);
}

TEST(FlatnessTest, LocalFlatnessIsTheLargestWrinkleScore) {
  const FlatnessCalibration cal = DefaultFlatnessCalibration();
  Wrinkle small, big;
  small.score = std::log(50.0 * 5.0);    // 5 cm x 5 mm
  big.score = std::log(200.0 * 20.0);    // 20 cm x 2 cm
  const Frame f = Render([](double, double) { return 0.005; });
  const Flatness fl = ComputeFlatness(f, {small, big}, cal);
  EXPECT_EQ(fl.local_score, big.score);
  EXPECT_NEAR(fl.local_percent,
              100 * (cal.local_worst - big.score) / (cal.local_worst - cal.local_flat), 1e-9);
  // A wrinkle below the flat reference does not make the cloth "flatter than flat".
  Wrinkle tiny;
  tiny.score = 1.0;
  EXPECT_EQ(ComputeFlatness(f, {tiny}, cal).local_percent, 100.0);
}

TEST(FlatnessTest, ToPercentIsLinearAndClamped) {
  EXPECT_EQ(ToPercent(1.0, 1.0, 3.0), 100.0);
  EXPECT_EQ(ToPercent(2.0, 1.0, 3.0), 50.0);
  EXPECT_EQ(ToPercent(5.0, 1.0, 3.0), 0.0);
  EXPECT_EQ(ToPercent(0.0, 1.0, 3.0), 100.0);
  EXPECT_TRUE(std::isnan(ToPercent(NAN, 1.0, 3.0)));
}

TEST(FlatnessTest, DegenerateInputsAreUndefinedNotCrashes) {
  Frame f = Render([](double, double) { return 0.005; }, 0.03, 160);
  f.mask.setTo(0);
  Flatness fl = ComputeFlatness(f, {}, DefaultFlatnessCalibration());
  EXPECT_TRUE(std::isnan(fl.global_instability));
  EXPECT_TRUE(std::isnan(fl.global_percent));
  EXPECT_TRUE(std::isnan(fl.local_percent));
  EXPECT_EQ(fl.visible_area, 0.0);
  EXPECT_EQ(fl.cloth_pixels, 0);
  Frame one;
  one.camera = CameraModel::DefaultOverhead(1, 1);
  one.depth = cv::Mat(1, 1, CV_32F, cv::Scalar(1.0f));
  fl = ComputeFlatness(one, {}, DefaultFlatnessCalibration());
  EXPECT_TRUE(std::isnan(fl.global_instability));
  EXPECT_EQ(fl.windows, 0);
}

TEST(FlatnessTest, CommittedCalibrationFileMatchesTheCompiledDefaults) {
  const FlatnessCalibration file = ReadFlatnessCalibration(
      std::string(CB_SOURCE_DIR) + "/results/calibration/flatness.yaml");
  const FlatnessCalibration def = DefaultFlatnessCalibration();
  EXPECT_EQ(file.global_flat, def.global_flat);
  EXPECT_EQ(file.global_worst, def.global_worst);
  EXPECT_EQ(file.local_flat, def.local_flat);
  EXPECT_EQ(file.local_worst, def.local_worst);
  EXPECT_EQ(file.flat_area, def.flat_area);
  EXPECT_EQ(file.provisional, def.provisional);
}

TEST(FlatnessTest, CalibrationRoundTripAndErrors) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "cb_flatness_test_cal.yaml").string();
  FlatnessCalibration c = DefaultFlatnessCalibration();
  c.global_worst = 2.5;
  c.source = "test";
  WriteFlatnessCalibration(path, c);
  const FlatnessCalibration r = ReadFlatnessCalibration(path);
  EXPECT_EQ(r.global_worst, 2.5);
  EXPECT_EQ(r.source, "test");
  try {
    ReadFlatnessCalibration("/nonexistent/cal.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/cal.yaml: cannot open flatness calibration file");
  }
  c.local_worst = c.local_flat;  // an empty scale
  WriteFlatnessCalibration(path, c);
  try {
    ReadFlatnessCalibration(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              path + ": invalid flatness calibration: local_worst must be finite and greater "
                     "than local_flat");
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace cb::perception
