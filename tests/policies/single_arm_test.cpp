#include "policies/flattening/single_arm.h"

#include <gtest/gtest.h>

#include <cmath>

#include "policies/flattening/table_geometry.h"

namespace cb::policies {
namespace {

// A flat 0.5 x 0.4 m cloth 5 mm above the table under the default camera, as a Frame.
Frame FlatClothFrame() {
  Frame f;
  f.camera = CameraModel::DefaultOverhead();
  f.depth = cv::Mat(f.camera.height, f.camera.width, CV_32F, cv::Scalar(1.0f));
  f.mask = cv::Mat::zeros(f.depth.size(), CV_8U);
  for (int v = 0; v < f.depth.rows; ++v)
    for (int u = 0; u < f.depth.cols; ++u) {
      const auto p = PixelOnPlane(f.camera, Eigen::Vector2d(u, v), 0.005);
      if (std::abs(p->x()) <= 0.25 && std::abs(p->y()) <= 0.2) {
        f.mask.at<uint8_t>(v, u) = 255;
        f.depth.at<float>(v, u) = 0.995f;
      }
    }
  return f;
}

// A wrinkle along world x through world (x0, y0), as pixels under the default camera.
perception::Wrinkle WrinkleAlongX(const CameraModel& cam, double x0, double y0, double half,
                                  double score) {
  perception::Wrinkle w;
  const Eigen::Isometry3d c_T_w = cam.world_T_camera.inverse();
  for (int i = 0; i <= 10; ++i) {
    const Eigen::Vector3d p(x0 - half + 2 * half * i / 10.0, y0, 0.01);
    w.polyline_px.push_back(cam.Project(c_T_w * p));
  }
  w.end_a_px = w.polyline_px.front();
  w.end_b_px = w.polyline_px.back();
  w.score = score;
  return w;
}

TEST(SingleArmTest, PullsAtTheNearestBorderAlongTheBisectorAwayFromTheWrinkle) {
  const Frame f = FlatClothFrame();
  // A wrinkle along x at y = +0.12: the bisector runs along y; the nearer border is y = +0.2.
  const auto w = WrinkleAlongX(f.camera, 0.05, 0.12, 0.06, 8.0);
  SingleArmOptions opt;
  const SingleArmDecision d = DecideSingleArmPull(f, {w}, opt);
  ASSERT_TRUE(d.pull.has_value()) << d.why_none;
  const PullAction& p = *d.pull;
  // Grasp at the border (y = 0.2 less the inset), x at the wrinkle's centre.
  EXPECT_NEAR(p.grasp_point.x(), 0.05, 0.003);
  EXPECT_NEAR(p.grasp_point.y(), 0.2 - opt.border_inset, 0.004);
  // Pull along +y (away from the wrinkle), length metres_per_score x score.
  EXPECT_NEAR(p.displacement.normalized().y(), 1.0, 1e-3);
  EXPECT_NEAR(p.displacement.norm(), opt.metres_per_score * 8.0, 1e-9);
}

// Thesis 3.6 flattens the top wrinkle of the method's ranking (Eq. 4.6 volume; Alg. 1: the
// largest cluster), which the parse lists first; the score only sets the pull's length.
TEST(SingleArmTest, TheMethodsLargestWrinkleWinsNotTheHighestScore) {
  const Frame f = FlatClothFrame();
  const auto largest = WrinkleAlongX(f.camera, 0.0, -0.10, 0.05, 5.0);
  const auto higher_score = WrinkleAlongX(f.camera, 0.0, 0.12, 0.05, 9.0);
  const SingleArmDecision d = DecideSingleArmPull(f, {largest, higher_score}, {});
  ASSERT_TRUE(d.pull.has_value());
  EXPECT_EQ(d.wrinkle_index, 0);
  EXPECT_LT(d.pull->displacement.y(), 0);  // nearer border of the y = -0.1 wrinkle is y = -0.2
  EXPECT_NEAR(d.pull->displacement.norm(), 5.0 * SingleArmOptions{}.metres_per_score, 1e-9);
}

// The baseline's wrinkle is a chord between two extreme pixels, tilted against the cluster's
// principal axis; the policy uses the PCA axis and centre the baseline reports (3.6).
TEST(SingleArmTest, ABaselineWrinklePullsAcrossItsPrincipalAxisNotItsChord) {
  const Frame f = FlatClothFrame();
  perception::Wrinkle w = WrinkleAlongX(f.camera, 0.0, 0.10, 0.05, 6.0);
  const Eigen::Vector2d centre = 0.5 * (w.end_a_px + w.end_b_px);
  w.centre_px = centre;
  w.direction_px = Eigen::Vector2d(1, 0);  // the image x axis = world x for this camera
  w.pixel_count = 400;                     // the cluster's pixels, over which the PCA was taken
  // a chord tilted 15 deg about the centre
  const double half = 0.5 * (w.end_b_px - w.end_a_px).norm(), a = 15.0 * M_PI / 180.0;
  w.end_a_px = centre - half * Eigen::Vector2d(std::cos(a), std::sin(a));
  w.end_b_px = centre + half * Eigen::Vector2d(std::cos(a), std::sin(a));
  w.polyline_px = {w.end_a_px, w.end_b_px};
  const auto d = DecideSingleArmPull(f, {w}, {});
  ASSERT_TRUE(d.pull.has_value()) << d.why_none;
  // across the principal axis (x): along y, not tilted by the chord's 15 deg
  EXPECT_NEAR(std::abs(d.pull->displacement.normalized().y()), 1.0, 1e-6);
  EXPECT_NEAR(d.centre_px.x(), centre.x(), 1e-9);
  EXPECT_NEAR(d.centre_px.y(), centre.y(), 1e-9);
}

TEST(SingleArmTest, PullLengthIsClipped) {
  const Frame f = FlatClothFrame();
  SingleArmOptions opt;
  opt.max_pull = 0.05;
  const auto d = DecideSingleArmPull(f, {WrinkleAlongX(f.camera, 0, 0.1, 0.05, 100.0)}, opt);
  ASSERT_TRUE(d.pull.has_value());
  EXPECT_NEAR(d.pull->displacement.norm(), 0.05, 1e-12);
}

TEST(SingleArmTest, NoWrinkleOrNoClothGivesNoAction) {
  Frame f = FlatClothFrame();
  EXPECT_FALSE(DecideSingleArmPull(f, {}, {}).pull.has_value());
  EXPECT_EQ(DecideSingleArmPull(f, {}, {}).why_none, "no wrinkle");
  const auto w = WrinkleAlongX(f.camera, 0, 0, 0.05, 6.0);
  f.mask.setTo(0);
  const auto d = DecideSingleArmPull(f, {w}, {});
  EXPECT_FALSE(d.pull.has_value());
  EXPECT_EQ(d.why_none, "no cloth in the mask");
}

TEST(SingleArmTest, ClusteringStyleWrinkleWithOnlyEndPointsWorks) {
  const Frame f = FlatClothFrame();
  perception::Wrinkle w = WrinkleAlongX(f.camera, -0.1, 0.0, 0.05, 6.0);
  w.polyline_px.clear();  // the baseline may give only end points
  const auto d = DecideSingleArmPull(f, {w}, {});
  ASSERT_TRUE(d.pull.has_value()) << d.why_none;
  // Centre at y = 0 on a 0.4 m wide cloth: both borders are 0.2 m away; either is right, and
  // the pull is along +-y.
  EXPECT_NEAR(std::abs(d.pull->displacement.normalized().y()), 1.0, 1e-3);
}

}  // namespace
}  // namespace cb::policies
