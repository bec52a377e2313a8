// Friction-limited grasps (docs/simulation.md "Grasps with friction"): the hold force measured
// against the cloth's weight, slipping under a weak grip, slipping instead of tearing in a pull
// against a pinned edge, and the Outcome of an action that lost its grasp.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "cell/error.h"
#include "sim/actions.h"
#include "sim/cloth_world.h"
#include "sim/crumple.h"

namespace cb::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Lifts hand 0 (already holding) straight up by `height` at `speed`; false when unhealthy.
bool Lift(ClothWorld* w, double height, double speed) {
  const int steps = static_cast<int>(std::ceil(height / (speed * w->options().time_step)));
  for (int s = 0; s < steps; ++s) {
    w->MoveGrasped(Eigen::Vector3d(0, 0, height / steps));
    if (!w->Step().ok) return false;
  }
  return true;
}

double MaxHeight(const ClothWorld& w) {
  double z = -kInf;
  for (const auto& p : w.NodePositions()) z = std::max(z, static_cast<double>(p.z()));
  return z;
}

TEST(GripSlipTest, OffByDefault) {
  ClothMaterial m;
  m.nodes_x = 10;
  m.nodes_y = 8;
  ClothWorld w(m);
  EXPECT_EQ(w.GripLimit(0), kInf);
  EXPECT_EQ(w.GripLimit(1), kInf);
  ClothWorldOptions o;
  o.grip_normal_force = 10;
  o.grip_friction = 0.5;
  ClothWorld f(m, o);
  EXPECT_DOUBLE_EQ(f.GripLimit(0), 10.0);  // 2 pads x 0.5 x 10 N
  o.grip_normal_force = -1;
  EXPECT_THROW(ClothWorld(m, o), Error);
  o.grip_normal_force = 10;
  o.grip_friction = 0;
  EXPECT_THROW(ClothWorld(m, o), Error);
  EXPECT_THROW(w.SetGripLimit(2, 1.0), Error);
  EXPECT_THROW(w.SetGripLimit(0, 0.0), Error);
  EXPECT_THROW(w.SetGripLimit(0, std::nan("")), Error);
}

// Held by one corner and hanging free at rest, the hold carries the whole cloth: the measured
// force is its weight M g, straight down (momentum balance of the cloth).
class CornerHang : public ::testing::TestWithParam<double> {};

TEST_P(CornerHang, HoldForceIsTheWeightAndARealisticGripHolds) {
  ClothMaterial m;
  ClothWorldOptions o;
  o.grip_normal_force = GetParam();  // 4 N: the pinch of docs/simulation.md; 10 N: a firmer one
  ClothWorld w(m, o, 0.0);
  ASSERT_TRUE(w.Step(24).ok);
  const int held = w.Grasp(Eigen::Vector2d(-m.size_x / 2, -m.size_y / 2), 0.015);
  ASSERT_GE(held, 3);
  ASSERT_TRUE(Lift(&w, 0.8, 0.3)) << w.Health().reason;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  const int n = 240;
  ASSERT_TRUE(w.Step(120).ok);
  for (int s = 0; s < n; ++s) {
    ASSERT_TRUE(w.Step().ok);
    mean += w.HoldForce(0) / n;
  }
  const double weight = m.mass * o.gravity;
  std::printf("hold force over 1 s: (%.4f, %.4f, %.4f) N, weight %.4f N, %d nodes held\n",
              mean.x(), mean.y(), mean.z(), weight, held);
  EXPECT_NEAR(mean.z(), -weight, 0.03 * weight);
  EXPECT_LT(mean.head<2>().norm(), 0.03 * weight);
  EXPECT_EQ(w.SlippedNodes(0), 0);
  EXPECT_FALSE(w.GraspLost(0));
  EXPECT_EQ(static_cast<int>(w.HeldNodes(0).size()), held);
  for (const auto& p : w.NodePositions()) EXPECT_GT(p.z(), 0.01f);  // hangs free
}
INSTANTIATE_TEST_SUITE_P(GripSlipTest, CornerHang, ::testing::Values(10.0, 4.0));

// A grip weaker than the cloth's weight cannot hold it (whatever the share of each node): the
// nodes slip, the grasp is lost and the cloth falls back onto the table.
TEST(GripSlipTest, AGripWeakerThanTheWeightSlips) {
  ClothMaterial m;
  ClothWorldOptions o;
  ClothWorld w(m, o, 0.0);
  ASSERT_TRUE(w.Step(24).ok);
  w.SetGripLimit(0, 0.5 * m.mass * o.gravity);
  const int held = w.Grasp(Eigen::Vector2d(-m.size_x / 2, -m.size_y / 2), 0.015);
  ASSERT_GE(held, 3);
  ASSERT_TRUE(Lift(&w, 0.8, 0.3)) << w.Health().reason;
  EXPECT_TRUE(w.GraspLost(0));
  EXPECT_EQ(w.SlippedNodes(0), held);
  EXPECT_FALSE(w.Holding());
  ASSERT_TRUE(w.Step(480).ok) << w.Health().reason;
  EXPECT_LT(MaxHeight(w), 0.05);  // fell back onto the table
}

// The far edge pinned rigidly, the near corner pulled away in the table plane: a rigid grip
// stretches a link past the health limit, a friction-limited grip slips first.
struct PullResult {
  ClothHealth health;
  int slipped = 0;
  bool lost = false;
  double max_force = 0;
};

PullResult PullAgainstPinnedEdge(double grip_limit) {
  ClothMaterial m;
  ClothWorld w(m, {}, 0.0);
  EXPECT_TRUE(w.Step(24).ok);
  std::vector<int> far;  // the last two rows (y = +0.2 m)
  for (int j = m.nodes_y - 2; j < m.nodes_y; ++j)
    for (int i = 0; i < m.nodes_x; ++i) far.push_back(j * m.nodes_x + i);
  w.HoldNodes(1, far);
  w.SetGripLimit(1, 1e9);  // finite, so that forces are measured; never reached
  if (std::isfinite(grip_limit)) w.SetGripLimit(0, grip_limit);
  const int held = w.Grasp(Eigen::Vector2d(0, -m.size_y / 2), 0.015);
  EXPECT_GE(held, 3);
  w.HoldNodes(1, far);  // Grasp released every hand
  w.SetGripLimit(1, 1e9);
  PullResult r;
  const double speed = 0.2, dist = 0.5;
  const int steps = static_cast<int>(dist / (speed * w.options().time_step));
  for (int s = 0; s < steps && r.health.ok; ++s) {
    const std::vector<Eigen::Vector3f> p = w.NodePositions();
    std::vector<Eigen::Vector3f> still, pulled;
    for (int k : w.HeldNodes(1)) still.push_back(p[k]);
    for (int k : w.HeldNodes(0)) pulled.push_back(p[k] + Eigen::Vector3f(0, -dist / steps, 0));
    w.MoveHeldNodesTo(1, still);
    w.MoveHeldNodesTo(0, pulled);
    r.health = w.Step();
    r.max_force = std::max(r.max_force, w.HoldForce(0).norm());
  }
  r.slipped = w.SlippedNodes(0);
  r.lost = w.GraspLost(0);
  std::printf("pull, grip limit %g N: %s; %d slipped, lost %d, max hold force %.3f N\n", grip_limit,
              r.health.ok ? "healthy" : r.health.reason.c_str(), r.slipped, r.lost, r.max_force);
  return r;
}

TEST(GripSlipTest, PullAgainstAPinnedEdgeSlipsInsteadOfTearing) {
  // rigid (a huge limit, so that forces are measured): the reported failure
  const PullResult rigid = PullAgainstPinnedEdge(1e9);
  EXPECT_FALSE(rigid.health.ok);
  EXPECT_NE(rigid.health.reason.find("stretched"), std::string::npos) << rigid.health.reason;
  EXPECT_EQ(rigid.slipped, 0);
  // the documented grip (2 pads x 0.5 x 4 N = 4 N) and a weaker one: the cloth slips out, the
  // cloth stays healthy, the pull stays below the force at which the rigid hold tore a link
  for (const double limit : {1.0, 4.0}) {
    const PullResult grip = PullAgainstPinnedEdge(limit);
    EXPECT_TRUE(grip.health.ok) << limit << " N: " << grip.health.reason;
    EXPECT_TRUE(grip.lost) << limit << " N";
    EXPECT_GE(grip.slipped, 3);
    EXPECT_LT(grip.max_force, limit);
    EXPECT_LT(grip.max_force, 0.7 * rigid.max_force);
  }
}

// Actions report a lost grasp in their Outcome (status ok: the physics, not a failure).
TEST(GripSlipTest, GraspLiftDropOutcomeSaysTheGraspWasLost) {
  ClothMaterial m;
  GraspLiftDropAction a;
  a.grasp_point = Eigen::Vector3d(-m.size_x / 2 + 0.01, -m.size_y / 2 + 0.01, 0);
  a.grasp_radius = 0.015;
  a.lift_height = 0.5;
  a.sideways = Eigen::Vector2d(0.1, 0);
  a.speed = 0.5;
  ActionOptions ao;
  ao.settle.max_time = 0.5;
  for (const double normal : {0.0, 4.0, 0.1}) {
    ClothWorldOptions o;
    o.grip_normal_force = normal;
    ClothWorld w(m, o, 0.0);
    ASSERT_TRUE(w.Step(24).ok);
    const Outcome out = ExecuteGraspLiftDrop(&w, a, ao);
    std::printf("grip %.1f N: status %s, slipped %d, lost %d\n", normal, ToString(out.status),
                out.slipped_nodes, out.grasp_lost);
    EXPECT_TRUE(out.ok()) << out.reason;
    EXPECT_EQ(out.grasp_lost, normal == 0.1) << normal;  // 0.1 N: below the weight
    if (normal != 0.1) {
      EXPECT_EQ(out.slipped_nodes, 0);
    } else {
      EXPECT_GT(out.slipped_nodes, 0);
    }
  }
}

// Crumpling stands for a person, not the gripper: its grasps are rigid whatever the world's grip
// option, so a crumpled state is the same bit for bit with friction-limited grips on or off.
TEST(GripSlipTest, CrumpledStatesDoNotDependOnTheGripOption) {
  ClothMaterial m;
  m.nodes_x = 27;
  m.nodes_y = 23;
  CrumpleOptions co;
  co.seed = 7;
  co.drops = 2;
  ClothWorld rigid(m, {}, 0.0);
  ClothWorldOptions o;
  o.grip_normal_force = 0.01;  // would lose every grasp
  ClothWorld weak(m, o, 0.0);
  ASSERT_TRUE(Crumple(&rigid, co).ok);
  ASSERT_TRUE(Crumple(&weak, co).ok);
  EXPECT_EQ(weak.GripLimit(0), 2 * 0.5 * 0.01);  // restored afterwards
  const ClothState a = rigid.State(), b = weak.State();
  ASSERT_EQ(a.positions.size(), b.positions.size());
  for (size_t k = 0; k < a.positions.size(); ++k) {
    ASSERT_EQ(a.positions[k], b.positions[k]) << "node " << k;
    ASSERT_EQ(a.velocities[k], b.velocities[k]) << "node " << k;
  }
  EXPECT_GT(MaxHeight(rigid), 0.01);  // it did crumple (layers on layers)
}

}  // namespace
}  // namespace cb::sim
