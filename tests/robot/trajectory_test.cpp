// Trajectories: a Cartesian line stays on the line at every joint waypoint (FK), no joint
// exceeds its velocity limit, failures are reasons naming the waypoint (never throws), dual-arm
// motions are checked on a common time line.

#include "robot/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>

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

double DistanceToSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b) {
  const double s = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
  return (a + s * (b - a) - p).norm();
}

class Trajectory : public testing::Test {
 protected:
  ArmJoints Solve(int arm, const Eigen::Isometry3d& t) {
    const IkResult r = SolveIk(m_, arm, t, m_.arm(arm).home);
    EXPECT_TRUE(r.ok) << r.why;
    return r.q;
  }
  /// Independent of WithinVelocityLimits: every segment's joint speeds are within
  /// `scale` x the URDF limits and the tool chord speed within `tool_speed`.
  void ExpectSlowEnough(const ArmTrajectory& tr, double scale, double tool_speed) {
    const auto& lim = m_.arm(tr.arm).limits;
    for (size_t k = 1; k < tr.points.size(); ++k) {
      const double dt = tr.points[k].time - tr.points[k - 1].time;
      ASSERT_GT(dt, 0);
      for (int i = 0; i < 6; ++i) {
        EXPECT_LE(std::abs(tr.points[k].q[i] - tr.points[k - 1].q[i]) / dt,
                  scale * lim[i].velocity * (1 + 1e-12))
            << "segment " << k << " joint " << i;
      }
      const double chord = (m_.ForwardKinematics(tr.arm, tr.points[k].q).translation() -
                            m_.ForwardKinematics(tr.arm, tr.points[k - 1].q).translation())
                               .norm();
      EXPECT_LE(chord / dt, tool_speed * (1 + 1e-12)) << "segment " << k;
    }
  }
  RobotModel m_ = RobotModel::LoadDefault();
};

TEST_F(Trajectory, CartesianLineStaysOnTheLine) {
  const ArmJoints start = Solve(0, Down(-0.25, -0.15, 0.15, 0.2));
  const Eigen::Isometry3d a = m_.ForwardKinematics(0, start);
  const Eigen::Isometry3d b = Down(0.15, 0.2, 0.02, 0.9);  // 0.55 m away, 0.7 rad of yaw
  ToolWaypoint w;
  w.pose = b;
  w.gripper = GripperCommand::kClose;
  const PlannedPath p = PlanCartesianPath(m_, 0, start, {w}, {m_.arm(1).home});
  ASSERT_TRUE(p.ok) << p.why;
  const auto& pts = p.trajectory.points;
  ASSERT_GE(pts.size(), 55u);  // 1 cm steps
  EXPECT_EQ(pts.front().time, 0.0);
  EXPECT_EQ(pts.front().q, start);
  for (size_t k = 0; k < pts.size(); ++k) {
    const Eigen::Isometry3d t = m_.ForwardKinematics(0, pts[k].q);
    EXPECT_LT(DistanceToSegment(t.translation(), a.translation(), b.translation()), 1e-3) << k;
    EXPECT_LT(std::abs(t.linear()(2, 2) + 1.0), 1e-6) << k;  // the gripper stays down
    EXPECT_EQ(pts[k].gripper, k + 1 == pts.size() ? GripperCommand::kClose : GripperCommand::kNone);
  }
  EXPECT_LT((m_.ForwardKinematics(0, pts.back().q).translation() - b.translation()).norm(), 1e-4);
  ExpectSlowEnough(p.trajectory, 0.5, 0.2);
  std::string why;
  EXPECT_TRUE(WithinVelocityLimits(m_, p.trajectory, &why)) << why;
  // the tool-speed cap dominates a slow Cartesian line: 0.55 m at 0.2 m/s takes >= 2.75 s
  // (less the IK tolerance, 0.1 mm at either end, over the speed)
  EXPECT_GE(pts.back().time, ((b.translation() - a.translation()).norm() - 2e-4) / 0.2);
}

TEST_F(Trajectory, SeveralWaypointsAndGripperCommands) {
  const ArmJoints start = Solve(1, Down(0.2, -0.1, 0.2));
  ToolWaypoint down{Down(0.2, -0.1, 0.0), GripperCommand::kClose};
  ToolWaypoint up{Down(0.2, -0.1, 0.2), GripperCommand::kNone};
  ToolWaypoint over{Down(0.0, 0.1, 0.2), GripperCommand::kOpen};
  const PlannedPath p = PlanCartesianPath(m_, 1, start, {down, up, over}, {m_.arm(0).home});
  ASSERT_TRUE(p.ok) << p.why;
  int closes = 0, opens = 0;
  for (const JointWaypoint& w : p.trajectory.points) {
    closes += w.gripper == GripperCommand::kClose;
    opens += w.gripper == GripperCommand::kOpen;
  }
  EXPECT_EQ(closes, 1);
  EXPECT_EQ(opens, 1);
  EXPECT_EQ(p.trajectory.points.back().gripper, GripperCommand::kOpen);
}

TEST_F(Trajectory, UnreachableWaypointIsAReasonNotAThrow) {
  const ArmJoints start = Solve(0, Down(-0.2, 0.0, 0.2));
  const std::vector<ToolWaypoint> w = {{Down(-0.2, 0.1, 0.2), GripperCommand::kNone},
                                       {Down(2.5, 1.5, 0.2), GripperCommand::kNone}};
  PlannedPath p;
  EXPECT_NO_THROW(p = PlanCartesianPath(m_, 0, start, w, {m_.arm(1).home}));
  EXPECT_FALSE(p.ok);
  EXPECT_EQ(p.why.rfind("waypoint 1 (step ", 0), 0u) << p.why;
  EXPECT_NE(p.why.find("unreachable"), std::string::npos) << p.why;
  EXPECT_TRUE(p.trajectory.points.empty());
  // a waypoint under the table: reachable by IK but in collision
  p = PlanCartesianPath(m_, 0, start, {{Down(-0.2, 0.0, -0.1), GripperCommand::kNone}},
                        {m_.arm(1).home});
  EXPECT_FALSE(p.ok);
  EXPECT_EQ(p.why.rfind("waypoint 0 (step ", 0), 0u) << p.why;
  EXPECT_NE(p.why.find("collision: left "), std::string::npos) << p.why;
  // a jump limit nothing can meet
  TrajectoryOptions tiny;
  tiny.max_joint_jump = 1e-4;
  p = PlanCartesianPath(m_, 0, start, {{Down(-0.2, 0.1, 0.2), GripperCommand::kNone}},
                        {m_.arm(1).home}, tiny);
  EXPECT_FALSE(p.ok);
  EXPECT_NE(p.why.find("jumps"), std::string::npos) << p.why;
  // wrong number of other arms
  p = PlanCartesianPath(m_, 0, start, {}, {});
  EXPECT_EQ(p.why, "other_arms: expected 1 or 2 configurations, got 0");
}

TEST_F(Trajectory, OtherArmInTheWayIsACollision) {
  const ArmJoints start = Solve(0, Down(-0.3, 0.0, 0.1));
  const ArmJoints right = Solve(1, Down(0.0, 0.0, 0.1));  // parked in the middle
  const PlannedPath p =
      PlanCartesianPath(m_, 0, start, {{Down(0.3, 0.0, 0.1), GripperCommand::kNone}}, {right});
  EXPECT_FALSE(p.ok);
  EXPECT_NE(p.why.find("collision: left "), std::string::npos) << p.why;
  EXPECT_NE(p.why.find(" vs right "), std::string::npos) << p.why;
}

TEST_F(Trajectory, JointMoveIsTimedWithinTheLimits) {
  const ArmJoints goal = Solve(0, Down(-0.1, 0.1, 0.1));
  TrajectoryOptions o;
  const PlannedPath p = PlanJointMove(m_, 0, m_.arm(0).home, goal, {m_.arm(1).home}, o);
  ASSERT_TRUE(p.ok) << p.why;
  EXPECT_EQ(p.trajectory.points.back().q, goal);
  ExpectSlowEnough(p.trajectory, o.velocity_scale, o.max_tool_speed);
  // never faster than the slowest joint allows on the straight joint path
  double bound = 0;
  for (int i = 0; i < 6; ++i) {
    bound = std::max(bound, std::abs(goal[i] - m_.arm(0).home[i]) /
                                (o.velocity_scale * m_.arm(0).limits[i].velocity));
  }
  EXPECT_GE(p.trajectory.points.back().time, bound - 1e-9);
  std::string why;
  EXPECT_TRUE(WithinVelocityLimits(m_, p.trajectory, &why)) << why;
  // the same path 20 times faster breaks a limit, and the check names the waypoint
  ArmTrajectory fast = p.trajectory;
  for (JointWaypoint& w : fast.points) w.time /= 20;
  EXPECT_FALSE(WithinVelocityLimits(m_, fast, &why));
  EXPECT_EQ(why.rfind("waypoint 1: joint 'left_joint_", 0), 0u) << why;
  // a goal out of limits
  ArmJoints bad = goal;
  bad[1] = 3.0;
  const PlannedPath q = PlanJointMove(m_, 0, m_.arm(0).home, bad, {m_.arm(1).home});
  EXPECT_FALSE(q.ok);
  EXPECT_EQ(q.why.rfind("goal: joint 'left_joint_l'", 0), 0u) << q.why;
}

TEST_F(Trajectory, JointMoveThroughTheOtherArmCollides) {
  const ArmJoints right = Solve(1, Down(-0.05, 0.0, 0.15));
  const ArmJoints goal = Solve(0, Down(-0.05, 0.0, 0.15));
  std::string why;
  const PlannedPath p = PlanJointMove(m_, 0, m_.arm(0).home, goal, {m_.arm(0).home, right});
  EXPECT_FALSE(p.ok);
  EXPECT_EQ(p.why.rfind("step ", 0), 0u) << p.why;
  EXPECT_NE(p.why.find("collision: left "), std::string::npos) << p.why;
}

TEST_F(Trajectory, DualMotionOnACommonTimeLine) {
  const std::vector<ArmJoints> homes = {m_.arm(0).home, m_.arm(1).home};
  auto move = [&](int arm, const Eigen::Isometry3d& t) {
    PlannedPath p = PlanJointMove(m_, arm, homes[arm], Solve(arm, t), homes);
    EXPECT_TRUE(p.ok) << p.why;
    return p.trajectory;
  };
  std::string why;
  // apart: free
  EXPECT_TRUE(CheckDualMotion(m_, {move(0, Down(-0.2, 0, 0.1)), move(1, Down(0.2, 0, 0.1))}, homes,
                              {}, &why))
      << why;
  // into each other: each alone is fine, together they collide
  const ArmTrajectory l = move(0, Down(-0.01, 0, 0.1)), r = move(1, Down(0.01, 0, 0.1));
  EXPECT_FALSE(CheckDualMotion(m_, {l, r}, homes, {}, &why));
  EXPECT_EQ(why.rfind("t = ", 0), 0u) << why;
  EXPECT_NE(why.find(" vs "), std::string::npos) << why;
  // a trajectory that does not start where the arm is
  ArmTrajectory off = l;
  off.points[0].q[0] += 0.1;
  EXPECT_FALSE(CheckDualMotion(m_, {off}, homes, {}, &why));
  EXPECT_EQ(why, "arm 'left': the trajectory does not start at the arm's start configuration");
}

TEST_F(Trajectory, Deterministic) {
  const ArmJoints start = Solve(0, Down(-0.25, -0.15, 0.15));
  const std::vector<ToolWaypoint> w = {{Down(0.1, 0.1, 0.05, 0.5), GripperCommand::kClose}};
  const PlannedPath a = PlanCartesianPath(m_, 0, start, w, {m_.arm(1).home});
  const PlannedPath b = PlanCartesianPath(m_, 0, start, w, {m_.arm(1).home});
  ASSERT_TRUE(a.ok);
  ASSERT_EQ(a.trajectory.points.size(), b.trajectory.points.size());
  for (size_t k = 0; k < a.trajectory.points.size(); ++k) {
    EXPECT_EQ(a.trajectory.points[k].q, b.trajectory.points[k].q);
    EXPECT_EQ(a.trajectory.points[k].time, b.trajectory.points[k].time);
  }
}

}  // namespace
}  // namespace cb::robot
