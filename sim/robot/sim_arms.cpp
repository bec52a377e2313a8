#include "sim/robot/sim_arms.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "cell/error.h"
#include "robot/trajectory.h"
#include "sim/robot/robot_mesh.h"

namespace cb::sim {
namespace {

using Clock = std::chrono::steady_clock;

bool Fail(std::string* why, const std::string& m) {
  if (why) *why = m;
  return false;
}

std::string Num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

// Steps of length dt that cover `duration` (a duration that is a whole number of steps up to
// rounding is not rounded up by one).
int StepsFor(double duration, double dt) {
  return duration > 0 ? static_cast<int>(std::ceil(duration / dt - 1e-9)) : 0;
}

}  // namespace

bool SimRobotOptions::IsValid(std::string* why) const {
  if (!gripper.IsValid(why)) return false;
  if (!collision.IsValid(why)) return false;
  if (!(std::isfinite(start_tolerance) && start_tolerance > 0))
    return Fail(why, "robot options: start_tolerance must be positive");
  if (!(std::isfinite(table_tolerance) && table_tolerance >= 0))
    return Fail(why, "robot options: table_tolerance must be >= 0");
  if (!(std::isfinite(freeze_speed) && freeze_speed >= 0))
    return Fail(why, "robot options: freeze_speed must be >= 0");
  return true;
}

ArmJoints JointsAt(const ArmTrajectory& tr, double t) {
  const std::vector<JointWaypoint>& p = tr.points;
  if (p.empty()) return {};
  if (t <= p.front().time) return p.front().q;
  if (t >= p.back().time) return p.back().q;
  size_t i = 0;
  while (i + 1 < p.size() && p[i + 1].time <= t) ++i;
  const double s = (t - p[i].time) / (p[i + 1].time - p[i].time);
  ArmJoints q{};
  for (size_t j = 0; j < q.size(); ++j) q[j] = p[i].q[j] + s * (p[i + 1].q[j] - p[i].q[j]);
  return q;
}

SimArms::SimArms(robot::RobotModel model, const SimRobotOptions& options,
                 const ClothWorldOptions& world_options)
    : model_(std::move(model)), options_(options) {
  options_.collision.table_size_x = world_options.table_size_x;
  options_.collision.table_size_y = world_options.table_size_y;
  std::string why;
  if (!options_.IsValid(&why)) throw Error("sim arms: " + why);
  if (model_.ArmCount() > ClothWorld::kMaxHands)
    throw Error("sim arms: the robot has " + std::to_string(model_.ArmCount()) +
                " arms; the cloth world has " + std::to_string(ClothWorld::kMaxHands) + " hands");
  arms_.resize(model_.ArmCount());
  for (int a = 0; a < model_.ArmCount(); ++a) {
    arms_[a].q = model_.arm(a).home;
    arms_[a].opening = model_.gripper().max_opening;
  }
}

RobotState SimArms::State() const {
  RobotState s;
  for (const Arm& a : arms_) {
    s.joints.push_back(a.q);
    s.opening.push_back(a.opening);
    s.touch.push_back(a.touch);
  }
  return s;
}

std::vector<bool> SimArms::Touch() const {
  std::vector<bool> t;
  for (const Arm& a : arms_) t.push_back(a.touch);
  return t;
}

Eigen::Isometry3d SimArms::Tool0(int arm) const {
  return model_.ForwardKinematics(arm, arms_.at(arm).q);
}

const std::vector<Eigen::Vector3d>& SimArms::HeldOffsets(int arm) const {
  return arms_.at(arm).offsets;
}

bool SimArms::Holding() const {
  return std::any_of(arms_.begin(), arms_.end(), [](const Arm& a) { return a.touch; });
}

void SimArms::Sync(const ClothWorld& world) {
  for (int a = 0; a < ArmCount(); ++a) {
    Arm& arm = arms_[a];
    if (arm.offsets.size() != world.HeldNodes(a).size()) {
      arm.offsets.clear();
      arm.nodes.clear();
      arm.touch = false;
    }
  }
}

void SimArms::DropSlipped(ClothWorld* world) {
  for (int a = 0; a < ArmCount(); ++a) {
    Arm& arm = arms_[a];
    const std::vector<int>& held = world->HeldNodes(a);
    if (arm.nodes.size() == held.size()) continue;
    // the world removes slipped nodes and keeps the order of the others
    std::vector<Eigen::Vector3d> offsets;
    std::vector<int> nodes;
    size_t j = 0;
    for (size_t i = 0; i < arm.nodes.size() && j < held.size(); ++i)
      if (arm.nodes[i] == held[j]) {
        offsets.push_back(arm.offsets[i]);
        nodes.push_back(held[j++]);
      }
    arm.offsets.swap(offsets);
    arm.nodes.swap(nodes);
    // fewer than min_touch_nodes is no pinch (as when closing): the rest slides out too and
    // touch ends; the fingers keep their opening until commanded
    if (static_cast<int>(arm.nodes.size()) < options_.gripper.min_touch_nodes) {
      world->ReleaseHand(a);
      arm.offsets.clear();
      arm.nodes.clear();
    }
    arm.touch = !arm.nodes.empty();
  }
}

TriangleMesh SimArms::Mesh(const Eigen::Vector3d& camera_centre, double camera_margin) const {
  const RobotState s = State();
  return RobotMesh(model_, s.joints, s.opening, camera_centre, camera_margin);
}

bool SimArms::CheckSample(const std::vector<ArmJoints>& q, const std::string& where,
                          std::string* why) const {
  const double hx = 0.5 * options_.collision.table_size_x;
  const double hy = 0.5 * options_.collision.table_size_y;
  for (int a = 0; a < ArmCount(); ++a) {
    const Eigen::Isometry3d tool = model_.ForwardKinematics(a, q[a]);
    // fingertips may touch the table top, not pass it (checked at the open width: the widest)
    for (const Eigen::Vector3d& c :
         FingertipCorners(tool, model_.gripper().max_opening, model_.gripper())) {
      if (std::abs(c.x()) <= hx && std::abs(c.y()) <= hy && c.z() < -options_.table_tolerance)
        return Fail(why, "robot_motion: arm " + std::to_string(a) + " " + where +
                             ": a fingertip is " + Num(-c.z()) +
                             " m below the table top (planned collision with the table)");
    }
  }
  std::string w;
  if (robot::InCollision(model_, q, options_.collision, &w))
    return Fail(why, "robot_motion: collision " + where + ": " + w);
  return true;
}

bool SimArms::Validate(const RobotMotionAction& motion, double dt, std::string* why) const {
  if (arms_.empty()) return Fail(why, "robot_motion: this cell has no arms");
  std::string w;
  if (!ValidateAction(Action(motion), &w)) return Fail(why, w);
  for (const ArmTrajectory& t : motion.arms) {
    const std::string arm = "robot_motion: arm " + std::to_string(t.arm);
    if (t.arm < 0 || t.arm >= ArmCount())
      return Fail(why,
                  arm + ": out of range (the robot has " + std::to_string(ArmCount()) + " arms)");
    const ArmJoints& now = arms_[t.arm].q;
    for (size_t j = 0; j < now.size(); ++j) {
      const double d = std::abs(t.points.front().q[j] - now[j]);
      if (!(d <= options_.start_tolerance))
        return Fail(why, arm +
                             ": the first waypoint is not the arm's current configuration "
                             "(joint " +
                             std::to_string(j) + " differs by " + Num(d) + " rad)");
    }
    for (size_t k = 0; k < t.points.size(); ++k)
      if (!model_.WithinLimits(t.arm, t.points[k].q, &w))
        return Fail(why,
                    arm + ": waypoint " + std::to_string(k) + " leaves the joint limits: " + w);
    if (!robot::WithinVelocityLimits(model_, t, &w))
      return Fail(why, arm + ": exceeds the velocity limits: " + w);
  }

  // every arm on the common time line: the moving ones along their paths, the others still
  std::vector<ArmTrajectory> all(ArmCount());
  for (int a = 0; a < ArmCount(); ++a) {
    all[a].arm = a;
    all[a].points = {JointWaypoint{0.0, arms_[a].q, GripperCommand::kNone}};
  }
  double end = 0;
  std::vector<double> times = {0.0};
  for (const ArmTrajectory& t : motion.arms) {
    all[t.arm] = t;
    end = std::max(end, t.points.back().time);
    for (const JointWaypoint& p : t.points) times.push_back(p.time);
  }
  // the states the simulation visits (one per step) and the waypoints themselves
  const int steps = StepsFor(end, dt);
  for (int k = 1; k <= steps; ++k) times.push_back(k * dt);
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  std::vector<ArmJoints> q(ArmCount());
  for (double t : times) {
    for (int a = 0; a < ArmCount(); ++a) q[a] = JointsAt(all[a], t);
    if (!CheckSample(q, "at t = " + Num(t) + " s", why)) return false;
  }
  return true;
}

void SimArms::Place(ClothWorld* world, int a, const ArmJoints& q) {
  if (a < 0 || a >= ArmCount())
    throw Error("sim arms: arm " + std::to_string(a) + " out of range (the robot has " +
                std::to_string(ArmCount()) + " arms)");
  std::string w;
  if (!model_.WithinLimits(a, q, &w)) throw Error("sim arms: arm " + std::to_string(a) + ": " + w);
  Open(world, a);
  arms_[a].q = q;
}

void SimArms::Open(ClothWorld* world, int a) {
  world->ReleaseHand(a);
  arms_[a].offsets.clear();
  arms_[a].nodes.clear();
  arms_[a].touch = false;
  arms_[a].opening = model_.gripper().max_opening;
}

void SimArms::Close(ClothWorld* world, int a) {
  Arm& arm = arms_[a];
  if (arm.touch) return;  // already closed on cloth: keeps what it holds
  const Eigen::Isometry3d tool = Tool0(a);
  const std::vector<int> inside = NodesBetweenFingers(world->NodePositions(), tool, arm.opening,
                                                      model_.gripper(), options_.gripper);
  arm.offsets.clear();
  arm.nodes.clear();
  arm.touch = false;
  arm.opening = 0;  // closes fully unless it meets cloth
  if (static_cast<int>(inside.size()) < options_.gripper.min_touch_nodes) return;
  const int held = world->HoldNodes(a, inside);
  if (held < options_.gripper.min_touch_nodes) {  // the rest belongs to the other gripper
    world->ReleaseHand(a);
    return;
  }
  const std::vector<Eigen::Vector3f> p = world->NodePositions();
  const Eigen::Isometry3d inv = tool.inverse();
  double half = 0;
  for (int k : world->HeldNodes(a)) {
    arm.offsets.push_back(inv * p[k].cast<double>());
    arm.nodes.push_back(k);
    half = std::max(half, std::abs(arm.offsets.back().x()));
  }
  arm.touch = true;
  // the fingers stop at the outermost held node (the cloth is not squeezed together)
  arm.opening = std::min(2 * half, model_.gripper().max_opening);
}

void SimArms::Apply(ClothWorld* world, int arm, GripperCommand command) {
  if (command == GripperCommand::kClose) Close(world, arm);
  if (command == GripperCommand::kOpen) Open(world, arm);
}

Outcome SimArms::Execute(ClothWorld* world, const RobotMotionAction& motion,
                         const SettleOptions& settle) {
  const auto wall0 = Clock::now();
  Sync(*world);
  const double t0 = world->Time();
  const double dt = world->options().time_step;
  ClothHealth health = world->Health();
  Outcome out;
  std::string why;
  if (!health.ok) {
    out = Outcome::Failed(health.reason);
  } else if (!Validate(motion, dt, &why)) {
    out = Outcome::Refused(why);
  } else {
    std::vector<const ArmTrajectory*> traj(ArmCount(), nullptr);
    double end = 0;
    for (const ArmTrajectory& t : motion.arms) {
      traj[t.arm] = &t;
      end = std::max(end, t.points.back().time);
    }
    std::vector<size_t> next(ArmCount(), 0);
    // gripper commands of the waypoints reached by time t (1 ns slack for k * dt rounding)
    auto apply_reached = [&](double t) {
      for (int a = 0; a < ArmCount(); ++a) {
        if (!traj[a]) continue;
        const std::vector<JointWaypoint>& p = traj[a]->points;
        while (next[a] < p.size() && p[next[a]].time <= t + 1e-9)
          Apply(world, a, p[next[a]++].gripper);
      }
    };
    // held nodes go where tool0 will be after the step
    auto drive = [&]() {
      for (int a = 0; a < ArmCount(); ++a) {
        const Arm& arm = arms_[a];
        if (arm.offsets.empty()) continue;
        const Eigen::Isometry3d tool = Tool0(a);
        std::vector<Eigen::Vector3f> targets;
        targets.reserve(arm.offsets.size());
        for (const Eigen::Vector3d& o : arm.offsets) targets.push_back((tool * o).cast<float>());
        world->MoveHeldNodesTo(a, targets);
      }
    };
    // friction-limited grips (ClothWorldOptions::grip_normal_force): slipped nodes leave the
    // arm's hold; the Outcome counts them and notes a lost grasp
    std::vector<int> slipped(ArmCount(), 0);
    auto note_slips = [&]() {
      std::vector<size_t> before(ArmCount());
      bool any = false;
      for (int a = 0; a < ArmCount(); ++a) {
        before[a] = arms_[a].nodes.size();
        any = any || before[a] != world->HeldNodes(a).size();
      }
      if (!any) return;
      DropSlipped(world);  // also lets go of a remainder too small to pinch
      for (int a = 0; a < ArmCount(); ++a) {
        slipped[a] += static_cast<int>(before[a] - arms_[a].nodes.size());
        if (before[a] > 0 && arms_[a].nodes.empty()) out.grasp_lost = true;
      }
    };
    apply_reached(0.0);
    // a resting cloth that nothing holds is not stepped (SimRobotOptions::freeze_speed)
    auto frozen = [&]() {
      return options_.freeze_speed > 0 && !world->Holding() &&
             world->MaxNodeSpeed() < options_.freeze_speed;
    };
    const int steps = StepsFor(end, dt);
    for (int k = 1; k <= steps && health.ok; ++k) {
      const double t = k * dt;
      for (int a = 0; a < ArmCount(); ++a)
        if (traj[a]) arms_[a].q = JointsAt(*traj[a], t);
      if (frozen()) {
        world->AdvanceClock(1);
      } else {
        drive();
        health = world->Step(1);
        note_slips();
      }
      if (health.ok) apply_reached(t);
    }
    const int hold = StepsFor(motion.hold_time, dt);
    for (int k = 0; k < hold && health.ok; ++k) {
      drive();
      health = world->Step(1);
      note_slips();
    }
    if (health.ok && motion.settle_after) out.settle = world->Settle(settle, &health);
    if (!health.ok) out = Outcome::Failed(health.reason);
    for (int n : slipped) out.slipped_nodes += n;
  }
  out.action_time = world->Time() - t0;
  out.touch = Touch();
  out.wall_time = std::chrono::duration<double>(Clock::now() - wall0).count();
  return out;
}

}  // namespace cb::sim
