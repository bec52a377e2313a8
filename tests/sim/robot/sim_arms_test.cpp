// The arms in the simulated cell: grasping with the finger-volume model, touch, rigid following
// of held nodes, refusals that change nothing, determinism, and the arms in the depth camera.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "cell/error.h"
#include "robot/ik.h"
#include "robot/trajectory.h"
#include "sim/sim_cell.h"
#include "tests/sim/robot/fk_motions.h"

namespace cb::sim {
namespace {

const std::string kUrdf = std::string(CB_SOURCE_DIR) + "/urdf/clopema.urdf";

SimCellOptions ArmOptions() {
  SimCellOptions o;
  o.urdf = kUrdf;
  return o;
}

// tool0 pointing down (its z -> world -z), fingers closing along world x
Eigen::Isometry3d Down(double x, double y, double z) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}

// Joints putting arm `arm` of `cell` at `pose` (IK on FK, seeded at the current joints).
ArmJoints Ik(const SimCell& cell, int arm, const Eigen::Isometry3d& pose) {
  bool ok = false;
  const ArmJoints q = testing::FkIk(*cell.robot_model(), arm, pose, cell.Robot().joints[arm], &ok);
  EXPECT_TRUE(ok) << "no IK solution for arm " << arm << " at " << pose.translation().transpose();
  return q;
}

// A straight tool line from where the arm is to `pose`, `command` applied on arrival.
ArmTrajectory LineTo(const SimCell& cell, int arm, const Eigen::Isometry3d& pose,
                     GripperCommand command = GripperCommand::kNone) {
  ArmTrajectory t =
      testing::Line(*cell.robot_model(), arm, cell.Robot().joints[arm], pose, command);
  EXPECT_FALSE(t.points.empty()) << "no line to " << pose.translation().transpose();
  return t;
}

RobotMotionAction Motion(std::vector<ArmTrajectory> arms, double hold_time = 0.0) {
  RobotMotionAction m;
  m.arms = std::move(arms);
  m.hold_time = hold_time;
  return m;
}

// A single-waypoint motion: the gripper command now, the arm still.
RobotMotionAction GripperNow(const SimCell& cell, int arm, GripperCommand command) {
  ArmTrajectory t;
  t.arm = arm;
  t.points = {JointWaypoint{0.0, cell.Robot().joints[arm], command}};
  return Motion({t});
}

// Flat-cloth coordinates (u, v) of node k, origin at the cloth centre.
Eigen::Vector2d Flat(const ClothMaterial& m, int k) {
  return {-0.5 * m.size_x + (k % m.nodes_x) * m.SpacingX(),
          -0.5 * m.size_y + (k / m.nodes_x) * m.SpacingY()};
}

constexpr double kFoldHalf = 0.03;             // [m] cloth length going up each side of the fold
constexpr double kFoldTilt = 20 * M_PI / 180;  // walls 20 deg from vertical

// A fold standing up along y at x = 0 (arc length kept):
//
//        /\          height kFoldHalf cos(20 deg) = 2.8 cm above the flat cloth
//       /  \         the walls' feet 1 cm either side of x = 0
//  ____/    \____
ClothState FoldState(const ClothMaterial& m) {
  ClothState s;
  const double base = 0.5 * m.thickness;
  for (int k = 0; k < m.NodeCount(); ++k) {
    const Eigen::Vector2d f = Flat(m, k);
    const double au = std::abs(f.x()), sg = f.x() < 0 ? -1.0 : 1.0;
    double x, z;
    if (au <= kFoldHalf) {
      x = sg * au * std::sin(kFoldTilt);
      z = base + (kFoldHalf - au) * std::cos(kFoldTilt);
    } else {
      x = sg * (au - kFoldHalf + kFoldHalf * std::sin(kFoldTilt));
      z = base;
    }
    s.positions.emplace_back(static_cast<float>(x), static_cast<float>(f.y()),
                             static_cast<float>(z));
    s.velocities.emplace_back(0.0f, 0.0f, 0.0f);
  }
  return s;
}

bool SameCloth(const ClothState& a, const ClothState& b) {
  return a.time == b.time && a.positions == b.positions && a.velocities == b.velocities;
}

bool SameRobot(const RobotState& a, const RobotState& b) {
  return a.joints == b.joints && a.opening == b.opening && a.touch == b.touch;
}

TEST(SimArmsTest, NoUrdfNoArms) {
  SimCell cell(ClothMaterial{});
  EXPECT_EQ(cell.robot_model(), nullptr);
  EXPECT_TRUE(cell.Robot().joints.empty());
  RobotMotionAction m;
  m.arms.resize(1);
  m.arms[0].points.resize(1);
  const Outcome out = cell.Execute(m);
  EXPECT_EQ(out.status, OutcomeStatus::kRefused);
  EXPECT_EQ(out.reason, "robot_motion: this cell has no arms (SimCellOptions::urdf is empty)");
  EXPECT_TRUE(out.touch.empty());
}

TEST(SimArmsTest, StartsAtHomeWithOpenGrippers) {
  SimCell cell(ClothMaterial{}, ArmOptions());
  ASSERT_NE(cell.robot_model(), nullptr);
  const RobotState r = cell.Robot();
  ASSERT_EQ(r.joints.size(), 2u);
  for (int a = 0; a < 2; ++a) {
    EXPECT_EQ(r.joints[a], cell.robot_model()->arm(a).home);
    EXPECT_EQ(r.opening[a], cell.robot_model()->gripper().max_opening);
    EXPECT_FALSE(r.touch[a]);
  }
  SimCellOptions bad = ArmOptions();
  bad.urdf = "/nonexistent.urdf";
  EXPECT_THROW(SimCell(ClothMaterial{}, bad), cb::Error);
}

// Closing with the tips 1.2 cm above the table over a standing fold holds the fold's upper
// nodes (|u| <= 1.9 cm of cloth each side of the ridge, |v| <= 1.5 cm: 4 x 3 nodes); lifting
// 10 cm carries them rigidly with tool0.
TEST(SimArmsTest, ClosingOverAFoldHoldsItAndTheLiftCarriesItRigidly) {
  const ClothMaterial mat;
  SimCell cell(mat, ArmOptions());
  const Eigen::Isometry3d grasp = Down(0, 0, 0.012);
  cell.PlaceArm(0, Ik(cell, 0, grasp));
  cell.world().SetState(FoldState(mat));
  const std::vector<Eigen::Vector3f> before = cell.world().NodePositions();
  const Eigen::Isometry3d tool_close =
      cell.robot_model()->ForwardKinematics(0, cell.Robot().joints[0]);

  ArmTrajectory lift = LineTo(cell, 0, Down(0, 0, 0.112));
  lift.points.front().gripper = GripperCommand::kClose;
  const Outcome out = cell.Execute(Motion({lift}));
  ASSERT_TRUE(out.ok()) << out.reason;
  ASSERT_EQ(out.touch.size(), 2u);
  EXPECT_TRUE(out.touch[0]);
  EXPECT_FALSE(out.touch[1]);
  EXPECT_TRUE(cell.Robot().touch[0]);

  const std::vector<int>& held = cell.world().HeldNodes(0);
  EXPECT_EQ(held.size(), 12u);
  for (int k : held) {
    EXPECT_LE(std::abs(Flat(mat, k).x()), kFoldHalf) << "node " << k << " is not in the fold";
    EXPECT_LE(std::abs(Flat(mat, k).y()), 0.015 + 1e-9);
  }
  // rigid: every held node where tool0 now puts its offset from the closing
  const Eigen::Isometry3d tool_now =
      cell.robot_model()->ForwardKinematics(0, cell.Robot().joints[0]);
  EXPECT_NEAR((tool_now.translation() - tool_close.translation()).z(), 0.1, 2e-4);
  const std::vector<Eigen::Vector3f> after = cell.world().NodePositions();
  const std::vector<Eigen::Vector3d>& offsets = cell.arms()->HeldOffsets(0);
  ASSERT_EQ(offsets.size(), held.size());
  for (size_t i = 0; i < held.size(); ++i) {
    const Eigen::Vector3d expected =
        tool_now * (tool_close.inverse() * before[held[i]].cast<double>());
    EXPECT_LT((after[held[i]].cast<double>() - expected).norm(), 1e-5);
    EXPECT_LT((after[held[i]].cast<double>() - tool_now * offsets[i]).norm(), 1e-5);
  }
  // while held, a pull is refused and nothing moves
  const ClothState s = cell.world().State();
  PullAction pull;
  pull.displacement = {0.05, 0};
  const Outcome refused = cell.Execute(pull);
  EXPECT_EQ(refused.status, OutcomeStatus::kRefused);
  EXPECT_EQ(refused.reason, "pull: a gripper holds the cloth (open it first)");
  EXPECT_TRUE(SameCloth(s, cell.world().State()));
}

// SimRobotOptions::freeze_speed: an arm moving through free space over a resting cloth leaves it
// exactly as it was (no steps) while the clock advances; once a gripper holds, stepping resumes.
TEST(SimArmsTest, FreeSpaceLegOverARestingClothDoesNotStepIt) {
  const ClothMaterial mat;
  SimCellOptions o = ArmOptions();
  o.robot.freeze_speed = 0.001;
  SimCell cell(mat, o);
  cell.world().Settle(SettleOptions{});
  ASSERT_LT(cell.world().MaxNodeSpeed(), 0.001);
  cell.PlaceArm(0, Ik(cell, 0, Down(0.1, 0.1, 0.2)));
  const ClothState before = cell.world().State();
  const ArmTrajectory leg = LineTo(cell, 0, Down(-0.1, 0.0, 0.2));
  const Outcome out = cell.Execute(Motion({leg}));
  ASSERT_TRUE(out.ok()) << out.reason;
  const ClothState after = cell.world().State();
  EXPECT_EQ(after.positions, before.positions);
  EXPECT_EQ(after.velocities, before.velocities);
  EXPECT_NEAR(after.time - before.time, leg.points.back().time, 1.01 / 240);
  EXPECT_NEAR(out.action_time, leg.points.back().time, 1.01 / 240);

  // a held fold is carried: the lift is stepped
  SimCell held(mat, o);
  held.PlaceArm(0, Ik(held, 0, Down(0, 0, 0.012)));
  held.world().SetState(FoldState(mat));
  ArmTrajectory lift = LineTo(held, 0, Down(0, 0, 0.112));
  lift.points.front().gripper = GripperCommand::kClose;
  ASSERT_TRUE(held.Execute(Motion({lift})).ok());
  ASSERT_FALSE(held.world().HeldNodes(0).empty());
  const int k = held.world().HeldNodes(0).front();
  EXPECT_GT(held.world().NodePositions()[k].z(), 0.1);
}

TEST(SimArmsTest, TipsAboveFlatClothHoldNothing) {
  SimCell cell(ClothMaterial{}, ArmOptions());
  cell.world().Step(24);  // rests at half its thickness
  cell.PlaceArm(0, Ik(cell, 0, Down(0.05, 0.05, 0.01)));
  const Outcome out = cell.Execute(GripperNow(cell, 0, GripperCommand::kClose));
  ASSERT_TRUE(out.ok()) << out.reason;
  EXPECT_FALSE(out.touch[0]);
  EXPECT_TRUE(cell.world().HeldNodes(0).empty());
  EXPECT_EQ(cell.Robot().opening[0], 0.0);  // closed on nothing
}

// Down onto the table at the cloth's +x edge: the nodes under the fingers (u >= 0.225 m, the
// last three columns, |v| <= 1.5 cm: three rows) are held; opening releases them.
TEST(SimArmsTest, TipsOnTheTableAtAnEdgeHoldTheEdgeAndOpeningReleases) {
  const ClothMaterial mat;
  SimCell cell(mat, ArmOptions());
  cell.world().Step(24);
  const double edge = 0.5 * mat.size_x;
  cell.PlaceArm(0, Ik(cell, 0, Down(edge, 0, 0.05)));
  const Outcome down =
      cell.Execute(Motion({LineTo(cell, 0, Down(edge, 0, 0.0), GripperCommand::kClose)}));
  ASSERT_TRUE(down.ok()) << down.reason;
  EXPECT_TRUE(down.touch[0]);
  const std::vector<int> held = cell.world().HeldNodes(0);
  EXPECT_EQ(held.size(), 9u);
  for (int k : held) {
    EXPECT_GE(k % mat.nodes_x, mat.nodes_x - 3);
    EXPECT_LE(std::abs(Flat(mat, k).y()), 0.015 + 1e-9);
  }
  RobotMotionAction release = GripperNow(cell, 0, GripperCommand::kOpen);
  release.settle_after = true;
  const Outcome open = cell.Execute(release);
  ASSERT_TRUE(open.ok()) << open.reason;
  EXPECT_TRUE(open.settle.settled);
  EXPECT_GT(open.action_time, 0.0);  // the settle window at least
  EXPECT_FALSE(open.touch[0]);
  EXPECT_TRUE(cell.world().HeldNodes(0).empty());
  EXPECT_FALSE(cell.world().Holding());
  EXPECT_EQ(cell.Robot().opening[0], cell.robot_model()->gripper().max_opening);
}

// Friction-limited grips (ClothWorldOptions::grip_normal_force, docs/simulation.md "Grasps with
// friction"): the edge closed on and lifted 25 cm. The documented 4 N pinch keeps it; a grip
// below the weight of the lifted cloth lets every node slip out: the motion is still ok, the
// Outcome counts the slipped nodes and says the grasp was lost, touch ends, and the arm's held
// offsets follow the world's held nodes throughout.
TEST(SimArmsTest, AWeakGripLosesTheLiftedEdgeAndTheOutcomeSaysSo) {
  const ClothMaterial mat;
  for (const double normal : {4.0, 0.05}) {
    SimCellOptions o = ArmOptions();
    o.world.grip_normal_force = normal;
    SimCell cell(mat, o);
    cell.world().Step(24);
    const double edge = 0.5 * mat.size_x;
    cell.PlaceArm(0, Ik(cell, 0, Down(edge, 0, 0.05)));
    const Outcome down =
        cell.Execute(Motion({LineTo(cell, 0, Down(edge, 0, 0.0), GripperCommand::kClose)}));
    ASSERT_TRUE(down.ok()) << down.reason;
    ASSERT_TRUE(down.touch[0]);
    const size_t held = cell.world().HeldNodes(0).size();
    const Outcome lift = cell.Execute(Motion({LineTo(cell, 0, Down(edge, 0, 0.25))}, 0.5));
    ASSERT_TRUE(lift.ok()) << lift.reason;
    EXPECT_EQ(cell.arms()->HeldOffsets(0).size(), cell.world().HeldNodes(0).size());
    if (normal == 4.0) {
      EXPECT_EQ(lift.slipped_nodes, 0);
      EXPECT_FALSE(lift.grasp_lost);
      EXPECT_TRUE(lift.touch[0]);
      EXPECT_EQ(cell.world().HeldNodes(0).size(), held);
    } else {
      EXPECT_EQ(lift.slipped_nodes, static_cast<int>(held));
      EXPECT_TRUE(lift.grasp_lost);
      EXPECT_FALSE(lift.touch[0]);
      EXPECT_FALSE(cell.world().Holding());
    }
  }
}

// The planner's motions (robot/trajectory.h) are accepted as planned: a joint move to above
// the cloth's edge (from 15 cm beside it: the planner's move from home takes ~12 s simulated),
// then a Cartesian line down to the table closing the gripper.
TEST(SimArmsTest, PlannedMotionsExecute) {
  const ClothMaterial mat;
  SimCell cell(mat, ArmOptions());
  cell.world().Step(24);
  const robot::RobotModel& model = *cell.robot_model();
  const double edge = 0.5 * mat.size_x;
  cell.PlaceArm(0, Ik(cell, 0, Down(edge, 0.15, 0.1)));
  const RobotState home = cell.Robot();
  const robot::IkResult above = robot::SolveIk(model, 0, Down(edge, 0, 0.1), home.joints[0]);
  ASSERT_TRUE(above.ok) << above.why;
  const robot::PlannedPath move =
      robot::PlanJointMove(model, 0, home.joints[0], above.q, {home.joints[1]});
  ASSERT_TRUE(move.ok) << move.why;
  const Outcome a = cell.Execute(Motion({move.trajectory}));
  ASSERT_TRUE(a.ok()) << a.reason;

  robot::TrajectoryOptions to;
  to.collision = cell.arms()->options().collision;  // fingertips may touch the table
  const robot::PlannedPath down = robot::PlanCartesianPath(
      model, 0, cell.Robot().joints[0],
      {robot::ToolWaypoint{Down(edge, 0, 0.0), GripperCommand::kClose}}, {home.joints[1]}, to);
  ASSERT_TRUE(down.ok) << down.why;
  const Outcome b = cell.Execute(Motion({down.trajectory}));
  ASSERT_TRUE(b.ok()) << b.reason;

  EXPECT_TRUE(b.touch[0]);
  EXPECT_EQ(cell.world().HeldNodes(0).size(), 9u);
}

// Every refusal leaves the cloth and the arms bit for bit as they were.
TEST(SimArmsTest, RefusalsChangeNothing) {
  const ClothMaterial mat;
  SimCell cell(mat, ArmOptions());
  cell.world().Step(24);
  const robot::RobotModel& model = *cell.robot_model();
  cell.PlaceArm(0, Ik(cell, 0, Down(0.1, 0.1, 0.05)));
  const ClothState cloth = cell.world().State();
  const RobotState robot = cell.Robot();
  auto expect_refused = [&](const RobotMotionAction& m, const std::string& reason_part) {
    const Outcome out = cell.Execute(m);
    EXPECT_EQ(out.status, OutcomeStatus::kRefused) << reason_part;
    EXPECT_NE(out.reason.find(reason_part), std::string::npos) << out.reason;
    EXPECT_TRUE(SameCloth(cloth, cell.world().State())) << reason_part;
    EXPECT_TRUE(SameRobot(robot, cell.Robot())) << reason_part;
    EXPECT_EQ(out.touch.size(), 2u);
  };
  const ArmTrajectory good = LineTo(cell, 0, Down(0.1, 0.1, 0.15));
  ASSERT_GE(good.points.size(), 2u);

  ArmTrajectory t = good;
  t.arm = 2;
  expect_refused(Motion({t}), "arm 2: out of range (the robot has 2 arms)");

  t = good;
  t.points.front().q[0] += 1e-4;
  expect_refused(Motion({t}), "the first waypoint is not the arm's current configuration");

  t = good;
  t.points.back().q[1] = model.arm(0).limits[1].upper + 0.05;
  t.points.back().time += 10;  // slow enough: the limit, not the speed, is the problem
  expect_refused(Motion({t}), "leaves the joint limits");

  t = good;
  for (JointWaypoint& p : t.points) p.time /= 50;
  expect_refused(Motion({t}), "exceeds the velocity limits");

  // straight down 3 cm into the table (2 s: slow)
  t.points = {JointWaypoint{0.0, robot.joints[0]},
              JointWaypoint{2.0, Ik(cell, 0, Down(0.1, 0.1, -0.03))}};
  expect_refused(Motion({t}), "below the table top");

  // the right gripper to where the left one is
  ArmTrajectory r;
  r.arm = 1;
  r.points = {JointWaypoint{0.0, robot.joints[1]},
              JointWaypoint{8.0, Ik(cell, 1, Down(0.1, 0.1, 0.05))}};
  ArmTrajectory still;
  still.arm = 0;
  still.points = {JointWaypoint{0.0, robot.joints[0]}, JointWaypoint{8.0, robot.joints[0]}};
  expect_refused(Motion({still, r}), "collision");
}

// A broken cloth fails the motion with the world's reason (and does not step).
TEST(SimArmsTest, UnhealthyClothFails) {
  const ClothMaterial mat;
  SimCell cell(mat, ArmOptions());
  ClothState s = cell.world().State();
  s.positions[7].x() = std::numeric_limits<float>::quiet_NaN();
  cell.world().SetState(s);
  const Outcome out = cell.Execute(GripperNow(cell, 0, GripperCommand::kClose));
  EXPECT_EQ(out.status, OutcomeStatus::kFailed);
  EXPECT_NE(out.reason.find("nan"), std::string::npos) << out.reason;
  EXPECT_EQ(out.touch, (std::vector<bool>{false, false}));
}

// The same motion from the same snapshot gives the same states, bit for bit.
TEST(SimArmsTest, SameMotionSameSnapshotSameBits) {
  const ClothMaterial mat;
  const Snapshot snap{mat, FoldState(mat)};
  ClothState final_state[2];
  RobotState final_robot[2];
  for (int run = 0; run < 2; ++run) {
    SimCell cell(snap, ArmOptions());
    cell.PlaceArm(0, Ik(cell, 0, Down(0, 0, 0.012)));
    ArmTrajectory lift = LineTo(cell, 0, Down(0.02, 0, 0.1));
    lift.points.front().gripper = GripperCommand::kClose;
    const Outcome out = cell.Execute(Motion({lift}, 0.2));
    ASSERT_TRUE(out.ok()) << out.reason;
    EXPECT_TRUE(out.touch[0]);
    final_state[run] = cell.world().State();
    final_robot[run] = cell.Robot();
  }
  EXPECT_TRUE(SameCloth(final_state[0], final_state[1]));
  EXPECT_TRUE(SameRobot(final_robot[0], final_robot[1]));
}

// --- the arms in the virtual camera ---------------------------------------------------------

// Nearest hit along a ray with a visual primitive (analytic), +inf when none.
double RayHit(const robot::VisualShape& s, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const Eigen::Isometry3d inv = s.pose.inverse();
  const Eigen::Vector3d p = inv * o, v = inv.linear() * d;
  const double inf = std::numeric_limits<double>::infinity();
  double best = inf;
  auto consider = [&](double t, bool ok) {
    if (ok && t > 0 && t < best) best = t;
  };
  switch (s.type) {
    case robot::VisualShape::Type::kBox: {
      double t0 = -inf, t1 = inf;
      for (int i = 0; i < 3; ++i) {
        const double h = 0.5 * s.size[i];
        if (std::abs(v[i]) < 1e-15) {
          if (std::abs(p[i]) > h) return inf;
          continue;
        }
        double a = (-h - p[i]) / v[i], b = (h - p[i]) / v[i];
        if (a > b) std::swap(a, b);
        t0 = std::max(t0, a);
        t1 = std::min(t1, b);
      }
      consider(t0, t0 <= t1);
      break;
    }
    case robot::VisualShape::Type::kCylinder: {
      const double r = s.size.x(), h = 0.5 * s.size.z();
      const double a = v.x() * v.x() + v.y() * v.y();
      const double b = 2 * (p.x() * v.x() + p.y() * v.y());
      const double c = p.x() * p.x() + p.y() * p.y() - r * r;
      const double disc = b * b - 4 * a * c;
      if (a > 1e-15 && disc >= 0) {
        const double t = (-b - std::sqrt(disc)) / (2 * a);
        consider(t, std::abs(p.z() + t * v.z()) <= h);
      }
      if (std::abs(v.z()) > 1e-15)
        for (double zc : {-h, h}) {
          const double t = (zc - p.z()) / v.z();
          consider(t, (p + t * v).head<2>().norm() <= r);
        }
      break;
    }
    case robot::VisualShape::Type::kSphere: {
      const double r = s.size.x();
      const double b = p.dot(v), c = p.squaredNorm() - r * r, disc = b * b - c * v.squaredNorm();
      if (disc >= 0) consider((-b - std::sqrt(disc)) / v.squaredNorm(), true);
      break;
    }
  }
  return best;
}

// An arm posed over the cloth: where the analytic ray cast of its primitives hits it (and the
// neighbouring pixels too, away from silhouettes), the depth is the arm's camera z and the mask
// is not cloth.
TEST(SimArmsRenderTest, AnArmOverTheClothIsInTheDepthNotInTheMask) {
  SimCell cell(ClothMaterial{}, ArmOptions());
  cell.world().Step(24);
  cell.PlaceArm(0, Ik(cell, 0, Down(0.05, 0.02, 0.25)));
  const Frame f = cell.Sensor().Capture();
  const CameraModel& cam = f.camera;
  const robot::RobotModel& model = *cell.robot_model();
  std::vector<robot::VisualShape> shapes =
      model.VisualShapes(0, cell.Robot().joints[0], cell.Robot().opening[0]);
  const Eigen::Vector3d o = cam.world_T_camera.translation();
  // analytic depth of the arm at a pixel (+inf if none) and which shape it hits
  auto camera_z = [&](int u, int v, int* shape = nullptr) {
    const Eigen::Vector3d dc((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
    const Eigen::Vector3d dw = cam.world_T_camera.linear() * dc;
    double t = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < shapes.size(); ++i) {
      const double ti = RayHit(shapes[i], o, dw);
      if (ti < t) {
        t = ti;
        if (shape) *shape = static_cast<int>(i);
      }
    }
    return t;  // dc has z = 1, so the ray parameter is the camera z
  };
  int checked = 0;
  for (int v = 1; v < f.depth.rows - 1; v += 3)
    for (int u = 1; u < f.depth.cols - 1; u += 3) {
      // interior pixels of one shape: the pixel and its 4 neighbours hit the same shape
      int id[5] = {-1, -1, -1, -1, -1};
      const double around[5] = {camera_z(u, v, &id[0]), camera_z(u + 1, v, &id[1]),
                                camera_z(u - 1, v, &id[2]), camera_z(u, v + 1, &id[3]),
                                camera_z(u, v - 1, &id[4])};
      if (!std::all_of(around, around + 5, [](double z) { return std::isfinite(z); }) ||
          !std::all_of(id, id + 5, [&](int i) { return i == id[0]; }))
        continue;
      ++checked;
      // tessellation: a 32-gon lies inside its circle by 0.5 % of the radius (< 0.4 mm here);
      // seen at a grazing angle that error grows along the ray, as does the depth change from
      // one pixel to the next: the depth lies within its neighbours' analytic range + 1 mm
      const double lo = *std::min_element(around, around + 5);
      const double hi = *std::max_element(around, around + 5);
      EXPECT_GE(f.depth.at<float>(v, u), lo - 1e-3) << "pixel " << u << "," << v;
      EXPECT_LE(f.depth.at<float>(v, u), hi + 1e-3) << "pixel " << u << "," << v;
      EXPECT_EQ(f.mask.at<uint8_t>(v, u), 0) << "pixel " << u << "," << v;
    }
  EXPECT_GT(checked, 200);
  // the pixel under tool0 (between the open fingers) shows the arm above it, not the cloth
  const Eigen::Vector3d tool_c = cam.world_T_camera.inverse() * Eigen::Vector3d(0.05, 0.02, 0.25);
  const int u0 = static_cast<int>(std::lround(cam.fx * tool_c.x() / tool_c.z() + cam.cx));
  const int v0 = static_cast<int>(std::lround(cam.fy * tool_c.y() / tool_c.z() + cam.cy));
  EXPECT_LT(f.depth.at<float>(v0, u0), 1.0 - 0.25);
  EXPECT_EQ(f.mask.at<uint8_t>(v0, u0), 0);
}

// At home the arms are out of the cloth's region: depth and mask there equal a cell without
// arms, bit for bit.
TEST(SimArmsRenderTest, ArmsAtHomeLeaveTheClothRegionUntouched) {
  SimCell with(ClothMaterial{}, ArmOptions());
  SimCell without(ClothMaterial{});
  with.world().Step(24);
  without.world().Step(24);
  const Frame a = with.Sensor().Capture(), b = without.Sensor().Capture();
  int cloth = 0;
  for (int v = 0; v < b.mask.rows; ++v)
    for (int u = 0; u < b.mask.cols; ++u) {
      if (b.mask.at<uint8_t>(v, u) != 255) continue;
      ++cloth;
      ASSERT_EQ(a.mask.at<uint8_t>(v, u), 255) << u << "," << v;
      ASSERT_EQ(a.depth.at<float>(v, u), b.depth.at<float>(v, u)) << u << "," << v;
    }
  EXPECT_GT(cloth, 50000);
}

}  // namespace
}  // namespace cb::sim
