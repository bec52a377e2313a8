#include "policies/dual_arm/wrinkle_geometry.h"

#include "policies/dual_arm/dual_arm_policy.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cb::policies {
namespace {

// A flat cloth 5 mm above the table (depth 0.995 m under the default camera) whose mask is the
// pixel rectangle u in [100, 540], v in [140, 400]:
//
//        u=100                 u=540
//   v=140 +---------------------+
//         |                     |      wrinkle: (200, 240) -> (440, 240), 100 px below the top
//         |   =============     |      edge and 160 px above the bottom edge
//         |                     |
//   v=400 +---------------------+
Frame RectangleFrame() {
  Frame f;
  f.camera = CameraModel::DefaultOverhead();
  f.depth = cv::Mat(f.camera.height, f.camera.width, CV_32F, cv::Scalar(1.0f));
  f.mask = cv::Mat::zeros(f.depth.size(), CV_8U);
  for (int v = 140; v <= 400; ++v)
    for (int u = 100; u <= 540; ++u) {
      f.mask.at<uint8_t>(v, u) = 255;
      f.depth.at<float>(v, u) = 0.995f;
    }
  return f;
}

perception::Wrinkle StraightWrinkle(Eigen::Vector2d a, Eigen::Vector2d b, double volume,
                                    double distance) {
  perception::Wrinkle w;
  for (int i = 0; i <= 10; ++i) w.polyline_px.push_back(a + (b - a) * (i / 10.0));
  w.end_a_px = a;
  w.end_b_px = b;
  w.volume = volume;
  w.flattening_distance = distance;
  return w;
}

TEST(WrinkleGeometry, LargestByVolume) {
  std::vector<perception::Wrinkle> ws = {StraightWrinkle({0, 0}, {1, 0}, 1e-6, 0.01),
                                         StraightWrinkle({0, 0}, {1, 0}, 3e-6, 0.01),
                                         StraightWrinkle({0, 0}, {1, 0}, 3e-6, 0.02)};
  for (auto& w : ws) w.flattening_distance = 0.01;
  EXPECT_EQ(WrinkleByVolumeRank(ws, 0.005), 1);  // ties keep the first
  EXPECT_EQ(WrinkleByVolumeRank(ws, 0.005, 1), 2);
  EXPECT_EQ(WrinkleByVolumeRank(ws, 0.005, 2), 0);
  EXPECT_EQ(WrinkleByVolumeRank(ws, 0.005, 3), 1);  // wraps around
  ws[1].flattening_distance = 0.004;                // not worth flattening: skipped
  EXPECT_EQ(WrinkleByVolumeRank(ws, 0.005), 2);
  EXPECT_EQ(WrinkleByVolumeRank(ws, 0.02), -1);
  EXPECT_EQ(WrinkleByVolumeRank({}, 0.005), -1);
}

TEST(WrinkleGeometry, AxisDoesNotDependOnPolylineOrder) {
  const auto w1 = StraightWrinkle({440, 240}, {200, 240}, 1, 1);
  const WrinkleAxis a = ComputeWrinkleAxis(w1);
  EXPECT_NEAR(a.axis_px.x(), 1.0, 1e-12);
  EXPECT_NEAR(a.axis_px.y(), 0.0, 1e-12);
  EXPECT_NEAR(a.centre_px.x(), 320, 1e-9);
  EXPECT_NEAR(a.half_centre_px[0].x(), 260, 1e-9);
  EXPECT_NEAR(a.half_centre_px[1].x(), 380, 1e-9);
  EXPECT_NEAR(a.half_centre_px[0].y(), 240, 1e-9);
}

// Hand-derived: the perpendiculars through the halves' centres (u = 260, 380) run along v; the
// top edge (100 px away) is nearer than the bottom (160 px), so both grasps are on the top row
// v = 140, at its outer edge v = 139.5 (a pixel covers [v - 0.5, v + 0.5) and the march steps
// 0.5 px), the bisector's at u = 320; the contour there is horizontal, so the inward normal is
// +v (image down = world -y) and the pull is -v (world +y).
TEST(WrinkleGeometry, StraightWrinkleOnRectangle) {
  const Frame f = RectangleFrame();
  const std::vector<perception::Wrinkle> ws = {StraightWrinkle({200, 240}, {440, 240}, 1, 0.02)};
  const GraspGeometry g = ComputeGraspGeometry(f, ws, 0);
  ASSERT_TRUE(g.ok) << g.why;
  EXPECT_NEAR(g.pull_dir_px.x(), 0.0, 1e-12);
  EXPECT_NEAR(g.pull_dir_px.y(), -1.0, 1e-12);
  EXPECT_NEAR(g.dual[0].px.x(), 260, 1e-9);
  EXPECT_NEAR(g.dual[0].px.y(), 139.5, 1e-9);
  EXPECT_NEAR(g.dual[1].px.x(), 380, 1e-9);
  EXPECT_NEAR(g.dual[1].px.y(), 139.5, 1e-9);
  EXPECT_NEAR(g.single.px.x(), 320, 1e-9);
  EXPECT_NEAR(g.single.px.y(), 139.5, 1e-9);
  for (const auto& h : {g.dual[0], g.dual[1], g.single}) {
    EXPECT_NEAR(h.inward_normal_px.x(), 0.0, 1e-9);
    EXPECT_NEAR(h.inward_normal_px.y(), 1.0, 1e-9);
  }

  // into the world: the surface at 0.995 m depth is z = 0.005 m
  const auto p = ToWorld(f, g.dual[0], g.pull_dir_px, 0.02);
  ASSERT_TRUE(p.has_value());
  const double s = 0.995 / f.camera.fx;
  EXPECT_NEAR(p->grasp_point.x(), (260 - f.camera.cx) * s, 1e-9);
  EXPECT_NEAR(p->grasp_point.y(), -(139.5 - f.camera.cy) * s, 1e-9);
  EXPECT_NEAR(p->grasp_point.z(), 0.005, 1e-6);
  EXPECT_NEAR(p->grasp_dir.x(), 0.0, 1e-9);
  EXPECT_NEAR(p->grasp_dir.y(), -1.0, 1e-9);
  EXPECT_NEAR(p->pull_dir.y(), 1.0, 1e-9);
  EXPECT_DOUBLE_EQ(p->distance, 0.02);
}

// Near the bottom edge the other side is chosen: wrinkle at v = 370 (30 px from the bottom);
// the last inside point is v = 400 (400.5 already belongs to pixel 401).
TEST(WrinkleGeometry, NearerSideIsChosen) {
  const Frame f = RectangleFrame();
  const GraspGeometry g =
      ComputeGraspGeometry(f, {StraightWrinkle({200, 370}, {440, 370}, 1, 0.02)}, 0);
  ASSERT_TRUE(g.ok) << g.why;
  EXPECT_NEAR(g.pull_dir_px.y(), 1.0, 1e-12);
  EXPECT_NEAR(g.dual[0].px.y(), 400, 1e-9);
  EXPECT_NEAR(g.dual[0].inward_normal_px.y(), -1.0, 1e-9);
}

// A vertical wrinkle (u = 300, v 200..300): the perpendicular is along u; the left edge
// (u = 100, 200 px away) is nearer than the right (240 px), reached at its outer edge u = 99.5;
// the halves' centres are at v = 225 and 275; the contour is vertical: inward normal +u.
TEST(WrinkleGeometry, VerticalWrinkle) {
  const Frame f = RectangleFrame();
  const GraspGeometry g =
      ComputeGraspGeometry(f, {StraightWrinkle({300, 300}, {300, 200}, 1, 0.02)}, 0);
  ASSERT_TRUE(g.ok) << g.why;
  EXPECT_NEAR(g.pull_dir_px.x(), -1.0, 1e-12);
  EXPECT_NEAR(g.dual[0].px.x(), 99.5, 1e-9);
  EXPECT_NEAR(g.dual[0].px.y(), 225, 1e-9);
  EXPECT_NEAR(g.dual[1].px.y(), 275, 1e-9);
  EXPECT_NEAR(g.dual[0].inward_normal_px.x(), 1.0, 1e-9);
}

TEST(WrinkleGeometry, EmptyMaskAndBadIndexGiveReasons) {
  Frame f = RectangleFrame();
  const std::vector<perception::Wrinkle> ws = {StraightWrinkle({200, 240}, {440, 240}, 1, 0.02)};
  EXPECT_EQ(ComputeGraspGeometry(f, ws, 3).why, "no wrinkle");
  f.mask.setTo(0);
  const GraspGeometry g = ComputeGraspGeometry(f, ws, 0);
  EXPECT_FALSE(g.ok);
  EXPECT_EQ(g.why, "no cloth in the mask");
}

TEST(ArmChoice, LeftForPullsTowardsMinusX) {
  EXPECT_EQ(ArmForPullDirection({-1, 0}), 0);
  EXPECT_EQ(ArmForPullDirection({-0.1, 0.99}), 0);
  EXPECT_EQ(ArmForPullDirection({1, 0}), 1);
  EXPECT_EQ(ArmForPullDirection({0, 1}), 1);  // "otherwise, right arm"
  EXPECT_EQ(ArmForPullDirection({0.2, -0.9}), 1);
}

TEST(Halting, EveryDistanceBelowHalfACentimetre) {
  EXPECT_TRUE(IsFlat({}));
  EXPECT_TRUE(IsFlat({StraightWrinkle({0, 0}, {1, 0}, 1, 0.004),
                      StraightWrinkle({0, 0}, {1, 0}, 9, 0.0049)}));
  EXPECT_FALSE(IsFlat({StraightWrinkle({0, 0}, {1, 0}, 1, 0.004),
                       StraightWrinkle({0, 0}, {1, 0}, 1e-9, 0.005)}));
  EXPECT_FALSE(IsFlat({StraightWrinkle({0, 0}, {1, 0}, 1, std::nan(""))}));
  EXPECT_TRUE(IsFlat({StraightWrinkle({0, 0}, {1, 0}, 1, 0.009)}, 0.01));
}

// NaN distances are "not flat" (IsFlat) yet no wrinkle is worth flattening: the policy halts
// with the reason instead of choosing none (it indexed wrinkle -1 before).
TEST(Halting, NanDistancesHaltWithAReason) {
  const DualArmDecision d =
      DecideDualArm(Frame{}, {StraightWrinkle({0, 0}, {1, 0}, 1, std::nan(""))},
                    robot::RobotModel{}, RobotState{});
  EXPECT_EQ(d.kind, "halt");
  EXPECT_EQ(d.halt, "no_wrinkle");
  EXPECT_NE(d.why.find("finite"), std::string::npos) << d.why;
}

}  // namespace
}  // namespace cb::policies
