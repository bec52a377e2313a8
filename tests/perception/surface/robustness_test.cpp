// Bad and awkward input: holes, empty masks, NaN maps, tiny maps, malformed frames, options;
// the stage chain's stop_after; determinism; a flat cloth's rim; real sensor depth maps.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "cell/error.h"
#include "cell/io/depth_png.h"
#include "perception/surface/surface.h"
#include "tests/support/synthetic_depth.h"

namespace cb::perception {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

Frame Bump(int w = 160, int h = 120) {
  const CameraModel cam = CameraModel::LookAt(w, h, 0.6, {0, 0, 0.6}, {0, 0, 0}, {0, 1, 0});
  testing::SyntheticOptions so;
  so.z_max = 0.03;
  return testing::RenderHeightField(
      cam, [](double x, double y) { return 0.01 + 0.015 * std::exp(-(x * x + y * y) / 2e-3); },
      [](double, double) { return true; }, so);
}

bool AllFinite(const cv::Mat& m) {
  if (m.empty()) return true;
  cv::Mat f;
  m.convertTo(f, CV_32F);
  return cv::checkRange(f);
}

void ExpectNoNaN(const SurfaceMaps& m) {
  for (const cv::Mat* x :
       {&m.depth, &m.height, &m.fx, &m.fy, &m.fxx, &m.fyy, &m.fxy, &m.mean_curvature,
        &m.gaussian_curvature, &m.k_max, &m.k_min, &m.k_max_direction, &m.shape_index})
    EXPECT_TRUE(AllFinite(*x));
}

TEST(PreprocessTest, SmallHolesAreFilledAndValidLargeHolesExcluded) {
  Frame f = Bump();
  // A 3 x 3 dropout and a 20 x 20 one inside the cloth.
  f.depth(cv::Rect(40, 40, 3, 3)).setTo(kNaN);
  f.depth(cv::Rect(100, 60, 20, 20)).setTo(kNaN);
  const Frame clean = Bump();
  const SurfaceMaps m = ComputeSurfaceMaps(f);
  ExpectNoNaN(m);
  EXPECT_EQ(m.valid.at<uint8_t>(41, 41), 255);
  EXPECT_EQ(m.valid.at<uint8_t>(70, 110), 0);
  EXPECT_EQ(cv::countNonZero(m.valid), 160 * 120 - 400);
  // The filled small hole is close to the true surface (within 0.5 mm after the fit).
  EXPECT_NEAR(-m.height.at<float>(41, 41), clean.depth.at<float>(41, 41), 5e-4);
  PreprocessOptions strict;
  strict.max_hole_area = 0;
  EXPECT_EQ(Preprocess(f, strict).valid.at<uint8_t>(41, 41), 0);
}

TEST(PreprocessTest, EmptyMaskAllNaNAndTinyMapsGiveEmptyResults) {
  Frame f = Bump();
  f.mask = cv::Mat::zeros(f.depth.size(), CV_8U);
  SurfaceMaps m = ComputeSurfaceMaps(f);
  EXPECT_EQ(cv::countNonZero(m.valid), 0);
  EXPECT_EQ(cv::countNonZero(m.ridges), 0);
  EXPECT_EQ(m.k_max.size(), f.depth.size());

  f = Bump();
  f.depth.setTo(kNaN);
  m = ComputeSurfaceMaps(f);
  EXPECT_EQ(cv::countNonZero(m.valid), 0);
  EXPECT_EQ(cv::countNonZero(m.contours), 0);

  for (cv::Size s : {cv::Size(1, 1), cv::Size(3, 2), cv::Size(7, 5)}) {
    Frame t;
    t.camera = CameraModel::DefaultOverhead(s.width, s.height);
    t.depth = cv::Mat(s, CV_32F, cv::Scalar(0.9));
    EXPECT_NO_THROW(m = ComputeSurfaceMaps(t)) << s;
    if (s.area() < 25) {
      EXPECT_EQ(cv::countNonZero(m.valid), 0) << s;
    }
    ExpectNoNaN(m);
  }
}

TEST(PreprocessTest, MalformedFramesAndOptionsThrowWithTheReason) {
  Frame f = Bump();
  f.depth.convertTo(f.depth, CV_64F);
  try {
    ComputeSurfaceMaps(f);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "Preprocess: invalid frame: depth must be CV_32F (metres)");
  }
  f = Bump();
  f.mask = cv::Mat::zeros(10, 10, CV_8U);
  EXPECT_THROW(ComputeSurfaceMaps(f), Error);
  SurfaceOptions o;
  o.shape_index.majority_radius = -1;
  try {
    ComputeSurfaceMaps(Bump(), o);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "ComputeSurfaceMaps: invalid options: ShapeIndexOptions: majority_radius must be "
                 "in [0, 50] px");
  }
  o = SurfaceOptions{};
  o.ridges.thresholds[1] = std::nan("");
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "RidgeOptions: thresholds must be positive and finite [1/m]");
}

TEST(ComputeSurfaceMapsTest, StopsAfterTheRequestedStage) {
  const Frame f = Bump();
  SurfaceOptions o;
  o.stop_after = SurfaceStage::kPreprocess;
  SurfaceMaps m = ComputeSurfaceMaps(f, o);
  EXPECT_FALSE(m.depth.empty());
  EXPECT_TRUE(m.height.empty());
  o.stop_after = SurfaceStage::kCurvatures;
  m = ComputeSurfaceMaps(f, o);
  EXPECT_FALSE(m.k_max.empty());
  EXPECT_TRUE(m.shape_type.empty());
  o.stop_after = SurfaceStage::kRidges;
  m = ComputeSurfaceMaps(f, o);
  EXPECT_FALSE(m.ridges.empty());
  EXPECT_TRUE(m.contours.empty());
  EXPECT_GT(m.timings.fit_ms, 0.0);
  EXPECT_EQ(m.timings.contours_ms, 0.0);
  EXPECT_NE(m.timings.Summary().find("total"), std::string::npos);
}

bool SameBytes(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  for (int r = 0; r < a.rows; ++r)
    if (std::memcmp(a.ptr(r), b.ptr(r), a.cols * a.elemSize()) != 0) return false;
  return true;
}

TEST(ComputeSurfaceMapsTest, IsDeterministicBitForBit) {
  const Frame f = Bump();
  const SurfaceMaps a = ComputeSurfaceMaps(f), b = ComputeSurfaceMaps(f);
  EXPECT_TRUE(SameBytes(a.k_max, b.k_max));
  EXPECT_TRUE(SameBytes(a.k_max_direction, b.k_max_direction));
  EXPECT_TRUE(SameBytes(a.shape_type, b.shape_type));
  EXPECT_TRUE(SameBytes(a.ridges, b.ridges));
  EXPECT_TRUE(SameBytes(a.contours, b.contours));
}

// A flat 5 mm cloth on the table: the depth steps at the cloth's rim, but the mask cuts the
// table away and pre-processing continues the cloth outwards, so the rim makes no ridge.
TEST(ComputeSurfaceMapsTest, FlatClothRimMakesNoRidges) {
  const CameraModel cam = CameraModel::DefaultOverhead(320, 240);
  testing::SyntheticOptions so;
  so.z_max = 0.006;
  const Frame f = testing::RenderHeightField(
      cam, [](double, double) { return 0.005; }, testing::Rectangle(0.5, 0.4), so);
  ASSERT_GT(cv::countNonZero(f.mask), 10000);
  ASSERT_LT(cv::countNonZero(f.mask), 320 * 240);
  const SurfaceMaps m = ComputeSurfaceMaps(f);
  EXPECT_EQ(cv::countNonZero(m.ridges), 0);
  EXPECT_EQ(cv::countNonZero(m.contours), 0);
  EXPECT_EQ(cv::countNonZero(m.valid), cv::countNonZero(f.mask));
}

// Real Kinect-like depth maps of garments spread flat (CTU, see the data README; nominal VGA
// intrinsics; no mask, so the table is included): the chain runs, results are finite, and the
// Kinect profile does what it is for (surface.h, KinectVga: 46 px patches smooth the ~4 mm
// disparity terraces that 22 px patches turn into curvature): it keeps at most half the ridge
// pixels of the default profile on each map. Measured with the k_max thresholds 25 / 37.5 /
// 31.25 1/m: default 3.6-5.5 %, Kinect 0.67-1.52 % of the valid pixels (ratio 0.18-0.28).
// (Before the coarse thresholds were corrected from 53 / 62.5 to 37.5 / 31.25 1/m, the Kinect
// profile gave 0.48-1.17 % and an absolute bound of 1.5 % was used.)
TEST(ComputeSurfaceMapsTest, RealSpreadGarmentsParseCleanly) {
  for (const char* name : {"cloD00023.png", "cloD01158.png", "cloD02321.png"}) {
    Frame f;
    f.depth = io::ReadDepthPng16(std::string(CB_SHARED_DIR) + "/data/ctu-spread-garments/" + name);
    f.camera = CameraModel{};  // 640 x 480, fx = fy = 570.3 (assumed, see the README)
    ASSERT_EQ(f.depth.cols, 640);
    const SurfaceMaps m = ComputeSurfaceMaps(f, SurfaceOptions::KinectVga());
    ExpectNoNaN(m);
    const int valid = cv::countNonZero(m.valid);
    EXPECT_GT(valid, 100000) << name;
    const double ridge_fraction = double(cv::countNonZero(m.ridges)) / valid;
    const SurfaceMaps d = ComputeSurfaceMaps(f, SurfaceOptions{});
    const double default_fraction = double(cv::countNonZero(d.ridges)) / valid;
    EXPECT_LT(ridge_fraction, 0.5 * default_fraction) << name;
    std::printf("%s: valid %d, ridge px %d (%.2f %%; default profile %.2f %%), contour px %d, %s\n",
                name, valid, cv::countNonZero(m.ridges), 100 * ridge_fraction,
                100 * default_fraction, cv::countNonZero(m.contours), m.timings.Summary().c_str());
  }
}

}  // namespace
}  // namespace cb::perception
