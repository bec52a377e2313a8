// Clustering baseline (thesis 3.4, Alg. 1) on analytic surfaces rendered through the default
// overhead camera (640 x 480, 1 m above the table).
#include "perception/baseline/clustering.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "cell/error.h"
#include "perception/baseline/reference_plane.h"
#include "tests/support/synthetic_depth.h"

namespace cb::perception {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A 0.5 x 0.4 m cloth (5 mm thick base) with one Gaussian ridge, 2 cm high, sigma 1.5 cm,
// at 30 deg from +x through (0.02, -0.01):
//
//   +---------------------+  y = +0.2
//   |               ___---|  <- crosses x = +0.25 at y = +0.123
//   |        ___---       |
//   |___---               |  <- crosses x = -0.25 at y = -0.166
//   +---------------------+  y = -0.2
constexpr double kAngle = 30 * kPi / 180, kX0 = 0.02, kY0 = -0.01;
constexpr double kHeight = 0.02, kSigma = 0.015;

testing::SyntheticOptions Fast() {
  testing::SyntheticOptions o;
  o.z_max = 0.03;  // everything lies below 3 cm: a short ray march
  return o;
}

const Frame& RidgeFrame() {
  static const Frame f = testing::RenderHeightField(
      CameraModel::DefaultOverhead(),
      testing::GaussianRidge(kHeight, kSigma, kAngle, kX0, kY0), testing::Rectangle(0.5, 0.4),
      Fast());
  return f;
}

const Frame& PlaneFrame() {
  static const Frame f = testing::RenderHeightField(
      CameraModel::DefaultOverhead(), [](double, double) { return 0.005; },
      testing::Rectangle(0.5, 0.4), Fast());
  return f;
}

// World point on the horizontal plane z = h seen at pixel `px`.
Eigen::Vector3d OnPlane(const CameraModel& cam, const Eigen::Vector2d& px, double h) {
  const Eigen::Vector3d o = cam.world_T_camera.translation();
  const Eigen::Vector3d d = cam.world_T_camera.linear() * cam.Backproject(px.x(), px.y(), 1.0);
  return o + (h - o.z()) / d.z() * d;
}

// Half width across the ridge of the band where it is at least sigma_1 high: A exp(-b^2 / 2
// sigma^2) = sigma_1 gives b = sigma sqrt(2 ln(A / sigma_1)): 2.69 sigma for the default
// sigma_1 = 0.5 thesis units = 0.53 mm (1.95 sigma for 3 mm).
double BandHalfWidth(double sigma1) { return kSigma * std::sqrt(2 * std::log(kHeight / sigma1)); }

TEST(ClusteringTest, FindsASingleGaussianRidge) {
  const double band = BandHalfWidth(ClusteringOptions{}.sigma1);
  ClusteringDebug debug;
  const std::vector<Wrinkle> w = DetectWrinklesClustering(RidgeFrame(), {}, &debug);
  ASSERT_EQ(w.size(), 1u);
  const Wrinkle& r = w[0];
  // Orientation: image right = world +x, image down = world -y.
  const Eigen::Vector2d expected_dir(std::cos(kAngle), -std::sin(kAngle));
  EXPECT_GT(std::abs(r.direction_px.dot(expected_dir)), std::cos(3 * kPi / 180));
  // Centre on the ridge line (the band is symmetric about it): within 1 cm across, and along
  // the line near the middle of its clipped part (x from -0.25 to 0.25: midpoint x = 0).
  const Eigen::Vector3d c = OnPlane(RidgeFrame().camera, r.centre_px, 0.015);
  const Eigen::Vector2d n(-std::sin(kAngle), std::cos(kAngle));
  EXPECT_LT(std::abs((c.head<2>() - Eigen::Vector2d(kX0, kY0)).dot(n)), 0.01);
  EXPECT_NEAR(c.x(), 0.0, 0.03);
  // End points: the ridge crosses both short edges x = -+0.25 (at y = -0.166 and +0.123), and
  // Alg. 1 picks the x- or the y-extreme pair, whichever is longer; both lie on those edges,
  // each anywhere along the edge within the flagged band: its half width across the ridge is
  // at most `band` (where the ridge is sigma_1 high) plus the 20 px patch's half size and two
  // smoothing sigmas (14 px x 1.74 mm/px = 2.4 cm), i.e. w = (band + 2.4 cm) / cos 30 along the
  // edge. The length then lies between sqrt(0.5^2 + (0.289 -+ 2w)^2).
  const double xa = OnPlane(RidgeFrame().camera, r.end_a_px, 0.005).x();
  const double xb = OnPlane(RidgeFrame().camera, r.end_b_px, 0.005).x();
  EXPECT_NEAR(std::min(xa, xb), -0.25, 0.005);
  EXPECT_NEAR(std::max(xa, xb), 0.25, 0.005);
  const double rise = 0.5 * std::tan(kAngle), w_edge = (band + 0.024) / std::cos(kAngle);
  EXPECT_GT(r.length, std::hypot(0.5, rise - 2 * w_edge) - 0.003);
  EXPECT_LT(r.length, std::hypot(0.5, rise + 2 * w_edge) + 0.003);
  // Height: robust peak of |d - d_c|, d_c the cloth base: between 80 % and 100 % of 2 cm.
  EXPECT_GT(r.mean_height, 0.8 * kHeight);
  EXPECT_LT(r.mean_height, 1.0 * kHeight + 1e-3);
  // Width: area / length of the band: at least the sigma_1 band 2 x `band` (8.1 cm), at most
  // that plus the widening above on both sides (+ 4.8 cm); the 30 deg cut at the edges changes
  // area / length little.
  EXPECT_GT(r.mean_width, 2 * band * 0.9);
  EXPECT_LT(r.mean_width, 2 * (band + 0.024));
  EXPECT_NEAR(r.score, std::log(r.length * 1e3 * r.mean_height * 1e3), 1e-12);
  EXPECT_NEAR(r.volume, r.length * r.mean_width * r.mean_height, 1e-15);
  // Flattening distance: (arc - chord) of the Gaussian cross-section x 1.10, integrated
  // numerically: at most over the whole profile, at least over the band |s| < `band`.
  auto excess = [&](double half) {
    double arc = 0;
    const double ds = 1e-5;
    for (double s = -half; s < half; s += ds) {
      const double slope = -kHeight * s / (kSigma * kSigma) * std::exp(-0.5 * s * s / (kSigma * kSigma));
      arc += std::sqrt(1 + slope * slope) * ds;
    }
    return 1.10 * (arc - 2 * half);
  };
  EXPECT_GT(r.flattening_distance, 0.9 * excess(band));
  EXPECT_LT(r.flattening_distance, 1.05 * excess(6 * kSigma));
  EXPECT_TRUE(r.triplets.empty());
  EXPECT_EQ(r.pixel_count, cv::countNonZero(debug.labels == 0));
  EXPECT_EQ(debug.centres.size(), 100u);
}

// The reference plane d_c stays on the flat cloth beside a tall ridge: what the iterated refit
// leaves is the pull of the ridge's tails under the 1 mm cut, 2 (1 - Phi(2.45)) A sigma
// sqrt(2 pi) x crest length / cloth area = 1.1e-5 m^2 x 0.58 m / 0.2 m^2 = 0.03 mm; bound
// 0.1 mm, a fifth of sigma_1 (a single refit left 0.5 mm, the whole thesis threshold).
TEST(ClusteringTest, ReferencePlaneStaysOnTheFlatClothBesideATallRidge) {
  const Frame& f = RidgeFrame();
  const cv::Mat support = ClothSupport(f);
  const ReferencePlane plane = FitReferencePlane(f.depth, support);
  ASSERT_TRUE(plane.valid);
  const Eigen::Vector2d n(-std::sin(kAngle), std::cos(kAngle));
  double worst = 0;
  int flat = 0;
  for (int v = 0; v < f.depth.rows; ++v)
    for (int u = 0; u < f.depth.cols; ++u) {
      if (!support.at<uint8_t>(v, u)) continue;
      const double z = f.depth.at<float>(v, u);
      const Eigen::Vector3d w = f.camera.world_T_camera * f.camera.Backproject(u, v, z);
      if (std::abs((w.head<2>() - Eigen::Vector2d(kX0, kY0)).dot(n)) < 8 * kSigma) continue;
      worst = std::max(worst, std::abs(z - plane.At(u, v)));
      ++flat;
    }
  ASSERT_GT(flat, 10000);
  EXPECT_LT(worst, 1e-4);
}

TEST(ClusteringTest, PlaneGivesNoWrinkle) {
  EXPECT_TRUE(DetectWrinklesClustering(PlaneFrame(), {}).empty());
}

TEST(ClusteringTest, TiltedNoisyPlaneGivesNoWrinkleWithItsNoiseFigure) {
  // 10 deg tilted cloth plane with Kinect-like 1.5 mm noise: the affine d_c absorbs the tilt,
  // and sigma_1 = 0.53 mm + 2 x 1.5 mm = 3.5 mm holds the noise's own feature (~1.2 mm).
  testing::SyntheticOptions o = Fast();
  o.z_max = 0.1;
  o.noise_sigma = 0.0015;
  const double t = std::tan(10 * kPi / 180);
  const Frame f = testing::RenderHeightField(
      CameraModel::DefaultOverhead(320, 240), [&](double x, double) { return 0.05 + t * x; },
      testing::Rectangle(0.5, 0.4), o);
  EXPECT_TRUE(DetectWrinklesClustering(f, ClusteringOptions::ForDepthNoise(0.0015)).empty());
  // With the noise-free default (0.53 mm) the noise itself is "wrinkled".
  EXPECT_FALSE(DetectWrinklesClustering(f, {}).empty());
}

TEST(ClusteringTest, Sigma1FollowsTheDepthNoiseFigure) {
  // The thesis's 0.5 units on the 0.5 x 0.4 m cloth (1 unit = 0.640 m / 600).
  EXPECT_NEAR(ClusteringOptions{}.sigma1, 0.5 * std::hypot(0.5, 0.4) / 600, 1e-15);
  EXPECT_NEAR(ClusteringOptions{}.sigma1, 0.000534, 1e-6);
  EXPECT_EQ(ClusteringOptions::ForDepthNoise(0).sigma1, ClusteringOptions{}.sigma1);
  EXPECT_NEAR(ClusteringOptions::ForDepthNoise(0.002).sigma1, 0.5 * kThesisUnit + 0.004, 1e-15);
  std::string why;
  EXPECT_TRUE(ClusteringOptions::ForDepthNoise(0.002).IsValid(&why)) << why;
}

TEST(ClusteringTest, DeterministicForAFixedSeed) {
  const auto a = DetectWrinklesClustering(RidgeFrame(), {});
  const auto b = DetectWrinklesClustering(RidgeFrame(), {});
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].centre_px, b[i].centre_px);
    EXPECT_EQ(a[i].length, b[i].length);
    EXPECT_EQ(a[i].pixel_count, b[i].pixel_count);
  }
}

TEST(ClusteringTest, DegenerateInputsGiveAnEmptyResult) {
  Frame f = PlaneFrame();
  f.mask.setTo(0);
  EXPECT_TRUE(DetectWrinklesClustering(f, {}).empty());  // empty mask
  f = PlaneFrame();
  f.depth.setTo(std::numeric_limits<float>::quiet_NaN());
  EXPECT_TRUE(DetectWrinklesClustering(f, {}).empty());  // all NaN
  Frame one;
  one.camera = CameraModel::DefaultOverhead(1, 1);
  one.depth = cv::Mat(1, 1, CV_32F, cv::Scalar(1.0f));
  EXPECT_TRUE(DetectWrinklesClustering(one, {}).empty());  // 1 x 1
  // Holes: a quarter of the ridge map's pixels NaN still finds the ridge.
  f = RidgeFrame();
  for (int v = 0; v < f.depth.rows; v += 2)
    for (int u = 0; u < f.depth.cols; u += 2) f.depth.at<float>(v, u) = NAN;
  EXPECT_EQ(DetectWrinklesClustering(f, {}).size(), 1u);
}

TEST(ClusteringTest, InvalidInputThrowsAClearError) {
  Frame f = PlaneFrame();
  f.camera.width = 320;  // depth 640 x 480 disagrees with the camera
  try {
    DetectWrinklesClustering(f, {});
    FAIL() << "expected cb::Error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "clustering baseline: invalid frame: depth is 640x480 but the camera is 320x480");
  }
  ClusteringOptions o;
  o.sigma1 = -1;
  try {
    DetectWrinklesClustering(PlaneFrame(), o);
    FAIL() << "expected cb::Error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "clustering baseline: invalid options: sigma1 must be a positive length [m]");
  }
}

}  // namespace
}  // namespace cb::perception
