// The PCA-rotated polynomial (Eq. 4.1, 4.2) and the Hough split (Alg. 6) on exact point sets.

#include "perception/wrinkles/curve_fit.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace cb::perception {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// Angle between two undirected image directions [rad], in [0, pi/2].
double AxisAngle(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized()))));
}

// Pixels of a straight segment from p0 along angle `a` (image frame) for t in [t0, t1].
std::vector<Eigen::Vector2d> PixelLine(Eigen::Vector2d p0, double a, double t0, double t1,
                                       std::set<std::pair<int, int>>* seen) {
  std::vector<Eigen::Vector2d> out;
  for (double t = t0; t <= t1; t += 0.25) {
    const int u = static_cast<int>(std::lround(p0.x() + t * std::cos(a)));
    const int v = static_cast<int>(std::lround(p0.y() + t * std::sin(a)));
    if (seen->insert({u, v}).second) out.emplace_back(u, v);
  }
  return out;
}

TEST(FitPolyCurve, RecoversASymmetricQuarticInARotatedFrame) {
  // y = c2 x^2 + c4 x^4 over a symmetric x range: its point cloud has no x-y covariance, so the
  // PCA axes are the generating frame and the fit must be exact.
  const double phi = 35 * kDeg, c2 = 0.01, c4 = -2e-6;
  const Eigen::Vector2d e1(std::cos(phi), std::sin(phi)), e2(-std::sin(phi), std::cos(phi));
  const Eigen::Vector2d origin(100, 80);
  std::vector<Eigen::Vector2d> pts;
  for (double x = -30; x <= 30; x += 0.5)
    pts.push_back(origin + x * e1 + (c2 * x * x + c4 * x * x * x * x) * e2);
  PolyCurve c;
  ASSERT_TRUE(FitPolyCurve(pts, 5, &c));
  EXPECT_LT(c.rmse_px, 1e-8);
  EXPECT_LT(AxisAngle(c.axis, e1), 1e-9);
  EXPECT_NEAR(c.x_min, -30, 1e-9);
  EXPECT_NEAR(c.x_max, 30, 1e-9);
  // Every fitted point lies on the generating curve, and the slope (Eq. 4.2) is its derivative.
  const double s = c.axis.dot(e1) > 0 ? 1 : -1;  // axis sign chosen by the fit
  for (double x = -30; x <= 30; x += 7.5) {
    const Eigen::Vector2d truth = origin + x * e1 + (c2 * x * x + c4 * x * x * x * x) * e2;
    EXPECT_LT((c.Point(s * x) - truth).norm(), 1e-7) << x;
    const Eigen::Vector2d tangent = (e1 + (2 * c2 * x + 4 * c4 * x * x * x) * e2).normalized();
    EXPECT_LT(AxisAngle(c.Tangent(s * x), tangent), 1e-7) << x;
    EXPECT_NEAR(c.Normal(s * x).dot(c.Tangent(s * x)), 0.0, 1e-12);
  }
}

TEST(FitPolyCurve, PixelLineHasSubPixelResidualAndItsDirection) {
  std::set<std::pair<int, int>> seen;
  const auto pts = PixelLine({10, 10}, 30 * kDeg, 0, 60, &seen);
  PolyCurve c;
  ASSERT_TRUE(FitPolyCurve(pts, 5, &c));
  EXPECT_LT(c.rmse_px, 0.5);  // rounding to pixels moves a point by at most 0.5 px
  EXPECT_LT(AxisAngle(c.axis, {std::cos(30 * kDeg), std::sin(30 * kDeg)}), 1 * kDeg);
}

TEST(FitPolyCurve, DegenerateInputs) {
  PolyCurve c;
  EXPECT_FALSE(FitPolyCurve({}, 5, &c));
  EXPECT_FALSE(FitPolyCurve({{1, 1}}, 5, &c));
  EXPECT_FALSE(FitPolyCurve({{1, 1}, {1, 1}, {1, 1}}, 5, &c));  // all points coincide
  // Two points: a line (the order drops to distinct abscissae - 1).
  ASSERT_TRUE(FitPolyCurve({{0, 0}, {4, 3}}, 5, &c));
  EXPECT_EQ(c.coeffs.size(), 2);
  EXPECT_LT(c.rmse_px, 1e-12);
}

TEST(HoughTwoLines, FindsBothLinesOfACrossing) {
  std::set<std::pair<int, int>> seen;
  auto pts = PixelLine({0, 50}, 0, 0, 100, &seen);  // horizontal: normal angle 90 deg, rho 50
  const auto b = PixelLine({50, 50}, 60 * kDeg, -45, 45, &seen);  // normal angle 150 deg
  pts.insert(pts.end(), b.begin(), b.end());
  Eigen::Vector2d l1, l2;
  ASSERT_TRUE(HoughTwoLines(pts, CurveOptions{}, 8, &l1, &l2));
  EXPECT_NEAR(l1.x(), 90 * kDeg, 1.01 * kDeg);  // the longer line has the larger peak
  EXPECT_NEAR(l1.y(), 50, 1.0);
  EXPECT_NEAR(l2.x(), 150 * kDeg, 1.01 * kDeg);
  // rho of line 2: (50, 50) . (cos 150, sin 150)
  EXPECT_NEAR(l2.y(), 50 * std::cos(150 * kDeg) + 50 * std::sin(150 * kDeg), 1.0);
}

TEST(FitAndSplit, CrossingIsSplitIntoTwoStraightPieces) {
  std::set<std::pair<int, int>> seen;
  auto a = PixelLine({0, 50}, 0, 0, 100, &seen);
  auto b = PixelLine({50, 50}, 60 * kDeg, -45, 45, &seen);
  std::vector<Eigen::Vector2d> pts = a;
  pts.insert(pts.end(), b.begin(), b.end());
  PolyCurve whole;
  ASSERT_TRUE(FitPolyCurve(pts, 5, &whole));
  ASSERT_GT(whole.rmse_px, 2.0);  // the premise of Alg. 6
  const auto pieces = FitAndSplit(pts, CurveOptions{});
  ASSERT_EQ(pieces.size(), 2u);
  int horizontal = 0, oblique = 0;
  for (const auto& p : pieces) {
    EXPECT_LE(p.curve.rmse_px, 2.0);
    if (AxisAngle(p.curve.axis, {1, 0}) < 2 * kDeg) {
      ++horizontal;
      EXPECT_NEAR(static_cast<double>(p.points.size()), a.size(), 3);
    } else if (AxisAngle(p.curve.axis, {std::cos(60 * kDeg), std::sin(60 * kDeg)}) < 2 * kDeg) {
      ++oblique;
      EXPECT_NEAR(static_cast<double>(p.points.size()), b.size(), 3);
    }
  }
  EXPECT_EQ(horizontal, 1);
  EXPECT_EQ(oblique, 1);
}

TEST(FitAndSplit, RecordsTheSplitForFig46) {
  std::set<std::pair<int, int>> seen;
  auto pts = PixelLine({0, 50}, 0, 0, 100, &seen);
  const auto b = PixelLine({50, 50}, 60 * kDeg, -45, 45, &seen);
  pts.insert(pts.end(), b.begin(), b.end());
  std::vector<HoughSplit> splits;
  const auto pieces = FitAndSplit(pts, CurveOptions{}, &splits);
  ASSERT_EQ(pieces.size(), 2u);
  ASSERT_EQ(splits.size(), 1u);  // one split, both pieces straight
  const HoughSplit& s = splits[0];
  EXPECT_EQ(s.points.size(), pts.size());
  ASSERT_EQ(s.side.size(), pts.size());
  EXPECT_GT(s.rmse_px, 2.0);
  EXPECT_NEAR(s.line1.x(), 90 * kDeg, 1.01 * kDeg);
  EXPECT_NEAR(s.line2.x(), 150 * kDeg, 1.01 * kDeg);
  // the accumulator's peaks are where the lines came from: row = theta bin (1 degree)
  ASSERT_EQ(s.accumulator.rows, 180);
  EXPECT_EQ(s.peak1.y, 90);
  EXPECT_NEAR(s.peak2.y, 150, 1);
  EXPECT_FLOAT_EQ(s.accumulator.at<float>(s.peak1), [&] {
    double hi = 0;
    cv::minMaxLoc(s.accumulator, nullptr, &hi);
    return static_cast<float>(hi);
  }());
  // sides: the horizontal line's points (away from the crossing) are on side 0
  int side0_on_a = 0, a_far = 0;
  for (size_t i = 0; i < pts.size(); ++i)
    if (std::abs(pts[i].y() - 50) < 0.5 && std::abs(pts[i].x() - 50) > 10) {
      ++a_far;
      side0_on_a += s.side[i] == 0;
    }
  EXPECT_EQ(side0_on_a, a_far);
  // without a split, nothing is recorded
  std::vector<HoughSplit> none;
  std::set<std::pair<int, int>> fresh;
  FitAndSplit(PixelLine({0, 0}, 0, 0, 60, &fresh), CurveOptions{}, &none);
  EXPECT_TRUE(none.empty());
}

TEST(FitAndSplit, VeeIsSplitAtItsApexOnlyWhenTheFitIsWorseThanTheTolerance) {
  std::set<std::pair<int, int>> seen;
  auto pts = PixelLine({20, 20}, 45 * kDeg, 0, 50, &seen);
  const auto b = PixelLine({20, 20}, -45 * kDeg, 0, 50, &seen);
  pts.insert(pts.end(), b.begin(), b.end());
  // A quintic follows a 90 degree V of this size to within the default 2 px (Alg. 6 keeps it);
  // a tolerance below the whole fit's RMSE splits it into its two arms.
  PolyCurve whole;
  ASSERT_TRUE(FitPolyCurve(pts, 5, &whole));
  ASSERT_LT(whole.rmse_px, 2.0);
  EXPECT_EQ(FitAndSplit(pts, CurveOptions{}).size(), 1u);
  CurveOptions tight;
  tight.split_rmse_px = 0.5 * whole.rmse_px;
  const auto pieces = FitAndSplit(pts, tight);
  ASSERT_EQ(pieces.size(), 2u);
  for (const auto& p : pieces) {
    EXPECT_LE(p.curve.rmse_px, 0.5);
    EXPECT_NEAR(AxisAngle(p.curve.axis, {1, 0}), 45 * kDeg, 2 * kDeg);
  }
}

TEST(FitAndSplit, StraightLineIsNotSplitAndTinySetsAreDropped) {
  std::set<std::pair<int, int>> seen;
  const auto line = PixelLine({5, 5}, 20 * kDeg, 0, 80, &seen);
  const auto pieces = FitAndSplit(line, CurveOptions{});
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_EQ(pieces[0].points.size(), line.size());
  EXPECT_TRUE(FitAndSplit({{0, 0}, {1, 0}, {2, 0}}, CurveOptions{}).empty());  // < min_pixels
}

TEST(CurveOptions, IsValidExplains) {
  std::string why;
  CurveOptions o;
  EXPECT_TRUE(o.IsValid(&why));
  o.min_pixels = 3;  // below degree + 1
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THAT(why, ::testing::HasSubstr("min_pixels"));
  o = CurveOptions{};
  o.split_angle = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THAT(why, ::testing::HasSubstr("split_angle"));
}

}  // namespace
}  // namespace cb::perception
