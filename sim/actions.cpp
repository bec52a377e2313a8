#include "sim/actions.h"

#include <chrono>
#include <cmath>

#include "cell/cell.h"

namespace cb::sim {
namespace {

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Moves the held nodes along `path` at `speed`; false (and `health`) when the cloth broke.
bool MoveAlong(ClothWorld* w, const Eigen::Vector3d& path, double speed, ClothHealth* health) {
  const double len = path.norm();
  if (len <= 0) return true;
  const double dt = w->options().time_step;
  const int steps = static_cast<int>(std::ceil(len / (speed * dt)));
  const Eigen::Vector3d delta = path / steps;
  for (int s = 0; s < steps; ++s) {
    if (!w->Holding()) return true;  // a friction-limited grasp slipped: nothing left to move
    w->MoveGrasped(delta);
    *health = w->Step(1);
    if (!health->ok) return false;
  }
  return true;
}

Outcome Finish(ClothWorld* w, const ActionOptions& o, double t_start, Clock::time_point wall0,
               ClothHealth health, int slipped, bool lost) {
  Outcome out;
  if (health.ok) out.settle = w->Settle(o.settle, &health);
  if (!health.ok) out = Outcome::Failed(health.reason);
  out.slipped_nodes = slipped;
  out.grasp_lost = lost;
  out.action_time = w->Time() - t_start;
  out.wall_time = Since(wall0);
  return out;
}

}  // namespace

bool ActionOptions::IsValid(std::string* why) const {
  if (!settle.IsValid(why)) return false;
  if (!(std::isfinite(pause_before_release) && pause_before_release >= 0)) {
    if (why) *why = "action options: pause_before_release must be >= 0";
    return false;
  }
  return true;
}

Outcome ExecuteGraspLiftDrop(ClothWorld* w, const GraspLiftDropAction& a, const ActionOptions& o) {
  const auto wall0 = Clock::now();
  const double t0 = w->Time();
  ClothHealth health = w->Health();
  if (!health.ok) return Outcome::Failed(health.reason);
  if (w->Grasp(a.grasp_point.head<2>(), a.grasp_radius) == 0)
    return Outcome::Refused("grasp_lift_drop: no cloth within grasp_radius of the grasp point");
  bool ok = MoveAlong(w, Eigen::Vector3d(0, 0, a.lift_height), a.speed, &health) &&
            MoveAlong(w, Eigen::Vector3d(a.sideways.x(), a.sideways.y(), 0), a.speed, &health);
  (void)ok;
  const int slipped = w->SlippedNodes(0);
  const bool lost = w->GraspLost(0);
  w->Release();
  return Finish(w, o, t0, wall0, health, slipped, lost);
}

Outcome ExecutePull(ClothWorld* w, const PullAction& a, const ActionOptions& o) {
  const auto wall0 = Clock::now();
  const double t0 = w->Time();
  ClothHealth health = w->Health();
  if (!health.ok) return Outcome::Failed(health.reason);
  if (w->Grasp(a.grasp_point.head<2>(), a.grasp_radius) == 0)
    return Outcome::Refused("pull: no cloth within grasp_radius of the grasp point");
  if (MoveAlong(w, Eigen::Vector3d(a.displacement.x(), a.displacement.y(), 0), a.speed, &health) &&
      o.pause_before_release > 0)
    health = w->Step(static_cast<int>(std::ceil(o.pause_before_release / w->options().time_step)));
  const int slipped = w->SlippedNodes(0);
  const bool lost = w->GraspLost(0);
  w->Release();
  return Finish(w, o, t0, wall0, health, slipped, lost);
}

Outcome ExecuteSettle(ClothWorld* w, const SettleAction& a, const ActionOptions& o) {
  const auto wall0 = Clock::now();
  const double t0 = w->Time();
  ClothHealth health = w->Health();
  if (!health.ok) return Outcome::Failed(health.reason);
  ActionOptions capped = o;
  capped.settle.max_time = a.max_time;
  return Finish(w, capped, t0, wall0, health, 0, false);
}

Outcome ExecuteAction(ClothWorld* w, const Action& action, const ActionOptions& o) {
  std::string why;
  if (!ValidateAction(action, &why)) return Outcome::Refused(why);
  if (!o.IsValid(&why)) return Outcome::Refused(why);
  if (const auto* p = std::get_if<PullAction>(&action)) return ExecutePull(w, *p, o);
  if (const auto* g = std::get_if<GraspLiftDropAction>(&action))
    return ExecuteGraspLiftDrop(w, *g, o);
  if (std::holds_alternative<RobotMotionAction>(action))
    return Outcome::Refused("robot_motion: this cell has no arms (SimCellOptions::robot)");
  return ExecuteSettle(w, std::get<SettleAction>(action), o);
}

}  // namespace cb::sim
