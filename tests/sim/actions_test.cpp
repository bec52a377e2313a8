#include "sim/actions.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cb::sim {
namespace {

Eigen::Vector3f Centroid(const std::vector<Eigen::Vector3f>& p) {
  Eigen::Vector3f c = Eigen::Vector3f::Zero();
  for (const auto& x : p) c += x;
  return c / static_cast<float>(p.size());
}

// A flat cloth at rest on the table (dropped from 0, settled).
std::unique_ptr<ClothWorld> RestingCloth() {
  auto w = std::make_unique<ClothWorld>(ClothMaterial{}, ClothWorldOptions{}, 0.0);
  w->Step(24);
  return w;
}

TEST(ActionsTest, PullDragsTheBorderInThePlane) {
  auto w = RestingCloth();
  const ClothMaterial& m = w->material();
  const int corner = m.nodes_x - 1;  // node (53, 0): the (+x, -y) corner
  const Eigen::Vector3f before = w->NodePositions()[corner];
  PullAction pull;
  pull.grasp_point = Eigen::Vector3d(m.size_x / 2, -m.size_y / 2, 0);
  pull.displacement = Eigen::Vector2d(0.1, 0.05);
  pull.speed = 0.2;
  pull.grasp_radius = 0.01;
  const Outcome out = ExecutePull(w.get(), pull);
  ASSERT_TRUE(out.ok()) << out.reason;
  EXPECT_TRUE(out.settle.settled);
  EXPECT_LT(out.settle.max_speed, 0.005);
  // pull time = |d| / speed, then settling
  EXPECT_NEAR(out.action_time - out.settle.time, std::hypot(0.1, 0.05) / 0.2, 1.0 / 240);
  const Eigen::Vector3f after = w->NodePositions()[corner];
  // The grasped corner moved with the gripper, less the cloth's snap-back after release
  // (position-based links stretch near the gripper against table friction; measured 2.5 cm
  // at 10 iterations, docs/simulation.md): it ends between 60 % and 100 % of the way.
  const Eigen::Vector2f moved = (after - before).head<2>();
  const Eigen::Vector2f target(0.1f, 0.05f);
  EXPECT_GT(moved.dot(target) / target.squaredNorm(), 0.6f);
  EXPECT_LT(moved.dot(target) / target.squaredNorm(), 1.02f);
  EXPECT_LT(std::abs(moved.x() * target.y() - moved.y() * target.x()) / target.norm(), 0.01f);
  // the far border was dragged along too (tension reached it)
  EXPECT_GT(w->NodePositions()[0].x() - (-0.25f), 0.005f);
  // in the table plane: the cloth stays on the table, no lifting
  for (const auto& p : w->NodePositions()) EXPECT_LT(p.z(), 0.05);
}

TEST(ActionsTest, PullWithNoClothUnderTheGripperIsRefused) {
  auto w = RestingCloth();
  const auto before = w->NodePositions();
  PullAction pull;
  pull.grasp_point = Eigen::Vector3d(0.5, 0.5, 0);  // table, no cloth
  pull.displacement = Eigen::Vector2d(0.1, 0);
  const Outcome out = ExecuteAction(w.get(), pull);
  EXPECT_EQ(out.status, OutcomeStatus::kRefused);
  EXPECT_EQ(out.reason, "pull: no cloth within grasp_radius of the grasp point");
  EXPECT_EQ(w->NodePositions(), before);
}

TEST(ActionsTest, InvalidActionIsRefused) {
  auto w = RestingCloth();
  PullAction pull;
  pull.speed = 0;
  const Outcome out = ExecuteAction(w.get(), pull);
  EXPECT_EQ(out.status, OutcomeStatus::kRefused);
  EXPECT_EQ(out.reason, "pull: speed must be positive");
}

TEST(ActionsTest, GraspLiftDropMovesAndFoldsTheCloth) {
  auto w = RestingCloth();
  GraspLiftDropAction a;
  a.grasp_point = Eigen::Vector3d(-0.2, 0.0, 0);
  a.lift_height = 0.15;
  a.sideways = Eigen::Vector2d(0.2, 0.0);  // carry the left border over the cloth: a fold
  a.speed = 0.5;
  const Eigen::Vector3f c0 = Centroid(w->NodePositions());
  const Outcome out = ExecuteGraspLiftDrop(w.get(), a);
  ASSERT_TRUE(out.ok()) << out.reason;
  EXPECT_TRUE(out.settle.settled);
  const auto p = w->NodePositions();
  const Eigen::Vector3f c1 = Centroid(p);
  EXPECT_GT(c1.x() - c0.x(), 0.02);  // the cloth was carried towards +x
  // folded: some nodes lie on another layer, clearly above the table contact height
  int raised = 0;
  for (const auto& x : p) raised += x.z() > 0.004f;
  EXPECT_GT(raised, 50);
  EXPECT_GT(out.action_time, (0.15 + 0.2) / 0.5);
}

TEST(ActionsTest, SettleReportsRestWithinItsCap) {
  auto w = RestingCloth();
  const Outcome out = ExecuteAction(w.get(), SettleAction{1.0});
  ASSERT_TRUE(out.ok());
  EXPECT_TRUE(out.settle.settled);
  EXPECT_LE(out.settle.time, 0.1 + 1e-9);  // one 0.1 s window: already at rest
  // a cloth dropped from 0.3 m cannot be at rest within 0.05 s: the cap ends it, unsettled
  ClothWorld falling(ClothMaterial{}, {}, 0.3);
  const Outcome cut = ExecuteAction(&falling, SettleAction{0.05});
  ASSERT_TRUE(cut.ok());
  EXPECT_FALSE(cut.settle.settled);
  EXPECT_NEAR(cut.settle.time, 0.05, 1.0 / 240);
}

TEST(ActionsTest, PullOffTheTableFails) {
  auto w = RestingCloth();
  PullAction pull;
  pull.grasp_point = Eigen::Vector3d(0.25, 0.0, 0);
  pull.displacement = Eigen::Vector2d(1.5, 0);  // table edge is at x = 0.8
  pull.speed = 1.0;
  const Outcome out = ExecutePull(w.get(), pull);
  EXPECT_EQ(out.status, OutcomeStatus::kFailed);
  EXPECT_EQ(out.reason.rfind("cloth left the table", 0), 0u) << out.reason;
  // the world refuses to go on from a failed state
  EXPECT_FALSE(w->Step().ok);
}

}  // namespace
}  // namespace cb::sim
