#include "benchmarks/dual_arm/states.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cb::bench {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(DualArmStates, EightAnglesFromMinus45To45) {
  const auto a = Benchmark8Angles();
  ASSERT_EQ(a.size(), 8u);
  EXPECT_NEAR(a.front(), -kPi / 4, 1e-12);
  EXPECT_NEAR(a.back(), kPi / 4, 1e-12);
  for (size_t k = 1; k < a.size(); ++k) EXPECT_NEAR(a[k] - a[k - 1], kPi / 2 / 7, 1e-12);
}

// A strip of nodes 1 mm apart across the line (at 30 deg): laid over the bump, consecutive nodes
// stay 1 mm apart in 3D (arc length preserved; chords of a 1 mm step differ from arcs by < 1e-6
// m), the ridge is at the full height, and nodes beyond the bump move inwards by the excess.
TEST(DualArmStates, BumpPreservesArcLength) {
  SingleWrinkleOptions o;
  const double angle = 30.0 * kPi / 180.0;
  const Eigen::Vector2d n(-std::sin(angle), std::cos(angle));
  std::vector<Eigen::Vector3f> flat;
  for (int k = -150; k <= 150; ++k) {
    const Eigen::Vector2d p = 0.001 * k * n;
    flat.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.0015f);
  }
  const auto laid = LayOverBump(flat, angle, o);
  double max_z = 0;
  for (size_t k = 1; k < laid.size(); ++k) {
    EXPECT_NEAR((laid[k] - laid[k - 1]).cast<double>().norm(), 0.001, 2e-6) << k;
    max_z = std::max(max_z, static_cast<double>(laid[k].z()));
  }
  EXPECT_NEAR(max_z - 0.0015, o.height, 1e-5);
  // the outermost node: |s| = 0.15 m beyond the bump -> 0.15 - excess from the line
  const double s_out = (laid.back().head<2>().cast<double>()).dot(n);
  EXPECT_LT(s_out, 0.15 - 0.005);  // a 2.5 cm x 8 cm bump takes up more than 5 mm
  EXPECT_NEAR(laid.back().z(), 0.0015f, 1e-7);
}

TEST(DualArmStates, PerturbationIsSeededAndRigid) {
  sim::ClothState s;
  s.positions = {{0, 0, 0.001f}, {0.1f, 0, 0.001f}, {0, 0.2f, 0.002f}};
  s.velocities.assign(3, Eigen::Vector3f(1, 2, 3));
  sim::ClothState a = s, b = s;
  Perturbation pa, pb;
  pa.seed = pb.seed = RepeatSeed(3, 2);
  EXPECT_EQ(pa.seed, 3002u);
  PerturbState(&a, &pa);
  PerturbState(&b, &pb);
  EXPECT_EQ(a.positions, b.positions);  // same seed, same state bit for bit
  EXPECT_LE(std::abs(pa.rotation), pa.max_rotation);
  EXPECT_LE(pa.shift.cwiseAbs().maxCoeff(), pa.max_shift);
  EXPECT_NE(pa.rotation, 0.0);
  // rigid: distances kept, heights kept, velocities zero
  EXPECT_NEAR((a.positions[1] - a.positions[0]).norm(), 0.1f, 1e-6);
  EXPECT_NEAR((a.positions[2] - a.positions[0]).norm(), (s.positions[2] - s.positions[0]).norm(),
              1e-6);
  EXPECT_EQ(a.positions[2].z(), 0.002f);
  for (const auto& v : a.velocities) EXPECT_EQ(v.norm(), 0.0f);
  Perturbation pc;
  pc.seed = RepeatSeed(3, 3);
  sim::ClothState c = s;
  PerturbState(&c, &pc);
  EXPECT_NE(c.positions, a.positions);
}

}  // namespace
}  // namespace cb::bench
