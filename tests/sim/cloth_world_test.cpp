#include "sim/cloth_world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "cell/error.h"

namespace cb::sim {
namespace {

float MinZ(const std::vector<Eigen::Vector3f>& p) {
  float z = 1e9f;
  for (const auto& x : p) z = std::min(z, x.z());
  return z;
}

// A flat cloth dropped from 5 cm rests (every node slower than 5 mm/s) within
// 2 s of simulated time and stays there; no node is ever more than 1 mm inside the table.
TEST(ClothWorldTest, FlatDropComesToRestAndStays) {
  ClothMaterial m;
  ClothWorld w(m, {}, 0.05);
  const float contact = static_cast<float>(m.thickness / 2);
  float min_z = 1e9f;
  double rest_time = -1;
  std::vector<Eigen::Vector3f> before = w.NodePositions();
  // check every 0.1 s window (24 steps) for 3 s
  for (int window = 0; window < 30; ++window) {
    for (int s = 0; s < 24; ++s) {
      ASSERT_TRUE(w.Step().ok);
      min_z = std::min(min_z, MinZ(w.NodePositions()));
    }
    const std::vector<Eigen::Vector3f> now = w.NodePositions();
    double max_speed = 0;
    for (size_t k = 0; k < now.size(); ++k)
      max_speed = std::max(max_speed, (now[k] - before[k]).norm() / 0.1);
    before = now;
    if (max_speed < 0.005 && rest_time < 0) rest_time = w.Time();
    if (rest_time > 0) {
      EXPECT_LT(max_speed, 0.005) << "moved again at t = " << w.Time();
    }
  }
  ASSERT_GT(rest_time, 0);
  EXPECT_LE(rest_time, 2.0);
  // "inside the table" = below the table top z = 0 (the cloth's mid-plane rests at +contact)
  EXPECT_GT(min_z, -0.001f);
  EXPECT_NEAR(MinZ(w.NodePositions()), contact, 0.001);
  // flat cloth stays flat and in place: every node within 1 mm of the contact height
  for (const auto& p : w.NodePositions()) EXPECT_NEAR(p.z(), contact, 0.001);
}

// Held by one corner, the cloth stretches under its own weight by < 10 % on
// average (over structural links).
TEST(ClothWorldTest, CornerHangStretchIsSmall) {
  ClothMaterial m;
  ClothWorld w(m, {}, 0.0);
  ASSERT_TRUE(w.Step(24).ok);
  // lift one corner at 0.3 m/s to 0.8 m (the hanging diagonal is 0.64 m), hold for 1 s
  ASSERT_GT(w.Grasp(Eigen::Vector2d(-m.size_x / 2, -m.size_y / 2), 0.004), 0);
  const int lift_steps = static_cast<int>(0.8 / 0.3 * 240);
  for (int s = 0; s < lift_steps; ++s) {
    w.MoveGrasped(Eigen::Vector3d(0, 0, 0.8 / lift_steps));
    ASSERT_TRUE(w.Step().ok) << w.Health().reason;
  }
  ASSERT_TRUE(w.Step(240).ok);
  const auto p = w.NodePositions();
  const double stretch = MeanStretch(m, p);
  EXPECT_LT(stretch, 0.10);
  EXPECT_GT(stretch, 0.0);  // it does hang (a rigid "cloth" would read 0)
  // the grasped corner followed the gripper exactly
  EXPECT_NEAR(p[0].x(), -m.size_x / 2, 1e-5);
  EXPECT_NEAR(p[0].z(), 0.8 + m.thickness / 2, 5e-4);
  // and the whole cloth hangs free below it
  for (const auto& x : p) EXPECT_GT(x.z(), 0.01f);
  EXPECT_LT(p.back().z(), 0.3);
}

TEST(ClothWorldTest, MeanStretchOfAnalyticGrid) {
  ClothMaterial m;
  m.nodes_x = 3;
  m.nodes_y = 3;
  std::vector<Eigen::Vector3f> p;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i)
      p.emplace_back(1.1f * i * m.SpacingX(), j * m.SpacingY(), 0.f);  // x links 10 % longer
  // 6 x-links at +10 %, 6 y-links at 0
  EXPECT_NEAR(MeanStretch(m, p), 0.05, 1e-6);
}

TEST(ClothWorldTest, LayerPenetrationCountsFoldedLayers) {
  ClothMaterial m;
  m.nodes_x = 10;
  m.nodes_y = 2;
  std::vector<Eigen::Vector3f> p(20);
  // the cloth folded in half along x: column i and column 9 - i lie 1 mm apart
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 10; ++i) {
      const int col = i < 5 ? i : 9 - i;
      p[j * 10 + i] = Eigen::Vector3f(col * 0.01f, j * 0.01f, i < 5 ? 0.f : 0.001f);
    }
  // pairs (i, 9 - i) with grid distance > 3: i = 0..2 (distance 9, 7, 5) -> 6 nodes per row
  EXPECT_NEAR(LayerPenetration(m, p, 0.003), 12.0 / 20, 1e-9);
  EXPECT_EQ(LayerPenetration(m, p, 0.0005), 0.0);
}

TEST(ClothWorldTest, InvalidInputsThrow) {
  ClothMaterial m;
  m.nodes_x = 1;
  EXPECT_THROW(ClothWorld w(m), Error);
  ClothWorldOptions o;
  o.time_step = 0;
  EXPECT_THROW(ClothWorld w(ClothMaterial{}, o), Error);
  ClothWorld w(ClothMaterial{});
  ClothState s;
  try {
    w.SetState(s);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "cloth state has 0 positions and 0 velocities; the material has 2430 nodes");
  }
}

TEST(ClothWorldTest, ExplodingSimulationIsDetected) {
  ClothWorldOptions o;
  o.time_step = 0.02;  // 50 Hz with a node thrown at 100 m/s
  ClothWorld w(ClothMaterial{}, o, 0.05);
  ClothState s = w.State();
  s.velocities[100] = Eigen::Vector3f(0, 0, 100);
  w.SetState(s);
  const ClothHealth h = w.Health();
  EXPECT_FALSE(h.ok);
  EXPECT_EQ(h.reason.rfind("exploding velocity", 0), 0u) << h.reason;
  EXPECT_FALSE(w.Step().ok);  // not stepped any further, no crash
}

TEST(ClothWorldTest, NanIsDetected) {
  ClothWorld w(ClothMaterial{});
  ClothState s = w.State();
  s.positions[7].x() = std::nanf("");
  w.SetState(s);
  EXPECT_EQ(w.Health().reason, "nan position or velocity at node 7");
}

TEST(ClothWorldTest, TornClothIsDetected) {
  ClothWorld w(ClothMaterial{});
  ClothState s = w.State();
  s.positions[0] += Eigen::Vector3f(-0.2f, 0, 0);  // link 0 now ~22 x its rest length
  w.SetState(s);
  EXPECT_EQ(w.Health().reason.rfind("exploding energy", 0), 0u) << w.Health().reason;
}

TEST(ClothWorldTest, DeterministicAcrossWorlds) {
  ClothWorld a(ClothMaterial{}, {}, 0.05), b(ClothMaterial{}, {}, 0.05);
  a.Grasp({0.1, 0.1}, 0.02);
  b.Grasp({0.1, 0.1}, 0.02);
  for (int s = 0; s < 60; ++s) {
    a.MoveGrasped({0, 0, 0.002});
    b.MoveGrasped({0, 0, 0.002});
    a.Step();
    b.Step();
  }
  const auto pa = a.NodePositions(), pb = b.NodePositions();
  EXPECT_EQ(0, std::memcmp(pa.data(), pb.data(), pa.size() * sizeof(pa[0])));
}

}  // namespace
}  // namespace cb::sim
