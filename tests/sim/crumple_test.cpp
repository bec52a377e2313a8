#include "sim/crumple.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

namespace cb::sim {
namespace {

namespace fs = std::filesystem;

const fs::path kDir = fs::path(CB_SOURCE_DIR) / "scenes" / "flatten8";

TEST(CrumpleTest, SameSeedSameResult) {
  const Snapshot a = MakeCrumpled(ClothMaterial{}, 42, 1);
  const Snapshot b = MakeCrumpled(ClothMaterial{}, 42, 1);
  EXPECT_EQ(a.state.positions, b.state.positions);
  const Snapshot c = MakeCrumpled(ClothMaterial{}, 43, 1);
  EXPECT_NE(a.state.positions, c.state.positions);
}

// kReachFraction lifts by a drawn fraction of the grasped nodes' reach in the flat layout. On
// the flat 0.5 x 0.4 m cloth (centred at the origin) the reach of a node at r is the distance
// to the farthest corner: the largest of |corner - r| over the four corners.
TEST(CrumpleTest, ReachFractionLiftsByTheHangingLength) {
  const ClothMaterial m;
  ClothWorld world(m, {}, 0.0);
  CrumpleOptions o;
  o.seed = 5;
  o.drops = 1;
  o.hang_min = o.hang_max = 0.5;  // a fixed fraction: the lift is half the reach exactly
  const std::vector<Eigen::Vector3f> p = world.NodePositions();
  // the same first draw as Crumple: the grasp node
  std::mt19937_64 rng(o.seed);
  const size_t node = static_cast<size_t>(rng() % p.size());
  const std::vector<int> held = world.NodesUnder(p[node].head<2>().cast<double>(), o.grasp_radius);
  ASSERT_FALSE(held.empty());
  double reach = 0;
  for (int h : held)
    for (double cx : {-m.size_x / 2, m.size_x / 2})
      for (double cy : {-m.size_y / 2, m.size_y / 2})
        reach = std::max(reach, std::hypot(cx - p[h].x(), cy - p[h].y()));
  const CrumpleResult r = Crumple(&world, o);
  ASSERT_TRUE(r.ok) << r.reason;
  ASSERT_EQ(r.drops.size(), 1u);
  EXPECT_NEAR(r.drops[0].lift_height, 0.5 * reach, 1e-5);
  EXPECT_GT(reach, 0.5 * std::hypot(m.size_x, m.size_y) - 1e-6);  // at least half the diagonal
}

// Lift heights stay inside the drawn range of fractions of the reach, never above the
// cloth's diagonal (the longest possible reach).
TEST(CrumpleTest, ReachFractionLiftsStayWithinTheRange) {
  const ClothMaterial m;
  ClothWorld world(m, {}, 0.0);
  CrumpleOptions o;
  o.seed = 11;
  o.drops = 2;
  const CrumpleResult r = Crumple(&world, o);
  ASSERT_TRUE(r.ok) << r.reason;
  const double diagonal = std::hypot(m.size_x, m.size_y);
  for (const auto& d : r.drops) {
    EXPECT_GE(d.lift_height, o.hang_min * 0.5 * diagonal - 1e-6);
    EXPECT_LE(d.lift_height, o.hang_max * diagonal + 1e-6);
  }
}

TEST(CrumpleTest, NodesUnderAreTheNodesAGraspHolds) {
  ClothWorld world(ClothMaterial{}, {}, 0.0);
  const Eigen::Vector2d xy(0.03, -0.02);
  const std::vector<int> under = world.NodesUnder(xy, 0.015);
  ASSERT_FALSE(under.empty());
  EXPECT_TRUE(world.NodesUnder(Eigen::Vector2d(2.0, 2.0), 0.015).empty());
  EXPECT_EQ(world.Grasp(xy, 0.015), static_cast<int>(under.size()));
  EXPECT_EQ(world.HeldNodes(0), under);
}

TEST(CrumpleTest, BadHangRangeIsRefused) {
  CrumpleOptions o;
  o.hang_min = 0.9;
  o.hang_max = 0.5;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("hang_min"), std::string::npos);
}

// CrumpleUntil drops again while the test says "not crumpled", continuing the random stream:
// its first drops are Crumple's, bit for bit.
TEST(CrumpleTest, CrumpleUntilDropsAgainWhileNotCrumpled) {
  CrumpleOptions o;
  o.seed = 3;
  o.drops = 1;
  ClothWorld once(ClothMaterial{}, {}, 0.0);
  ASSERT_TRUE(Crumple(&once, o).ok);
  ClothWorld until(ClothMaterial{}, {}, 0.0);
  int asked = 0;
  const CrumpleResult r = CrumpleUntil(&until, o, [&](const ClothWorld&) { return ++asked > 1; }, 5);
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_EQ(r.drops.size(), 2u);  // the planned one, then one more: asked twice
  EXPECT_EQ(asked, 2);
  ClothWorld never(ClothMaterial{}, {}, 0.0);
  EXPECT_EQ(CrumpleUntil(&never, o, [](const ClothWorld&) { return false; }, 3).drops.size(), 3u);
  ClothWorld satisfied(ClothMaterial{}, {}, 0.0);
  ASSERT_TRUE(CrumpleUntil(&satisfied, o, [](const ClothWorld&) { return true; }, 5).ok);
  EXPECT_EQ(satisfied.NodePositions(), once.NodePositions());  // bit for bit
}

// The committed states lie on the table, in the default camera's view (about 1.15 x 0.87 m),
// crumpled (not flat) but spread out (not a ball).
TEST(CrumpleTest, CommittedStatesAreCrumpledOnTheTableInView) {
  for (const auto& e : Flatten8Plan()) {
    const Snapshot s = LoadSnapshot((kDir / e.file).string());
    Eigen::Vector3f lo = s.state.positions[0], hi = lo;
    int raised = 0;
    for (const auto& p : s.state.positions) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
      raised += p.z() > 0.004f;  // on top of another layer
    }
    SCOPED_TRACE(e.file);
    EXPECT_GT(lo.x(), -1.15f / 2);
    EXPECT_LT(hi.x(), 1.15f / 2);
    EXPECT_GT(lo.y(), -0.87f / 2);
    EXPECT_LT(hi.y(), 0.87f / 2);
    EXPECT_GT(lo.z(), -0.001f);                        // on the table
    EXPECT_LT(hi.z(), 0.10f);                          // not a tall ball
    EXPECT_GT(raised, 100);                            // folds: layers on layers
    EXPECT_GT((hi - lo).head<2>().minCoeff(), 0.12f);  // spread, not a ball
  }
}

}  // namespace
}  // namespace cb::sim
