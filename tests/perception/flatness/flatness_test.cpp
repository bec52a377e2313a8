// Global / local flatness and coverage (thesis 3.7.2) on analytic surfaces.
#include "perception/flatness/flatness.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "cell/error.h"
#include "perception/baseline/clustering.h"
#include "tests/support/synthetic_depth.h"

namespace cb::perception {
namespace {

constexpr double kPi = 3.14159265358979323846;

Frame Render(const testing::HeightField& h, double z_max = 0.05, int width = 640) {
  testing::SyntheticOptions o;
  o.z_max = z_max;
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
  EXPECT_GE(windows, 24 * 19);  // 0.5 x 0.4 m in 2 cm windows: at least 24 x 19 lie inside
  const Flatness fl = ComputeFlatness(f, {}, DefaultFlatnessCalibration());
  EXPECT_EQ(fl.global_percent, 100.0);
  EXPECT_EQ(fl.local_percent, 100.0);
  // Coverage: 0.5 x 0.4 m = 0.2 m^2 seen; pixel quantisation of the outline (perimeter 1.8 m x
  // half a 1.74 mm pixel) bounds the error by ~0.0016 m^2.
  EXPECT_NEAR(fl.visible_area, 0.2, 0.0016);
  EXPECT_NEAR(fl.coverage, fl.visible_area / 0.30, 1e-12);
}

TEST(FlatnessTest, TiltedPlaneIsFlatToo) {
  const double t = std::tan(20 * kPi / 180);
  const Frame f = Render([&](double x, double) { return 0.1 + t * x; }, 0.2, 320);
  EXPECT_EQ(GlobalInstability(f, {}), 0.0);
}

TEST(FlatnessTest, GlobalFlatnessFallsMonotonicallyWithWrinkleAmplitude) {
  const FlatnessCalibration cal = DefaultFlatnessCalibration();
  // Slopes below the 10 deg cap bin count as flat by design: a 2 mm wave rises at most
  // atan(0.001 x 2 pi / 0.08) = 4.5 deg.
  EXPECT_EQ(GlobalInstability(Render(Waves(0.002)), {}), 0.0);
  // From 6 mm (max slope 13 deg) up, instability grows with the amplitude.
  double last_instability = 0, last_percent = 100;
  for (double a : {0.006, 0.01, 0.02, 0.04}) {
    const Frame f = Render(Waves(a));
    const Flatness fl = ComputeFlatness(f, {}, cal);
    SCOPED_TRACE(a);
    EXPECT_GT(fl.global_instability, last_instability);
    EXPECT_LE(fl.global_percent, last_percent);
    EXPECT_LT(fl.global_percent, 100.0);
    last_instability = fl.global_instability;
    last_percent = fl.global_percent;
  }
}

TEST(FlatnessTest, LocalFlatnessIsTheLargestWrinkleScore) {
  const FlatnessCalibration cal = DefaultFlatnessCalibration();
  Wrinkle small, big;
  small.score = std::log(50.0 * 5.0);    // 5 cm x 5 mm
  big.score = std::log(400.0 * 30.0);    // 40 cm x 3 cm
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
