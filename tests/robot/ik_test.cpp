// SolveIk: FK round trips over random in-limit configurations, gripper-down targets over the
// cloth area from home, unreachable targets answered with a reason, determinism.

#include "robot/ik.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace cb::robot {
namespace {

constexpr double kPi = 3.14159265358979323846;

ArmJoints RandomIn(const ArmModel& arm, std::mt19937_64* rng) {
  ArmJoints q;
  for (int i = 0; i < 6; ++i)
    q[i] = std::uniform_real_distribution<double>(arm.limits[i].lower, arm.limits[i].upper)(*rng);
  return q;
}

/// Gripper pointing straight down (tool0 z = world -z), closing direction at `yaw` in the table.
Eigen::Isometry3d Down(double x, double y, double z, double yaw) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(Eigen::Vector3d(x, y, z));
  t.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  t.rotate(Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitY()));
  return t;
}

void ExpectSolves(const RobotModel& m, int arm, const Eigen::Isometry3d& target,
                  const IkResult& r) {
  ASSERT_TRUE(r.ok) << r.why;
  const Eigen::Isometry3d t = m.ForwardKinematics(arm, r.q);
  EXPECT_LT((t.translation() - target.translation()).norm(), 1e-4);
  EXPECT_LT(Eigen::AngleAxisd(t.linear() * target.linear().transpose()).angle(), 1e-3);
  std::string why;
  EXPECT_TRUE(m.WithinLimits(arm, r.q, &why)) << why;
}

TEST(Ik, RandomReachableTargetsFromHome) {
  const RobotModel m = RobotModel::LoadDefault();
  std::mt19937_64 rng(11);
  int ok = 0, n = 0;
  for (int arm = 0; arm < 2; ++arm) {
    for (int k = 0; k < 150; ++k, ++n) {
      const Eigen::Isometry3d target = m.ForwardKinematics(arm, RandomIn(m.arm(arm), &rng));
      const IkResult r = SolveIk(m, arm, target, m.arm(arm).home);
      if (!r.ok) continue;
      ++ok;
      ExpectSolves(m, arm, target, r);
    }
  }
  // benchmarks/speed/robot measures the rate on 1000 targets (docs/robot.md)
  EXPECT_GE(ok, 0.95 * n) << ok << " of " << n;
}

TEST(Ik, GripperDownOverTheClothAreaFromHome) {
  const RobotModel m = RobotModel::LoadDefault();
  for (int arm = 0; arm < 2; ++arm) {
    for (double x = -0.35; x <= 0.351; x += 0.175) {
      for (double y = -0.3; y <= 0.301; y += 0.15) {
        for (double z : {0.0, 0.25}) {
          for (double yaw : {0.0, kPi / 2, -2.5}) {
            const Eigen::Isometry3d target = Down(x, y, z, yaw);
            SCOPED_TRACE(testing::Message() << "arm " << arm << " at " << x << ", " << y << ", "
                                            << z << " yaw " << yaw);
            ExpectSolves(m, arm, target, SolveIk(m, arm, target, m.arm(arm).home));
          }
        }
      }
    }
  }
}

TEST(Ik, SeedAtASolutionStaysThere) {
  const RobotModel m = RobotModel::LoadDefault();
  const ArmJoints q = {0.2, 0.5, -0.3, 0.4, 1.2, -0.5};
  const IkResult r = SolveIk(m, 1, m.ForwardKinematics(1, q), q);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.iterations, 0);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(r.q[i], q[i]);
  // a slightly moved target: the solution stays near the seed (no branch change)
  Eigen::Isometry3d t = m.ForwardKinematics(1, q);
  t.translation().z() += 0.01;
  const IkResult near = SolveIk(m, 1, t, q);
  ASSERT_TRUE(near.ok);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(near.q[i], q[i], 0.1);
}

TEST(Ik, UnreachableTargetsGiveReasons) {
  const RobotModel m = RobotModel::LoadDefault();
  // 3 m away: beyond any reach
  IkResult r = SolveIk(m, 0, Down(2.5, 1.5, 0.5, 0), m.arm(0).home);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.why.rfind("unreachable: target", 0), 0u) << r.why;
  // inside the reach bound but not reachable with the gripper pointing straight up under the
  // table's far edge
  Eigen::Isometry3d up = Eigen::Isometry3d::Identity();
  up.translation() = Eigen::Vector3d(0.7, 0.55, -0.3);
  r = SolveIk(m, 0, up, m.arm(0).home);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.why.rfind("unreachable: IK did not converge", 0), 0u) << r.why;
  Eigen::Isometry3d nan = Eigen::Isometry3d::Identity();
  nan.translation().x() = NAN;
  r = SolveIk(m, 0, nan, m.arm(0).home);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.why, "unreachable: target pose is not finite");
  std::string why;
  EXPECT_FALSE(Reachable(m, 0, Down(2.5, 1.5, 0.5, 0), m.arm(0).home, &why));
  EXPECT_FALSE(why.empty());
  EXPECT_TRUE(Reachable(m, 0, Down(0, 0, 0.1, 0), m.arm(0).home));
  IkOptions bad;
  bad.max_iterations = 0;
  r = SolveIk(m, 0, Down(0, 0, 0.1, 0), m.arm(0).home, bad);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.why, "invalid options: max_iterations must be >= 1");
}

TEST(Ik, Deterministic) {
  const RobotModel m = RobotModel::LoadDefault();
  const Eigen::Isometry3d t = Down(0.1, -0.2, 0.05, 0.7);
  const IkResult a = SolveIk(m, 0, t, m.arm(0).home), b = SolveIk(m, 0, t, m.arm(0).home);
  ASSERT_TRUE(a.ok);
  EXPECT_EQ(a.q, b.q);
  EXPECT_EQ(a.iterations, b.iterations);
}

}  // namespace
}  // namespace cb::robot
