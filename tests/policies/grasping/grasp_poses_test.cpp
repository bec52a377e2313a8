// Grasp poses from candidates (policies/grasping/grasp_poses.h) against hand-derived cases, and
// the strategy alternation (policies/grasping/strategy.h).

#include "policies/grasping/grasp_poses.h"

#include <gtest/gtest.h>

#include <cmath>

#include "cell/error.h"
#include "policies/grasping/strategy.h"

namespace cb::policies {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The default overhead camera: 1 m above the table centre, image right = world +x, image up =
// world +y, so camera x = world x, camera y = world -y, camera z = world -z.
perception::GraspCandidate CandidateAtWorld(const CameraModel& cam, const Eigen::Vector3d& p_w,
                                            const Eigen::Vector3d& n_w, double rotation,
                                            double height, double width) {
  perception::GraspCandidate c;
  c.position = cam.world_T_camera.inverse() * p_w;
  c.normal = cam.world_T_camera.linear().transpose() * n_w.normalized();
  c.gripper_rotation = rotation;
  c.height = height;
  c.width = width;
  return c;
}

TEST(GraspPoses, CameraAxesAsDocumented) {
  const CameraModel cam = CameraModel::DefaultOverhead();
  const Eigen::Matrix3d r = cam.world_T_camera.linear();
  EXPECT_TRUE(r.col(0).isApprox(Eigen::Vector3d::UnitX(), 1e-12));
  EXPECT_TRUE(r.col(1).isApprox(-Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_TRUE(r.col(2).isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));
}

// Normal +z at (0.1, 0.05, 0.02), rotation 30 deg, a 1 cm high, 3 cm wide fold (fits between
// 5 cm fingers): tool0 z = (0, 0, -1); x = (cos 30, sin 30, 0) (the angle is counter-clockwise
// from world +x seen from above: e1 = camera x = world x, e2 = n x e1 = world +y);
// y = z x x = (sin 30, -cos 30, 0). Before: 10 cm above the point. After: 1 cm below it
// (the wrinkle's base), at z = 0.01.
TEST(GraspPoses, NormalUpHandDerived) {
  const CameraModel cam = CameraModel::DefaultOverhead();
  const double a = kPi / 6;
  const auto c = CandidateAtWorld(cam, {0.1, 0.05, 0.02}, {0, 0, 1}, a, 0.01, 0.03);
  const GraspPoses g = ComputeGraspPoses(c, cam);
  EXPECT_FALSE(g.normal_replaced);
  EXPECT_NEAR((g.point - Eigen::Vector3d(0.1, 0.05, 0.02)).norm(), 0, 1e-12);
  const Eigen::Vector3d x(std::cos(a), std::sin(a), 0), y(std::sin(a), -std::cos(a), 0),
      z(0, 0, -1);
  for (const auto* pose : {&g.before, &g.after}) {
    EXPECT_NEAR((pose->linear().col(0) - x).norm(), 0, 1e-12);
    EXPECT_NEAR((pose->linear().col(1) - y).norm(), 0, 1e-12);
    EXPECT_NEAR((pose->linear().col(2) - z).norm(), 0, 1e-12);
    EXPECT_NEAR(pose->linear().determinant(), 1.0, 1e-12);
  }
  EXPECT_NEAR((g.before.translation() - Eigen::Vector3d(0.1, 0.05, 0.12)).norm(), 0, 1e-12);
  EXPECT_NEAR((g.after.translation() - Eigen::Vector3d(0.1, 0.05, 0.01)).norm(), 0, 1e-12);
  EXPECT_NEAR(g.depth, 0.01, 1e-12);
}

// Rotating the candidate by d about the normal rotates both poses by d about world z.
TEST(GraspPoses, RotationAboutTheNormal) {
  const CameraModel cam = CameraModel::DefaultOverhead();
  const auto c0 = CandidateAtWorld(cam, {0, 0, 0.03}, {0, 0, 1}, 0.0, 0.01, 0.02);
  const GraspPoses g0 = ComputeGraspPoses(c0, cam);
  EXPECT_NEAR((g0.closing - Eigen::Vector3d::UnitX()).norm(), 0, 1e-12);
  for (double d : {-1.2, -0.4, 0.3, kPi / 2}) {
    auto c = c0;
    c.gripper_rotation = d;
    const GraspPoses g = ComputeGraspPoses(c, cam);
    const Eigen::Matrix3d expect =
        Eigen::AngleAxisd(d, Eigen::Vector3d::UnitZ()).toRotationMatrix() * g0.before.linear();
    EXPECT_NEAR((g.before.linear() - expect).norm(), 0, 1e-12) << d;
    EXPECT_NEAR((g.after.linear() - expect).norm(), 0, 1e-12) << d;
    EXPECT_NEAR((g.before.translation() - g0.before.translation()).norm(), 0, 1e-12);
  }
}

// A normal tilted 30 deg about world y: the poses lie on the line through the point along the
// normal, the tool's z axis is -normal and its x axis stays perpendicular to it.
TEST(GraspPoses, TiltedNormal) {
  const CameraModel cam = CameraModel::DefaultOverhead();
  const double t = kPi / 6;
  const Eigen::Vector3d n(std::sin(t), 0, std::cos(t));
  const Eigen::Vector3d p(-0.2, 0.1, 0.05);
  const auto c = CandidateAtWorld(cam, p, n, 0.0, 0.02, 0.04);
  const GraspPoses g = ComputeGraspPoses(c, cam);
  EXPECT_FALSE(g.normal_replaced);
  EXPECT_NEAR((g.before.translation() - (p + 0.10 * n)).norm(), 0, 1e-12);
  EXPECT_NEAR((g.after.translation() - (p - 0.02 * n)).norm(), 0, 1e-12);
  EXPECT_NEAR((g.before.linear().col(2) + n).norm(), 0, 1e-12);
  EXPECT_NEAR(g.before.linear().col(0).dot(n), 0, 1e-12);
  // Rotation 0 = camera x projected on the tangent plane: (cos t, 0, -sin t) in the world.
  EXPECT_NEAR((g.closing - Eigen::Vector3d(std::cos(t), 0, -std::sin(t))).norm(), 0, 1e-12);
}

// A fold wider than the opening: the fingertips meet the triangle's flanks at +-2.5 cm, i.e.
// h * opening / w below the ridge: 4 cm high, 10 cm wide -> 2 cm.
TEST(GraspPoses, WideFoldStopsOnTheFlanks) {
  const CameraModel cam = CameraModel::DefaultOverhead();
  const auto c = CandidateAtWorld(cam, {0, 0, 0.05}, {0, 0, 1}, 0.0, 0.04, 0.10);
  const GraspPoses g = ComputeGraspPoses(c, cam);
  EXPECT_NEAR(g.depth, 0.02, 1e-12);
  EXPECT_NEAR(g.after.translation().z(), 0.03, 1e-12);
}

// Never below the table: a 2 cm high fold whose ridge is 1 cm above the table stops the tips at
// min_tool_height; a vanishing triplet height still descends min_depth.
TEST(GraspPoses, ClampsAtTableAndMinimumDepth) {
  const CameraModel cam = CameraModel::DefaultOverhead();
  const GraspPoses low =
      ComputeGraspPoses(CandidateAtWorld(cam, {0, 0, 0.01}, {0, 0, 1}, 0, 0.02, 0.02), cam);
  EXPECT_NEAR(low.after.translation().z(), GraspPoseOptions{}.min_tool_height, 1e-12);
  EXPECT_NEAR(low.depth, 0.01 - GraspPoseOptions{}.min_tool_height, 1e-12);
  const GraspPoses flat =
      ComputeGraspPoses(CandidateAtWorld(cam, {0, 0, 0.04}, {0, 0, 1}, 0, 0.0, 0.02), cam);
  EXPECT_NEAR(flat.depth, GraspPoseOptions{}.min_depth, 1e-12);
  EXPECT_NEAR(flat.after.translation().z(), 0.04 - GraspPoseOptions{}.min_depth, 1e-12);
}

// A gripper tilted 30 deg about world y: its outer tip corner at x = opening / 2 + thickness =
// 3.3 cm lies 3.3 sin 30 = 1.65 cm below tool0, so tool0 stops 1.65 cm + min_tool_height above
// the table, on the line along the normal; a ridge only 1 cm high cannot be reached at all.
TEST(GraspPoses, TiltedGripperKeepsItsTipsAboveTheTable) {
  const CameraModel cam = CameraModel::DefaultOverhead();
  const double t = kPi / 6;
  const Eigen::Vector3d n(std::sin(t), 0, std::cos(t));
  const GraspPoseOptions o;
  const double drop = (0.5 * o.opening + o.finger_thickness) * std::sin(t);
  const GraspPoses g =
      ComputeGraspPoses(CandidateAtWorld(cam, {0.1, 0, 0.02}, n, 0.0, 0.02, 0.02), cam);
  EXPECT_TRUE(g.fits);
  EXPECT_NEAR(g.after.translation().z(), o.min_tool_height + drop, 1e-12);
  EXPECT_NEAR(g.lowest_tip, o.min_tool_height, 1e-12);
  EXPECT_NEAR(g.depth, (0.02 - o.min_tool_height - drop) / std::cos(t), 1e-12);
  EXPECT_NEAR((g.after.translation() - (Eigen::Vector3d(0.1, 0, 0.02) - g.depth * n)).norm(), 0,
              1e-12);
  const GraspPoses low =
      ComputeGraspPoses(CandidateAtWorld(cam, {0.1, 0, 0.01}, n, 0.0, 0.02, 0.02), cam);
  EXPECT_FALSE(low.fits);
  // upright, the same low ridge fits (corners in the tip plane)
  EXPECT_TRUE(
      ComputeGraspPoses(CandidateAtWorld(cam, {0.1, 0, 0.01}, {0, 0, 1}, 0, 0.02, 0.02), cam).fits);
}

// A normal tilted beyond 60 deg (a depth-edge artefact) is replaced by +z.
TEST(GraspPoses, SteepNormalReplaced) {
  const CameraModel cam = CameraModel::DefaultOverhead();
  const double t = 70 * kPi / 180;
  const auto c = CandidateAtWorld(cam, {0, 0, 0.05}, {std::sin(t), 0, std::cos(t)}, 0, 0.01, 0.02);
  const GraspPoses g = ComputeGraspPoses(c, cam);
  EXPECT_TRUE(g.normal_replaced);
  EXPECT_NEAR((g.before.translation() - Eigen::Vector3d(0, 0, 0.15)).norm(), 0, 1e-12);
}

TEST(GraspPoses, RejectsNonFiniteCandidateAndBadOptions) {
  const CameraModel cam = CameraModel::DefaultOverhead();
  auto c = CandidateAtWorld(cam, {0, 0, 0.05}, {0, 0, 1}, 0, 0.01, 0.02);
  c.position.x() = std::nan("");
  EXPECT_THROW(ComputeGraspPoses(c, cam), Error);
  GraspPoseOptions o;
  o.approach_distance = -1;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "grasp poses: approach_distance must be in (0, 1) m");
}

TEST(GraspStrategy, AlternatesStartingWithFlatness) {
  EXPECT_EQ(StrategyForAttempt(0), GraspStrategy::kFlatnessPriority);
  EXPECT_EQ(StrategyForAttempt(1), GraspStrategy::kHeightPriority);
  EXPECT_EQ(StrategyForAttempt(2), GraspStrategy::kFlatnessPriority);
  EXPECT_EQ(StrategyForAttempt(3), GraspStrategy::kHeightPriority);
  EXPECT_EQ(StrategyForAttempt(0, GraspStrategy::kHeightPriority), GraspStrategy::kHeightPriority);
  EXPECT_EQ(StrategyForAttempt(1, GraspStrategy::kHeightPriority),
            GraspStrategy::kFlatnessPriority);
  EXPECT_STREQ(GraspStrategyName(GraspStrategy::kHeightPriority), "height");
  EXPECT_EQ(GraspStrategyFromName("flatness"), GraspStrategy::kFlatnessPriority);
  EXPECT_THROW(GraspStrategyFromName("random"), Error);
}

TEST(GraspStrategy, RankOrder) {
  std::vector<perception::GraspCandidate> c(4);
  // height ranks 2, 0, -1, 1; flatness ranks 0, 1, 2, -1
  const int hr[4] = {2, 0, -1, 1}, fr[4] = {0, 1, 2, -1};
  for (int i = 0; i < 4; ++i) {
    c[i].height_rank = hr[i];
    c[i].flatness_rank = fr[i];
  }
  EXPECT_EQ(CandidatesInRankOrder(c, GraspStrategy::kHeightPriority),
            (std::vector<int>{1, 3, 0, 2}));
  EXPECT_EQ(CandidatesInRankOrder(c, GraspStrategy::kFlatnessPriority),
            (std::vector<int>{0, 1, 2, 3}));
  EXPECT_TRUE(CandidatesInRankOrder({}, GraspStrategy::kHeightPriority).empty());
}

}  // namespace
}  // namespace cb::policies
