// Grasp candidates (thesis 4.5.1): the Mahalanobis filter of Eq. 4.4 against a closed-form
// 1D computation, normals and gripper rotation on the analytic ridge, the two rankings.

#include "perception/wrinkles/grasp.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "cell/error.h"
#include "perception/wrinkles/wrinkles.h"
#include "ridge_scene.h"

namespace cb::perception {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

double WrapHalfTurn(double a) {
  while (a <= -kPi / 2) a += kPi;
  while (a > kPi / 2) a -= kPi;
  return a;
}

TEST(MahalanobisInliers, CollinearPointsMatchTheOneDimensionalFormula) {
  // Points at u = 0..59 on one row. For point i the window holds j with |j - i| <= 16; along the
  // row the distance is |i - mean| / sqrt(var + 1/12) (the covariance is diagonal: the row
  // direction carries the spread, the other axis only the regulariser), so the expected
  // verdict follows from sums over integers alone.
  std::vector<Eigen::Vector2d> px;
  for (int i = 0; i < 60; ++i) px.emplace_back(i, 7);
  const GraspOptions o;
  const auto keep = MahalanobisInliers(px, o);
  int kept = 0;
  for (int i = 0; i < 60; ++i) {
    const int lo = std::max(0, i - 16), hi = std::min(59, i + 16), n = hi - lo + 1;
    const double mean = 0.5 * (lo + hi);
    const double var = (static_cast<double>(n) * n - 1) / 12.0;  // of n consecutive integers
    const double d = std::abs(i - mean) / std::sqrt(var + 1.0 / 12.0);
    EXPECT_EQ(keep[i], d <= 0.5) << i << " d " << d;
    kept += keep[i];
  }
  EXPECT_EQ(keep[0], false);  // the ends are not 'central'
  EXPECT_EQ(keep[30], true);
  EXPECT_GT(kept, 30);
  // An isolated point and a pair are outliers (fewer than 3 in the window).
  EXPECT_EQ(MahalanobisInliers({{100, 100}}, o), std::vector<bool>{false});
  EXPECT_EQ(MahalanobisInliers({{0, 0}, {1, 0}}, o), (std::vector<bool>{false, false}));
}

TEST(MahalanobisInliers, OffsetPointNextToALineIsAnOutlier) {
  std::vector<Eigen::Vector2d> px;
  for (int i = 0; i < 40; ++i) px.emplace_back(i, 0);
  px.emplace_back(20, 5);  // 5 px beside the middle of the line
  const auto keep = MahalanobisInliers(px, GraspOptions{});
  EXPECT_FALSE(keep.back());
  EXPECT_TRUE(keep[20]);
}

class RidgeGrasp : public ::testing::TestWithParam<double> {};

TEST_P(RidgeGrasp, NormalsPointUpAndFingersCloseAcrossTheRidge) {
  testing::RidgeScene sc;
  sc.angle = GetParam() * kDeg;
  const Frame f = sc.Render(CameraModel::DefaultOverhead(320, 240));
  const SurfaceMaps maps = testing::AnalyticMaps(sc, f);
  const auto wrinkles = ExtractWrinkles(f, maps, WrinkleOptions{});
  ASSERT_EQ(wrinkles.size(), 1u);
  const auto g = ComputeGraspCandidates(f, maps, wrinkles, GraspOptions{});
  ASSERT_GT(g.size(), 10u);
  ASSERT_LT(g.size(), wrinkles[0].triplets.size());  // the ends were filtered out
  // World up in the camera frame (the camera looks straight down: -z of the camera).
  const Eigen::Vector3d up =
      f.camera.world_T_camera.linear().transpose() * Eigen::Vector3d::UnitZ();
  // Fingers close across the ridge: world direction Normal() = (-sin a, cos a). In the
  // tangent-plane frame (e1 = camera x = world x, e2 = n x e1 = world y for n = up) its angle
  // is a + 90 degrees, modulo a half turn.
  const double expected_rotation = WrapHalfTurn(sc.angle + kPi / 2);
  std::vector<bool> hseen(g.size()), fseen(g.size());
  for (const GraspCandidate& c : g) {
    // The normal is the surface's at the candidate: world (-grad h, 1) normalised, with
    // grad h = h'(s) Normal(), h'(s) = -A s / sigma^2 e^{-s^2 / 2 sigma^2} (the drawn crest is
    // up to half a pixel off s = 0, where the slope is already ~7 degrees). A best-fit plane over
    // a disc centred at s has the slope at s for a parabolic profile; the Gaussian differs by
    // little over the 1 cm disc. Skipped where the cloth's edge cuts the disc.
    const Eigen::Vector3d pw = f.camera.world_T_camera * c.position;
    const double edge =
        std::min(0.5 * sc.size_x - std::abs(pw.x()), 0.5 * sc.size_y - std::abs(pw.y()));
    const Eigen::Vector3d n_true = sc.TrueNormalCamera(f.camera, c.position);
    if (edge > 0.015) {
      EXPECT_LT(std::acos(std::min(1.0, c.normal.dot(n_true))), 3 * kDeg);
    }
    EXPECT_GT(c.normal.dot(up), 0.9);  // faces the camera
    EXPECT_LT(std::abs(WrapHalfTurn(c.gripper_rotation - expected_rotation)), 3 * kDeg);
    EXPECT_DOUBLE_EQ(c.flatness, c.height / c.width);
    EXPECT_EQ(c.wrinkle_index, 0);
    ASSERT_GE(c.height_rank, 0);
    ASSERT_GE(c.flatness_rank, 0);
    hseen[c.height_rank] = fseen[c.flatness_rank] = true;
  }
  for (size_t r = 0; r < g.size(); ++r) EXPECT_TRUE(hseen[r] && fseen[r]) << r;  // permutations
}

INSTANTIATE_TEST_SUITE_P(Angles, RidgeGrasp, ::testing::Values(0.0, 30.0, 90.0, 140.0));

TEST(ComputeGraspCandidates, RankingsFollowWorldHeightAndFlatness) {
  // A flat table 1 m below the camera; three clusters of triplets whose ridge points are at
  // different heights and with different h/w. Candidates come from the frame's depth for the
  // normal only, so the positions are the triplets' own.
  const CameraModel cam = CameraModel::DefaultOverhead(160, 120);
  Frame f;
  f.camera = cam;
  f.depth = cv::Mat(cam.height, cam.width, CV_32F, cv::Scalar(1.0f));
  f.mask = cv::Mat(cam.height, cam.width, CV_8U, cv::Scalar(255));
  SurfaceMaps maps;
  maps.pixel_pitch = 1.0 / cam.fx;
  std::vector<Wrinkle> w(3);
  const double top[3] = {0.02, 0.05, 0.01};  // world height of the ridge points [m]
  const double flat[3] = {0.5, 0.1, 0.3};    // h / w
  for (int k = 0; k < 3; ++k) {
    for (int i = 0; i < 40; ++i) {
      Triplet t;
      t.ridge_px = Eigen::Vector2d(20 + i, 20 + 35 * k);
      t.ridge = cam.Backproject(t.ridge_px.x(), t.ridge_px.y(), 1.0 - top[k]);
      t.width = 0.02;
      t.height = flat[k] * t.width;
      w[k].triplets.push_back(t);
    }
  }
  const auto g = ComputeGraspCandidates(f, maps, w, GraspOptions{});
  ASSERT_FALSE(g.empty());
  for (const auto& a : g) {
    for (const auto& b : g) {
      const double za = top[a.wrinkle_index], zb = top[b.wrinkle_index];
      if (za > zb) {
        EXPECT_LT(a.height_rank, b.height_rank);
      }
      if (a.flatness > b.flatness) {
        EXPECT_LT(a.flatness_rank, b.flatness_rank);
      }
    }
    EXPECT_NEAR(a.normal.z(), -1.0, 1e-9);  // the table faces the camera
  }
  // The best of each ranking is the highest / the sharpest cluster.
  for (const auto& a : g) {
    if (a.height_rank == 0) {
      EXPECT_EQ(a.wrinkle_index, 1);
    }
    if (a.flatness_rank == 0) {
      EXPECT_EQ(a.wrinkle_index, 0);
    }
  }
}

TEST(ComputeGraspCandidates, EmptyInputsAndBadOptions) {
  const CameraModel cam = CameraModel::DefaultOverhead(160, 120);
  Frame f;
  f.camera = cam;
  f.depth = cv::Mat(cam.height, cam.width, CV_32F, cv::Scalar(1.0f));
  EXPECT_TRUE(ComputeGraspCandidates(f, SurfaceMaps{}, {}, GraspOptions{}).empty());
  EXPECT_TRUE(ComputeGraspCandidates(Frame{}, SurfaceMaps{}, {Wrinkle{}}, GraspOptions{}).empty());
  // Triplets over NaN depth: no normal can be estimated, so no candidate.
  std::vector<Wrinkle> w(1);
  for (int i = 0; i < 30; ++i) {
    Triplet t;
    t.ridge_px = Eigen::Vector2d(40 + i, 60);
    t.ridge = cam.Backproject(40 + i, 60, 1.0);
    t.width = 0.01;
    t.height = 0.003;
    w[0].triplets.push_back(t);
  }
  Frame nan = f;
  nan.depth.setTo(std::numeric_limits<float>::quiet_NaN());
  EXPECT_TRUE(ComputeGraspCandidates(nan, SurfaceMaps{}, w, GraspOptions{}).empty());
  GraspOptions bad;
  bad.window_px = 0;
  EXPECT_THROW(ComputeGraspCandidates(f, SurfaceMaps{}, w, bad), Error);
}

}  // namespace
}  // namespace cb::perception
