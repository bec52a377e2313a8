// Ridges (Alg. 2) and contours (thesis 3.5 Def. 2, 4.4.3) on a Gaussian ridge; none on noise.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "perception/surface/surface.h"
#include "tests/support/synthetic_depth.h"

namespace cb::perception {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A ridge 8 mm high, sigma 8 mm (contour-to-contour 16 mm), on a base plane 5 mm up, seen from
// 0.6 m with a 40 degree lens: 1.36 mm per pixel, about the real cell's 1.8 mm at 640 x 480.
constexpr double kA = 0.008, kSigma = 0.008, kBase = 0.005;

struct RidgeScene {
  Frame frame;
  Eigen::Vector2d crest_a, crest_b;      // two image points on the crest line
  Eigen::Vector2d infl_a[2], infl_b[2];  // two image points on each inflection line
};

Eigen::Vector2d ToPixel(const CameraModel& cam, const Eigen::Vector3d& w) {
  return cam.Project(cam.world_T_camera.inverse() * w);
}

RidgeScene MakeRidge(double angle) {
  RidgeScene s;
  const CameraModel cam =
      CameraModel::LookAt(320, 240, 40 * kPi / 180, {0, 0, 0.6}, {0, 0, 0}, {0, 1, 0});
  testing::SyntheticOptions so;
  so.z_max = kBase + kA + 1e-3;
  s.frame = testing::RenderHeightField(
      cam, testing::GaussianRidge(kA, kSigma, angle, 0, 0, kBase),
      [](double, double) { return true; }, so);
  const Eigen::Vector3d d(std::cos(angle), std::sin(angle), 0),
      n(-std::sin(angle), std::cos(angle), 0);
  const Eigen::Vector3d top(0, 0, kBase + kA), infl(0, 0, kBase + kA * std::exp(-0.5));
  s.crest_a = ToPixel(cam, top - 0.2 * d);
  s.crest_b = ToPixel(cam, top + 0.2 * d);
  for (int k = 0; k < 2; ++k) {
    const double side = k == 0 ? -1 : 1;
    s.infl_a[k] = ToPixel(cam, infl + side * kSigma * n - 0.2 * d);
    s.infl_b[k] = ToPixel(cam, infl + side * kSigma * n + 0.2 * d);
  }
  return s;
}

double LineDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = (b - a).normalized();
  const Eigen::Vector2d r = p - a;
  return std::abs(r.x() * d.y() - r.y() * d.x());
}

class GaussianRidgeTest : public ::testing::TestWithParam<double> {};

TEST_P(GaussianRidgeTest, OnePixelWideRidgeOnTheCrestAndContoursAtTheInflections) {
  const double angle = GetParam() * kPi / 180;
  const RidgeScene s = MakeRidge(angle);
  const SurfaceMaps m = ComputeSurfaceMaps(s.frame);
  const int w = s.frame.depth.cols, h = s.frame.depth.rows, margin = 25;
  auto inside = [&](int u, int v) {
    return u >= margin && v >= margin && u < w - margin && v < h - margin;
  };

  // Ridge pixels: all within 1 px of the crest; exactly one per column (the ridge is closer to
  // horizontal than to vertical in the image, so a one-pixel-wide 8-connected line has one).
  int ridge_pixels = 0;
  double worst = 0;
  for (int u = margin; u < w - margin; ++u) {
    int in_column = 0;
    for (int v = margin; v < h - margin; ++v) {
      if (!m.ridges.at<uint8_t>(v, u)) continue;
      ++in_column;
      ++ridge_pixels;
      worst = std::max(worst, LineDistance({u, v}, s.crest_a, s.crest_b));
      // The direction of maximal curvature runs across the ridge (the image normal of the crest).
      const Eigen::Vector2d t = (s.crest_b - s.crest_a).normalized();
      const double across = std::atan2(t.x(), -t.y());  // image angle of the normal
      double diff = std::fmod(std::abs(m.k_max_direction.at<float>(v, u) - across), kPi);
      diff = std::min(diff, kPi - diff);
      EXPECT_LT(diff, 5 * kPi / 180) << "u " << u << " v " << v;
    }
    EXPECT_EQ(in_column, 1) << "column " << u;
  }
  EXPECT_LE(worst, 1.0) << "px from the true crest";
  EXPECT_GT(ridge_pixels, w - 2 * margin - 1);

  // Contours: every contour pixel (inside the margin) within 2 px of an inflection line, and
  // each inflection line has a contour pixel within 2 px in at least 95 % of the columns.
  for (auto method : {ContourMethod::kShapeIndexBoundary, ContourMethod::kLaplacianZeroCrossing}) {
    SurfaceMaps mc = m;
    ContourOptions co;
    co.method = method;
    DetectContours(co, &mc);
    double worst_c = 0;
    int columns_with[2] = {0, 0}, columns = 0;
    for (int u = margin; u < w - margin; ++u) {
      bool seen[2] = {false, false};
      ++columns;
      for (int v = margin; v < h - margin; ++v) {
        if (!inside(u, v) || !mc.contours.at<uint8_t>(v, u)) continue;
        const double d0 = LineDistance({u, v}, s.infl_a[0], s.infl_b[0]);
        const double d1 = LineDistance({u, v}, s.infl_a[1], s.infl_b[1]);
        worst_c = std::max(worst_c, std::min(d0, d1));
        if (d0 <= 2.0) seen[0] = true;
        if (d1 <= 2.0) seen[1] = true;
      }
      columns_with[0] += seen[0];
      columns_with[1] += seen[1];
    }
    const char* name = method == ContourMethod::kShapeIndexBoundary ? "shape index" : "laplacian";
    EXPECT_LE(worst_c, 2.0) << name;
    EXPECT_GE(columns_with[0], 0.95 * columns) << name;
    EXPECT_GE(columns_with[1], 0.95 * columns) << name;
  }
}

INSTANTIATE_TEST_SUITE_P(Angles, GaussianRidgeTest, ::testing::Values(0.0, 30.0, -20.0));

// A flat cloth with 0.5 mm Gaussian depth noise at the cell's 640 x 480 overhead view gives no
// ridge pixels (bound: none at all; the level-1 threshold is about 9 noise sigmas of k_max).
TEST(RidgeNoiseTest, NoisyPlaneGivesNoRidges) {
  Frame f;
  f.camera = CameraModel::DefaultOverhead();
  f.depth = cv::Mat(480, 640, CV_32F);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.0005);
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) f.depth.at<float>(v, u) = static_cast<float>(0.99 + noise(rng));
  f.mask = cv::Mat(480, 640, CV_8U, cv::Scalar(255));
  const SurfaceMaps m = ComputeSurfaceMaps(f);
  EXPECT_EQ(cv::countNonZero(m.ridges), 0);
  // Informative: how much curvature the noise leaves after the fit.
  cv::Mat k = cv::abs(m.k_max);
  double mx;
  cv::minMaxLoc(k, nullptr, &mx);
  const double planar = cv::countNonZero(m.shape_type == static_cast<uint8_t>(ShapeType::kNone));
  RecordProperty("max_abs_kmax", std::to_string(mx));
  std::printf(
      "noise 0.5 mm: max |k_max| %.1f 1/m, mean |k_max| %.2f 1/m, planar %.1f %%, contour px %d\n",
      mx, cv::mean(k)[0], 100.0 * planar / (640 * 480), cv::countNonZero(m.contours));
}

}  // namespace
}  // namespace cb::perception
