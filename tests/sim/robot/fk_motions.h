#pragma once
// Test and benchmark motions built from the kinematic model's forward kinematics alone (a small
// damped-least-squares IK on numeric Jacobians, and timing within half the velocity limits), so
// that the simulator's tests do not depend on the planner's (robot/ik.h, robot/trajectory.h).

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>

#include "cell/action.h"
#include "robot/robot_model.h"

namespace cb::sim::testing {

/// 6-vector pose error (position; rotation as an angle-axis vector) from `a` to `b`.
inline Eigen::Matrix<double, 6, 1> PoseError(const Eigen::Isometry3d& a,
                                             const Eigen::Isometry3d& b) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = b.translation() - a.translation();
  const Eigen::AngleAxisd r(b.linear() * a.linear().transpose());
  e.tail<3>() = r.angle() * r.axis();
  return e;
}

/// One damped-least-squares solve from `q` (see FkIk).
inline ArmJoints FkIkFrom(const robot::RobotModel& model, int arm, const Eigen::Isometry3d& target,
                          ArmJoints q, bool* ok) {
  const auto& lim = model.arm(arm).limits;
  double err = 1;
  for (int it = 0; it < 300; ++it) {
    const Eigen::Isometry3d x = model.ForwardKinematics(arm, q);
    const Eigen::Matrix<double, 6, 1> e = PoseError(x, target);
    err = e.norm();
    if (err < 1e-9) break;
    Eigen::Matrix<double, 6, 6> j;
    for (int k = 0; k < 6; ++k) {
      ArmJoints qh = q;
      qh[k] += 1e-7;
      j.col(k) = PoseError(x, model.ForwardKinematics(arm, qh)) / 1e-7;
    }
    const double lambda2 = err > 1e-3 ? 1e-4 : 1e-8;
    const Eigen::Matrix<double, 6, 1> dq =
        j.transpose() *
        (j * j.transpose() + lambda2 * Eigen::Matrix<double, 6, 6>::Identity()).ldlt().solve(e);
    const double step = std::min(1.0, 0.3 / std::max(dq.cwiseAbs().maxCoeff(), 1e-12));
    for (int k = 0; k < 6; ++k) q[k] = std::clamp(q[k] + step * dq[k], lim[k].lower, lim[k].upper);
  }
  *ok = err < 1e-7;
  return q;
}

/// Joints of `arm` putting tool0 at `target`, within the joint limits: solved from `seed`, and
/// when that ends against a limit, from the seed with the last (tool) joint turned by -+pi.
/// `ok` false when the pose error stays above 1e-7.
inline ArmJoints FkIk(const robot::RobotModel& model, int arm, const Eigen::Isometry3d& target,
                      const ArmJoints& seed, bool* ok = nullptr) {
  bool good = false;
  ArmJoints q = FkIkFrom(model, arm, target, seed, &good);
  for (double turn : {-M_PI, M_PI}) {
    if (good) break;
    ArmJoints s = seed;
    s[5] += turn;
    const auto& lim = model.arm(arm).limits[5];
    if (s[5] < lim.lower || s[5] > lim.upper) continue;
    q = FkIkFrom(model, arm, target, s, &good);
  }
  if (ok) *ok = good;
  return q;
}

/// Seconds a joint move from `a` to `b` needs at `scale` of the velocity limits.
inline double MoveTime(const robot::RobotModel& model, int arm, const ArmJoints& a,
                       const ArmJoints& b, double scale = 0.5) {
  double t = 0;
  for (int k = 0; k < 6; ++k)
    t = std::max(t, std::abs(b[k] - a[k]) / (scale * model.arm(arm).limits[k].velocity));
  return t;
}

/// A joint-linear move from `start` to the IK solution for `target`, timed at half the velocity
/// limits (at least 0.1 s), `command` on arrival. Empty points when IK fails.
inline ArmTrajectory JointMove(const robot::RobotModel& model, int arm, const ArmJoints& start,
                               const Eigen::Isometry3d& target,
                               GripperCommand command = GripperCommand::kNone) {
  bool ok = false;
  const ArmJoints goal = FkIk(model, arm, target, start, &ok);
  ArmTrajectory t;
  t.arm = arm;
  if (!ok) return t;
  t.points = {JointWaypoint{0.0, start},
              JointWaypoint{std::max(0.1, MoveTime(model, arm, start, goal)), goal, command}};
  return t;
}

/// A straight tool line (constant orientation: `target`'s) from where `start` puts tool0 to
/// `target`, one IK point every 5 mm, each segment timed at half the velocity limits and at most
/// `tool_speed` [m/s], `command` on arrival. Empty points when IK fails.
inline ArmTrajectory Line(const robot::RobotModel& model, int arm, const ArmJoints& start,
                          const Eigen::Isometry3d& target,
                          GripperCommand command = GripperCommand::kNone, double tool_speed = 0.2) {
  const Eigen::Vector3d p0 = model.ForwardKinematics(arm, start).translation();
  const Eigen::Vector3d p1 = target.translation();
  const int n = std::max(1, static_cast<int>(std::ceil((p1 - p0).norm() / 0.005)));
  ArmTrajectory t;
  t.arm = arm;
  t.points = {JointWaypoint{0.0, start}};
  ArmJoints q = start;
  for (int i = 1; i <= n; ++i) {
    Eigen::Isometry3d x = target;
    x.translation() = p0 + (p1 - p0) * (static_cast<double>(i) / n);
    bool ok = false;
    const ArmJoints next = FkIk(model, arm, x, q, &ok);
    if (!ok) return ArmTrajectory{arm, {}};
    const double dt =
        std::max({MoveTime(model, arm, q, next), (p1 - p0).norm() / n / tool_speed, 1e-3});
    t.points.push_back(JointWaypoint{t.points.back().time + dt, next});
    q = next;
  }
  t.points.back().gripper = command;
  return t;
}

}  // namespace cb::sim::testing
