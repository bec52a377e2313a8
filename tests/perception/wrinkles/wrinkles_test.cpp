// ExtractWrinkles on a rendered Gaussian ridge with surface maps drawn from the analytic truth
// (ridge_scene.h), so that the wrinkle stages are tested without the surface stages: the
// triplet geometry (Eq. 3.8 as 2 x area / c), Eq. 4.3, 3.9, 4.6, 4.7, length and orientation.

#include "perception/wrinkles/wrinkles.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "cell/error.h"
#include "ridge_scene.h"

namespace cb::perception {
namespace {

using testing::AnalyticMaps;
using testing::RidgeScene;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kInset = 0.01;  // [m] the drawn lines stop 1 cm inside the cloth

double AxisAngle(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized()))));
}

struct Case {
  double height, sigma, angle_deg;
};

class AnalyticRidge : public ::testing::TestWithParam<Case> {};

TEST_P(AnalyticRidge, OneWrinkleWithTheTrueGeometry) {
  const Case c = GetParam();
  RidgeScene sc;
  sc.height = c.height;
  sc.sigma = c.sigma;
  sc.angle = c.angle_deg * kDeg;
  const Frame f = sc.Render(CameraModel::DefaultOverhead(320, 240));
  const SurfaceMaps maps = AnalyticMaps(sc, f, kInset);
  WrinkleTimings tm;
  const auto w = ExtractWrinkles(f, maps, WrinkleOptions{}, &tm);
  ASSERT_EQ(w.size(), 1u);
  const Wrinkle& k = w[0];
  ASSERT_GT(k.triplets.size(), 20u);
  // The drawn contour lines are whole pixels: on a line along an image axis each may sit up to
  // half a pixel off s = +-sigma for its whole length (no averaging), moving the width by up to
  // one pixel and the contour height by the slope there, A / sigma e^{-1/2}, times half a pixel.
  const double px = maps.pixel_pitch;
  const double slope = sc.height / sc.sigma * std::exp(-0.5);
  EXPECT_NEAR(k.mean_height, sc.TrueTripletHeight(),
              0.05 * sc.TrueTripletHeight() + slope * 0.5 * px);
  EXPECT_NEAR(k.mean_width, sc.TrueWidth(), 0.05 * sc.TrueWidth() + px);
  EXPECT_NEAR(k.length, sc.TrueLength(kInset), 0.03 * sc.TrueLength(kInset));
  EXPECT_LT(AxisAngle(k.direction_px, sc.ImageDir()), 1.0 * kDeg);
  // Eq. 4.7 against the analytic arc-length excess of the cross-section.
  const double flat = 1.10 * (sc.TrueContourGeodesic() - sc.TrueWidth());
  EXPECT_NEAR(k.flattening_distance, flat, 0.15 * flat);
  // Eq. 4.3, 4.6, 3.9 from the triplets themselves.
  double swh = 0;
  for (const Triplet& t : k.triplets) {
    swh += t.width * t.height;
    EXPECT_NEAR(t.width, (t.contour_a - t.contour_b).norm(), 1e-12);
    EXPECT_GT(t.geodesic, t.width);
  }
  EXPECT_NEAR(k.volume, k.length * swh / k.triplets.size(), 1e-12);
  EXPECT_NEAR(k.score, std::log(k.length * 1e3 * k.mean_height * 1e3), 1e-9);
  EXPECT_GT(tm.total_ms, 0.0);
}

INSTANTIATE_TEST_SUITE_P(HeightsWidthsAngles, AnalyticRidge,
                         ::testing::Values(Case{0.03, 0.02, 20}, Case{0.02, 0.015, 0},
                                           Case{0.04, 0.025, 45}, Case{0.015, 0.02, 90},
                                           Case{0.03, 0.02, 125}));

TEST(ExtractWrinkles, TripletsAreEmbeddedTrianglesOfTheirThreePoints) {
  RidgeScene sc;
  const Frame f = sc.Render(CameraModel::DefaultOverhead(320, 240));
  const auto w = ExtractWrinkles(f, AnalyticMaps(sc, f), WrinkleOptions{});
  ASSERT_EQ(w.size(), 1u);
  for (const Triplet& t : w[0].triplets) {
    // Heron's formula, written out independently of the code's cross product.
    const double a = (t.ridge - t.contour_a).norm(), b = (t.ridge - t.contour_b).norm();
    const double cc = (t.contour_a - t.contour_b).norm(), d = 0.5 * (a + b + cc);
    const double area = std::sqrt(std::max(0.0, d * (d - a) * (d - b) * (d - cc)));
    EXPECT_NEAR(t.height, 2 * area / cc, 1e-9);
    // The 3D points are the back-projections of their pixels.
    EXPECT_LT((f.camera.Project(t.ridge) - t.ridge_px).norm(), 1e-6);
    EXPECT_LT((f.camera.Project(t.contour_a) - t.contour_a_px).norm(), 1e-6);
  }
}

// Two pieces of one crest in one 'ridge' region are one wrinkle (Eq. 3.7); its length counts a
// short gap (a cut junction) but not a long one, whose in-between no ridge point supports.
TEST(ExtractWrinkles, LengthBridgesShortGapsOnly) {
  RidgeScene sc;
  sc.angle = 0;
  const Frame f = sc.Render(CameraModel::DefaultOverhead(320, 240));
  const SurfaceMaps maps = AnalyticMaps(sc, f, kInset);
  const double full = ExtractWrinkles(f, maps, WrinkleOptions{}).at(0).length;
  for (const int gap_px : {6, 30}) {
    SurfaceMaps cut = maps;
    cut.ridges = maps.ridges.clone();
    cut.ridges.colRange(160 - gap_px / 2, 160 - gap_px / 2 + gap_px).setTo(0);
    const auto w = ExtractWrinkles(f, cut, WrinkleOptions{});
    ASSERT_EQ(w.size(), 1u) << gap_px;
    // The unsupported span: from one piece's end to the other's (gap + 1 px), less the support
    // radius (TripletOptions::max_ridge_offset_px) reaching into it from both ends.
    const double gap =
        (gap_px + 1 - 2 * WrinkleOptions{}.triplets.max_ridge_offset_px) * maps.pixel_pitch;
    const double expected =
        gap_px * 1.0 <= WrinkleOptions{}.curve.max_bridge_px ? full : full - gap;
    EXPECT_NEAR(w[0].length, expected, 2.5 * maps.pixel_pitch) << gap_px;
  }
}

TEST(ExtractWrinkles, ShortRidgesAreNotWrinkles) {
  RidgeScene sc;
  sc.height = 0.01;
  sc.sigma = 0.005;
  sc.size_x = sc.size_y = 0.035;  // the drawn crest is 1.5 cm long: below the 2 cm minimum
  // A narrow (15 deg) 160 x 120 camera: 1.7 mm pixels, like 640 x 480 at 60 deg, on a small image.
  const Frame f =
      sc.Render(CameraModel::LookAt(160, 120, 15 * kDeg, {0, 0, 1}, {0, 0, 0}, {0, 1, 0}));
  const SurfaceMaps maps = AnalyticMaps(sc, f);
  WrinkleOptions o;
  EXPECT_TRUE(ExtractWrinkles(f, maps, o).empty());
  o.curve.min_length = 0.005;
  o.curve.min_pixels = 6;
  EXPECT_EQ(ExtractWrinkles(f, maps, o).size(), 1u);
}

TEST(ExtractWrinkles, EmptyAndDegenerateInputsGiveNoWrinkle) {
  RidgeScene sc;
  const Frame f = sc.Render(CameraModel::DefaultOverhead(160, 120));
  const WrinkleOptions o;
  EXPECT_TRUE(ExtractWrinkles(Frame{}, SurfaceMaps{}, o).empty());
  EXPECT_TRUE(ExtractWrinkles(f, SurfaceMaps{}, o).empty());
  SurfaceMaps maps = AnalyticMaps(sc, f);
  // No ridge pixel.
  SurfaceMaps no_ridges = maps;
  no_ridges.ridges = cv::Mat::zeros(f.depth.size(), CV_8U);
  EXPECT_TRUE(ExtractWrinkles(f, no_ridges, o).empty());
  // No contour: ridges but no triplet, so no measurable wrinkle.
  SurfaceMaps no_contours = maps;
  no_contours.contours = cv::Mat::zeros(f.depth.size(), CV_8U);
  EXPECT_TRUE(ExtractWrinkles(f, no_contours, o).empty());
  // NaN depth and an empty valid map: nothing to read.
  Frame nan_frame = f;
  nan_frame.depth =
      cv::Mat(f.depth.size(), CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  SurfaceMaps nan_maps = maps;
  nan_maps.valid = cv::Mat::zeros(f.depth.size(), CV_8U);
  nan_maps.height = cv::Mat();
  EXPECT_TRUE(ExtractWrinkles(nan_frame, nan_maps, o).empty());
  // Without a pixel pitch nothing metric can be said.
  SurfaceMaps no_pitch = maps;
  no_pitch.pixel_pitch = 0;
  EXPECT_TRUE(ExtractWrinkles(f, no_pitch, o).empty());
}

TEST(ExtractWrinkles, BadMapsAndOptionsThrowClearErrors) {
  RidgeScene sc;
  const Frame f = sc.Render(CameraModel::DefaultOverhead(160, 120));
  SurfaceMaps maps = AnalyticMaps(sc, f);
  SurfaceMaps wrong = maps;
  wrong.contours = cv::Mat::zeros(60, 80, CV_8U);
  try {
    ExtractWrinkles(f, wrong, WrinkleOptions{});
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("SurfaceMaps::contours is 80x60"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("160x120"));
  }
  WrinkleOptions bad;
  bad.measure.coeff_spring = 0;
  try {
    ExtractWrinkles(f, maps, bad);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("coeff_spring"));
  }
}

TEST(ExtractWrinkles, IsDeterministic) {
  RidgeScene sc;
  sc.angle = 33 * kDeg;
  const Frame f = sc.Render(CameraModel::DefaultOverhead(320, 240));
  const SurfaceMaps maps = AnalyticMaps(sc, f);
  const auto a = ExtractWrinkles(f, maps, WrinkleOptions{});
  const auto b = ExtractWrinkles(f, maps, WrinkleOptions{});
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].score, b[i].score);  // bit for bit
    EXPECT_EQ(a[i].flattening_distance, b[i].flattening_distance);
    EXPECT_EQ(a[i].triplets.size(), b[i].triplets.size());
  }
}

TEST(MeasureWrinkle, ByHandTriplets) {
  Wrinkle w;
  w.length = 0.07;
  Triplet t1, t2;
  t1.width = 0.02;
  t1.height = 0.01;
  t1.geodesic = 0.025;
  t2.width = 0.04;
  t2.height = 0.02;
  t2.geodesic = 0.05;
  w.triplets = {t1, t2};
  MeasureWrinkle(MeasureOptions{}, &w);
  EXPECT_NEAR(w.length, 0.07, 1e-15);
  EXPECT_NEAR(w.mean_width, 0.03, 1e-15);
  EXPECT_NEAR(w.mean_height, 0.015, 1e-15);
  EXPECT_NEAR(w.volume, 0.07 * (0.0002 + 0.0008) / 2, 1e-15);
  EXPECT_NEAR(w.flattening_distance, 1.10 * (0.005 + 0.01) / 2, 1e-15);
  EXPECT_NEAR(w.score, std::log(70.0 * 15.0), 1e-12);  // millimetres inside the log
  w.triplets.clear();
  MeasureWrinkle(MeasureOptions{}, &w);
  EXPECT_EQ(w.score, 0.0);
  EXPECT_EQ(w.volume, 0.0);
}

}  // namespace
}  // namespace cb::perception
