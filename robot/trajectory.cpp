#include "robot/trajectory.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace cb::robot {
namespace {

/// Largest joint change between two collision checks along a segment [rad]: 0.01 rad moves a
/// point 1.4 m from the axis (the MA1400's reach) by 1.4 cm, a wrist ~0.8 m from the S and L
/// axes by 0.8 cm. The simulated cell checks every simulation step instead (sim/robot/
/// sim_arms.h); a planner that must never be refused there plans with a larger clearance
/// (policies/dual_arm: 1 cm against the cell's 5 mm).
constexpr double kCheckStep = 0.01;
/// Shortest duration of a segment [s]: keeps the times strictly increasing when consecutive
/// points coincide (a gripper command without motion).
constexpr double kMinSegmentTime = 1e-3;

std::string Num(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

/// The configurations of all arms with `arm` at q and the others from `other_arms` (either
/// one entry per arm, `arm`'s ignored, or one per other arm, in order).
bool FullConfig(const RobotModel& m, int arm, const std::vector<ArmJoints>& other_arms,
                std::vector<ArmJoints>* full, std::string* why) {
  const int n = m.ArmCount();
  full->assign(n, ArmJoints{});
  if (static_cast<int>(other_arms.size()) == n) {
    *full = other_arms;
  } else if (static_cast<int>(other_arms.size()) == n - 1) {
    for (int i = 0, k = 0; i < n; ++i)
      if (i != arm) (*full)[i] = other_arms[k++];
  } else {
    *why = "other_arms: expected " + std::to_string(n - 1) + " or " + std::to_string(n) +
           " configurations, got " + std::to_string(other_arms.size());
    return false;
  }
  return true;
}

/// Checks the straight joint segment qa -> qb of `arm` for collisions (others in `full`),
/// sampled every kCheckStep of the largest joint change, qb included.
bool SegmentFree(const RobotModel& m, int arm, const ArmJoints& qa, const ArmJoints& qb,
                 std::vector<ArmJoints> full, const CollisionOptions& o, std::string* why) {
  double big = 0;
  for (int i = 0; i < 6; ++i) big = std::max(big, std::abs(qb[i] - qa[i]));
  const int n = std::max(1, static_cast<int>(std::ceil(big / kCheckStep)));
  for (int k = 1; k <= n; ++k) {
    const double s = static_cast<double>(k) / n;
    for (int i = 0; i < 6; ++i) full[arm][i] = qa[i] + s * (qb[i] - qa[i]);
    if (InCollision(m, full, o, why)) return false;
  }
  return true;
}

/// Common checks of the planners: options, arm index, start within limits and free.
bool CheckStart(const RobotModel& m, int arm, const ArmJoints& start,
                const std::vector<ArmJoints>& other_arms, const TrajectoryOptions& o,
                std::vector<ArmJoints>* full, std::string* why) {
  std::string w;
  if (!o.IsValid(&w)) {
    *why = "invalid options: " + w;
    return false;
  }
  if (arm < 0 || arm >= m.ArmCount()) {
    *why = "no arm " + std::to_string(arm);
    return false;
  }
  if (!FullConfig(m, arm, other_arms, full, why)) return false;
  if (!m.WithinLimits(arm, start, &w)) {
    *why = "start: " + w;
    return false;
  }
  (*full)[arm] = start;
  if (InCollision(m, *full, o.collision, &w)) {
    *why = "start: collision: " + w;
    return false;
  }
  return true;
}

}  // namespace

bool TrajectoryOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(cartesian_step > 0)) return fail("cartesian_step must be > 0");
  if (!(angular_step > 0)) return fail("angular_step must be > 0");
  if (!(max_tool_speed > 0)) return fail("max_tool_speed must be > 0");
  if (!(velocity_scale > 0 && velocity_scale <= 1)) return fail("velocity_scale must be in (0, 1]");
  if (!(max_joint_jump > 0)) return fail("max_joint_jump must be > 0");
  std::string w;
  if (!ik.IsValid(&w)) return fail("ik: " + w);
  if (!collision.IsValid(&w)) return fail("collision: " + w);
  return true;
}

PlannedPath PlanCartesianPath(const RobotModel& model, int arm, const ArmJoints& start,
                              const std::vector<ToolWaypoint>& waypoints,
                              const std::vector<ArmJoints>& other_arms,
                              const TrajectoryOptions& options) {
  PlannedPath out;
  std::vector<ArmJoints> full;
  if (!CheckStart(model, arm, start, other_arms, options, &full, &out.why)) return out;
  std::vector<ArmJoints> path = {start};
  std::vector<GripperCommand> grip = {GripperCommand::kNone};
  Eigen::Isometry3d from = model.ForwardKinematics(arm, start);
  ArmJoints q = start;
  const auto& names = model.arm(arm).joint_names;
  for (size_t k = 0; k < waypoints.size(); ++k) {
    const Eigen::Isometry3d& to = waypoints[k].pose;
    const std::string where = "waypoint " + std::to_string(k);
    if (!to.matrix().allFinite()) {
      out.why = where + ": pose is not finite";
      return out;
    }
    const Eigen::Quaterniond qa(from.linear()), qb(to.linear());
    const double dist = (to.translation() - from.translation()).norm();
    const double ang = qa.angularDistance(qb);
    const int n = std::max({1, static_cast<int>(std::ceil(dist / options.cartesian_step)),
                            static_cast<int>(std::ceil(ang / options.angular_step))});
    for (int j = 1; j <= n; ++j) {
      const double s = static_cast<double>(j) / n;
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.linear() = qa.slerp(s, qb).toRotationMatrix();
      pose.translation() = (1 - s) * from.translation() + s * to.translation();
      const std::string at =
          where + " (step " + std::to_string(j) + " of " + std::to_string(n) + ")";
      const IkResult r = SolveIk(model, arm, pose, q, options.ik);
      if (!r.ok) {
        out.why = at + ": " + r.why;
        return out;
      }
      for (int i = 0; i < 6; ++i) {
        if (std::abs(r.q[i] - q[i]) > options.max_joint_jump) {
          out.why = at + ": joint '" + names[i] + "' jumps " + Num(std::abs(r.q[i] - q[i])) +
                    " rad (max " + Num(options.max_joint_jump) + ")";
          return out;
        }
      }
      std::string w;
      if (!SegmentFree(model, arm, q, r.q, full, options.collision, &w)) {
        out.why = at + ": collision: " + w;
        return out;
      }
      q = r.q;
      path.push_back(q);
      grip.push_back(GripperCommand::kNone);
    }
    grip.back() = waypoints[k].gripper;
    from = to;  // the exact target, so that no IK error accumulates
  }
  out.trajectory = TimeJointPath(model, arm, path, grip, options);
  out.ok = true;
  return out;
}

PlannedPath PlanJointMove(const RobotModel& model, int arm, const ArmJoints& start,
                          const ArmJoints& goal, const std::vector<ArmJoints>& other_arms,
                          const TrajectoryOptions& options) {
  PlannedPath out;
  std::vector<ArmJoints> full;
  if (!CheckStart(model, arm, start, other_arms, options, &full, &out.why)) return out;
  std::string w;
  if (!model.WithinLimits(arm, goal, &w)) {
    out.why = "goal: " + w;
    return out;
  }
  double big = 0;
  for (int i = 0; i < 6; ++i) big = std::max(big, std::abs(goal[i] - start[i]));
  const int n = std::max(1, static_cast<int>(std::ceil(big / options.angular_step)));
  std::vector<ArmJoints> path = {start};
  for (int k = 1; k <= n; ++k) {
    ArmJoints q;
    const double s = static_cast<double>(k) / n;
    for (int i = 0; i < 6; ++i) q[i] = k == n ? goal[i] : start[i] + s * (goal[i] - start[i]);
    if (!SegmentFree(model, arm, path.back(), q, full, options.collision, &w)) {
      out.why = "step " + std::to_string(k) + " of " + std::to_string(n) + ": collision: " + w;
      return out;
    }
    path.push_back(q);
  }
  out.trajectory = TimeJointPath(model, arm, path, {}, options);
  out.ok = true;
  return out;
}

ArmTrajectory TimeJointPath(const RobotModel& model, int arm, const std::vector<ArmJoints>& path,
                            const std::vector<GripperCommand>& gripper,
                            const TrajectoryOptions& options) {
  ArmTrajectory tr;
  tr.arm = arm;
  if (!options.IsValid(nullptr) || arm < 0 || arm >= model.ArmCount()) return tr;
  const auto& lim = model.arm(arm).limits;
  double t = 0;
  Eigen::Vector3d prev_tool = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < path.size(); ++k) {
    const Eigen::Vector3d tool = model.ForwardKinematics(arm, path[k]).translation();
    if (k > 0) {
      // the slowest joint at velocity_scale of its limit, the tool (its chord) at the cap
      double dt = (tool - prev_tool).norm() / options.max_tool_speed;
      for (int i = 0; i < 6; ++i) {
        dt = std::max(
            dt, std::abs(path[k][i] - path[k - 1][i]) / (options.velocity_scale * lim[i].velocity));
      }
      t += std::max(dt, kMinSegmentTime);
    }
    prev_tool = tool;
    JointWaypoint p;
    p.time = t;
    p.q = path[k];
    p.gripper = k < gripper.size() ? gripper[k] : GripperCommand::kNone;
    tr.points.push_back(p);
  }
  return tr;
}

bool WithinVelocityLimits(const RobotModel& model, const ArmTrajectory& trajectory,
                          std::string* why) {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (trajectory.arm < 0 || trajectory.arm >= model.ArmCount())
    return fail("no arm " + std::to_string(trajectory.arm));
  const ArmModel& am = model.arm(trajectory.arm);
  const auto& pts = trajectory.points;
  for (size_t k = 0; k < pts.size(); ++k) {
    const std::string where = "waypoint " + std::to_string(k);
    std::string w;
    if (!std::isfinite(pts[k].time)) return fail(where + ": time is not finite");
    if (!model.WithinLimits(trajectory.arm, pts[k].q, &w)) return fail(where + ": " + w);
    if (k == 0) {
      if (pts[0].time != 0) return fail("waypoint 0: time must be 0, is " + Num(pts[0].time));
      continue;
    }
    const double dt = pts[k].time - pts[k - 1].time;
    if (!(dt > 0)) return fail(where + ": time does not increase");
    for (int i = 0; i < 6; ++i) {
      const double v = std::abs(pts[k].q[i] - pts[k - 1].q[i]) / dt;
      // relative slack for the rounding of the times
      if (v > am.limits[i].velocity * (1 + 1e-9)) {
        return fail(where + ": joint '" + am.joint_names[i] + "' at " + Num(v) +
                    " rad/s exceeds its limit " + Num(am.limits[i].velocity) + " rad/s");
      }
    }
  }
  return true;
}

namespace {

/// q of a trajectory at time t (linear between points, held before the first and after the
/// last).
ArmJoints At(const ArmTrajectory& tr, double t) {
  const auto& p = tr.points;
  if (t <= p.front().time) return p.front().q;
  if (t >= p.back().time) return p.back().q;
  const auto it = std::upper_bound(p.begin(), p.end(), t,
                                   [](double v, const JointWaypoint& w) { return v < w.time; });
  const JointWaypoint& b = *it;
  const JointWaypoint& a = *(it - 1);
  const double s = (t - a.time) / (b.time - a.time);
  ArmJoints q;
  for (int i = 0; i < 6; ++i) q[i] = a.q[i] + s * (b.q[i] - a.q[i]);
  return q;
}

}  // namespace

bool CheckDualMotion(const RobotModel& model, const std::vector<ArmTrajectory>& arms,
                     const std::vector<ArmJoints>& start, const CollisionOptions& options,
                     std::string* why) {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  std::string w;
  if (!options.IsValid(&w)) return fail("invalid collision options: " + w);
  if (static_cast<int>(start.size()) != model.ArmCount()) {
    return fail("start: expected " + std::to_string(model.ArmCount()) + " configurations, got " +
                std::to_string(start.size()));
  }
  std::vector<bool> seen(model.ArmCount(), false);
  std::vector<double> times = {0.0};
  for (const ArmTrajectory& tr : arms) {
    if (tr.arm < 0 || tr.arm >= model.ArmCount()) return fail("no arm " + std::to_string(tr.arm));
    const std::string name = "arm '" + model.arm(tr.arm).name + "'";
    if (seen[tr.arm]) return fail(name + " has two trajectories");
    seen[tr.arm] = true;
    if (tr.points.empty()) return fail(name + ": empty trajectory");
    if (tr.points[0].time != 0) return fail(name + ": the first waypoint is not at time 0");
    for (int i = 0; i < 6; ++i) {
      if (std::abs(tr.points[0].q[i] - start[tr.arm][i]) > 1e-6)
        return fail(name + ": the trajectory does not start at the arm's start configuration");
    }
    for (size_t k = 1; k < tr.points.size(); ++k) {
      if (!(tr.points[k].time > tr.points[k - 1].time))
        return fail(name + ": waypoint " + std::to_string(k) + ": time does not increase");
      times.push_back(tr.points[k].time);
    }
  }
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  auto state = [&](double t) {
    std::vector<ArmJoints> q = start;
    for (const ArmTrajectory& tr : arms) q[tr.arm] = At(tr, t);
    return q;
  };
  std::vector<ArmJoints> prev = state(0.0);
  if (InCollision(model, prev, options, &w)) return fail("t = 0 s: " + w);
  for (size_t k = 1; k < times.size(); ++k) {
    const std::vector<ArmJoints> end = state(times[k]);
    double big = 0;
    for (size_t a = 0; a < end.size(); ++a)
      for (int i = 0; i < 6; ++i) big = std::max(big, std::abs(end[a][i] - prev[a][i]));
    const int n = std::max(1, static_cast<int>(std::ceil(big / kCheckStep)));
    for (int j = 1; j <= n; ++j) {
      const double t = times[k - 1] + (times[k] - times[k - 1]) * j / n;
      if (InCollision(model, state(t), options, &w))
        return fail("t = " + Num(t) + " s of " + Num(times.back()) + " s: " + w);
    }
    prev = end;
  }
  return true;
}

}  // namespace cb::robot
