// InCollision: homes and ordinary gripper-down poses are free; arms driven into each other,
// grippers under the table and fingertips below the allowed height collide, with the parts
// named.

#include "robot/collision.h"

#include <gtest/gtest.h>

#include <cmath>

#include "robot/ik.h"

namespace cb::robot {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Isometry3d Down(double x, double y, double z, double yaw = 0) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(Eigen::Vector3d(x, y, z));
  t.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  t.rotate(Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitY()));
  return t;
}

class Collision : public testing::Test {
 protected:
  ArmJoints Solve(int arm, const Eigen::Isometry3d& t) {
    const IkResult r = SolveIk(m_, arm, t, m_.arm(arm).home);
    EXPECT_TRUE(r.ok) << r.why;
    return r.q;
  }
  RobotModel m_ = RobotModel::LoadDefault();
};

TEST_F(Collision, HomesAreFree) {
  std::string why;
  EXPECT_FALSE(InCollision(m_, {m_.arm(0).home, m_.arm(1).home}, {}, &why)) << why;
}

TEST_F(Collision, GripperDownOverTheClothIsFree) {
  // each arm over the whole cloth area, touching the table (tool0 at z = 0) or 10 cm up, the
  // other at home
  for (int arm = 0; arm < 2; ++arm) {
    for (double x = -0.35; x <= 0.351; x += 0.175) {
      for (double y = -0.3; y <= 0.301; y += 0.15) {
        for (double z : {0.0, 0.1}) {
          std::vector<ArmJoints> q = {m_.arm(0).home, m_.arm(1).home};
          q[arm] = Solve(arm, Down(x, y, z, 0.3));
          std::string why;
          EXPECT_FALSE(InCollision(m_, q, {}, &why))
              << "arm " << arm << " at " << x << ", " << y << ", " << z << ": " << why;
        }
      }
    }
  }
}

TEST_F(Collision, ArmsDrivenIntoEachOtherCollide) {
  const std::vector<ArmJoints> q = {Solve(0, Down(0.0, 0.0, 0.1)), Solve(1, Down(0.02, 0.0, 0.1))};
  std::string why;
  EXPECT_TRUE(InCollision(m_, q, {}, &why));
  EXPECT_EQ(why.rfind("left ", 0), 0u) << why;
  EXPECT_NE(why.find(" vs right "), std::string::npos) << why;
}

TEST_F(Collision, KeepOutBoxesAreKeptOutOf) {
  // the left gripper down at (0.1, 0.1), 10 cm over the table; a box around that spot
  const std::vector<ArmJoints> q = {Solve(0, Down(0.1, 0.1, 0.1)), m_.arm(1).home};
  CollisionOptions o;
  std::string why;
  ASSERT_FALSE(InCollision(m_, q, o, &why)) << why;
  o.keep_out.push_back({"fixture", {0.05, 0.05, 0.08}, {0.15, 0.15, 0.3}});
  EXPECT_TRUE(InCollision(m_, q, o, &why));
  EXPECT_NE(why.find("in the keep-out box 'fixture'"), std::string::npos) << why;
  EXPECT_EQ(why.rfind("left ", 0), 0u) << why;
  // the same box moved 25 cm aside is free
  o.keep_out[0] = {"fixture", {0.35, 0.35, 0.08}, {0.45, 0.45, 0.3}};
  EXPECT_FALSE(InCollision(m_, q, o, &why)) << why;
  // an empty box is refused as bad input
  o.keep_out[0] = {"flat", {0, 0, 0}, {1, 1, 0}};
  EXPECT_TRUE(InCollision(m_, q, o, &why));
  EXPECT_NE(why.find("invalid collision options"), std::string::npos) << why;
}

TEST(CapsuleDistance, AnalyticCases) {
  auto cap = [](Eigen::Vector3d a, Eigen::Vector3d b, double r) {
    Capsule c;
    c.a = a;
    c.b = b;
    c.radius = r;
    return c;
  };
  using V = Eigen::Vector3d;
  // crossing segments 1 m apart in z:    x-axis segment and, above it, a y-axis segment
  EXPECT_NEAR(CapsuleDistance(cap(V(-1, 0, 0), V(1, 0, 0), 0.1), cap(V(0, -1, 1), V(0, 1, 1), 0.2)),
              0.7, 1e-12);
  // parallel, overlapping in extent, 0.5 apart
  EXPECT_NEAR(
      CapsuleDistance(cap(V(0, 0, 0), V(2, 0, 0), 0.1), cap(V(1, 0.5, 0), V(3, 0.5, 0), 0.1)), 0.3,
      1e-12);
  // collinear, end to end with a 0.4 gap:   a----b  <0.4>  a----b
  EXPECT_NEAR(
      CapsuleDistance(cap(V(0, 0, 0), V(1, 0, 0), 0.05), cap(V(1.4, 0, 0), V(2, 0, 0), 0.05)), 0.3,
      1e-12);
  // closest point at an end of one and the middle of the other (a T)
  EXPECT_NEAR(CapsuleDistance(cap(V(0, 0, 0), V(0, 0, 1), 0), cap(V(-1, 0.3, 2), V(1, 0.3, 2), 0)),
              std::hypot(0.3, 1.0), 1e-12);
  // points (spheres) overlapping: negative
  EXPECT_NEAR(
      CapsuleDistance(cap(V(0, 0, 0), V(0, 0, 0), 0.3), cap(V(0.5, 0, 0), V(0.5, 0, 0), 0.3)), -0.1,
      1e-12);
}

VisualShape Cylinder(double r, double length, const Eigen::Vector3d& centre,
                     const Eigen::Vector3d& axis) {
  VisualShape s;
  s.type = VisualShape::Type::kCylinder;
  s.size = {r, r, length};
  s.pose = Eigen::Isometry3d::Identity();
  s.pose.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
  s.pose.translation() = centre;
  return s;
}

// Two B-axis housings (r 6.5 cm, 14 cm long) on one axis: their bounding capsules reach
// 6.5 + 7 cm from each centre and overlap up to 27 cm apart, the cylinders only touch at 14 cm.
TEST(BoxesWithin, CoaxialWristHousingsByTheirEndFaces) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  const auto a = Cylinder(0.065, 0.14, {0, 0, 0.3}, x);
  for (double gap : {0.004, 0.006, 0.09}) {
    const auto b = Cylinder(0.065, 0.14, {0.14 + gap, 0, 0.3}, x);
    EXPECT_EQ(BoxesWithin(a, b, 0.005), gap < 0.005) << gap;
  }
}

// Boxes by the separating axes: a cube turned 45 deg about z beside an upright one.
TEST(BoxesWithin, TurnedCubeBesideAnUprightOne) {
  VisualShape a;
  a.type = VisualShape::Type::kBox;
  a.size = {0.1, 0.1, 0.1};
  VisualShape b = a;
  const double reach = 0.05 * std::sqrt(2.0);  // the turned cube's corner along x
  b.pose.rotate(Eigen::AngleAxisd(kPi / 4, Eigen::Vector3d::UnitZ()));
  for (double gap : {0.003, 0.008, 0.05}) {
    b.pose.translation() = Eigen::Vector3d(0.05 + reach + gap, 0.01, 0);
    // growing the turned cube by 2.5 mm per side moves its corner 3.5 mm out: gaps of 5 mm
    // and just above still count, 8 mm does not
    EXPECT_EQ(BoxesWithin(a, b, 0.005), gap < 0.005) << gap;
  }
}

TEST_F(Collision, ClearanceCountsAsContact) {
  // the arms apart by a margin m between their nearest capsules: free with clearance < m,
  // colliding with clearance > m
  const std::vector<ArmJoints> q = {Solve(0, Down(-0.2, 0.1, 0.2)), Solve(1, Down(0.2, 0.1, 0.2))};
  double nearest = INFINITY;
  for (const Capsule& a : m_.CollisionCapsules(0, q[0]))
    for (const Capsule& b : m_.CollisionCapsules(1, q[1]))
      nearest = std::min(nearest, CapsuleDistance(a, b));
  ASSERT_GT(nearest, 0.01);
  CollisionOptions o;
  o.clearance = nearest - 0.005;
  EXPECT_FALSE(InCollision(m_, q, o));
  // the capsules over-reach their shapes' boxes (checked next) by at most their radii (< 0.15 m)
  o.clearance = nearest + 0.2;
  std::string why;
  EXPECT_TRUE(InCollision(m_, q, o, &why));
  EXPECT_NE(why.find(" vs right "), std::string::npos) << why;
}

TEST_F(Collision, GripperBelowTheTableCollides) {
  std::string why;
  // tool0 10 cm under the table top: the gripper body is in the table
  EXPECT_TRUE(InCollision(m_, {Solve(0, Down(0.1, 0.0, -0.1)), m_.arm(1).home}, {}, &why));
  EXPECT_EQ(why, "left gripper vs table");
  // tool0 1 cm under the top: only the fingertips are in it
  EXPECT_TRUE(InCollision(m_, {m_.arm(0).home, Solve(1, Down(0.1, 0.0, -0.01))}, {}, &why));
  EXPECT_EQ(why.rfind("right finger_", 0), 0u) << why;
  EXPECT_NE(why.find("below the fingertip height 0 m"), std::string::npos) << why;
}

TEST_F(Collision, FingertipsMayTouchTheTopDownToTheAllowedHeight) {
  const std::vector<ArmJoints> q = {Solve(0, Down(-0.1, 0.1, 0.0)), m_.arm(1).home};
  std::string why;
  EXPECT_FALSE(InCollision(m_, q, {}, &why)) << why;
  CollisionOptions high;
  high.fingertip_min_height = 0.02;
  EXPECT_TRUE(InCollision(m_, q, high, &why));
  EXPECT_NE(why.find("below the fingertip height 0.02 m"), std::string::npos) << why;
}

TEST_F(Collision, WristAboveTheTableIsFree) {
  std::string why;
  EXPECT_FALSE(InCollision(m_, {Solve(0, Down(0.0, -0.1, 0.3)), m_.arm(1).home}, {}, &why)) << why;
}

TEST_F(Collision, BelowTableHeightBesideTheTableIsFree) {
  // beyond the table's -x edge (x = -0.8) the gripper may go below z = 0
  std::string why;
  EXPECT_FALSE(InCollision(m_, {Solve(0, Down(-0.95, -0.5, -0.1)), m_.arm(1).home}, {}, &why))
      << why;
}

TEST_F(Collision, GripperFoldedOntoItsOwnUpperArmCollides) {
  // U near its lower limit folds the forearm down along the upper arm, B = 140 deg bends the
  // gripper back onto it: tool0 ends inside the upper arm's 0.12 x 0.16 m box (nearer than
  // 0.06 m to its axis, the segment from the L to the U axis)
  const ArmJoints q = {0, 0, -1.40, 0, 2.45, 0};
  ASSERT_TRUE(m_.WithinLimits(0, q));
  const auto poses = m_.LinkPoses(0, q);
  const Eigen::Vector3d l = poses[2].translation(), u = poses[3].translation();
  const Eigen::Vector3d tool = poses.back().translation();
  const double s = std::clamp((tool - l).dot(u - l) / (u - l).squaredNorm(), 0.0, 1.0);
  ASSERT_LT((l + s * (u - l) - tool).norm(), 0.06);
  std::string why;
  EXPECT_TRUE(InCollision(m_, {q, m_.arm(1).home}, {}, &why));
  EXPECT_EQ(why.rfind("left ", 0), 0u) << why;
  EXPECT_NE(why.find(" vs left "), std::string::npos) << why;
}

TEST_F(Collision, BadInputIsReportedNotThrown) {
  std::string why;
  EXPECT_TRUE(InCollision(m_, {m_.arm(0).home}, {}, &why));
  EXPECT_EQ(why, "expected 2 arm configurations, got 1");
  ArmJoints nan = m_.arm(0).home;
  nan[2] = NAN;
  EXPECT_TRUE(InCollision(m_, {nan, m_.arm(1).home}, {}, &why));
  EXPECT_EQ(why, "left joints are not finite");
}

}  // namespace
}  // namespace cb::robot
