#include "cell/cell.h"

#include <cmath>

#include "cell/error.h"

namespace cb {

std::string ActionKind(const Action& action) {
  struct Visitor {
    std::string operator()(const PullAction&) const { return "pull"; }
    std::string operator()(const GraspLiftDropAction&) const { return "grasp_lift_drop"; }
    std::string operator()(const SettleAction&) const { return "settle"; }
    std::string operator()(const RobotMotionAction&) const { return "robot_motion"; }
  };
  return std::visit(Visitor{}, action);
}

const char* ToString(OutcomeStatus status) {
  switch (status) {
    case OutcomeStatus::kOk: return "ok";
    case OutcomeStatus::kRefused: return "refused";
    case OutcomeStatus::kFailed: return "failed";
  }
  return "unknown";
}

namespace {

bool Fail(std::string* why, const std::string& m) {
  if (why) *why = m;
  return false;
}

bool Positive(double v) { return std::isfinite(v) && v > 0; }

}  // namespace

bool ValidateAction(const Action& action, std::string* why) {
  if (const auto* p = std::get_if<PullAction>(&action)) {
    if (!p->grasp_point.allFinite()) return Fail(why, "pull: grasp_point must be finite");
    if (!p->displacement.allFinite()) return Fail(why, "pull: displacement must be finite");
    if (!Positive(p->speed)) return Fail(why, "pull: speed must be positive");
    if (!Positive(p->grasp_radius)) return Fail(why, "pull: grasp_radius must be positive");
  } else if (const auto* g = std::get_if<GraspLiftDropAction>(&action)) {
    if (!g->grasp_point.allFinite()) return Fail(why, "grasp_lift_drop: grasp_point must be finite");
    if (!g->sideways.allFinite()) return Fail(why, "grasp_lift_drop: sideways must be finite");
    if (!Positive(g->speed)) return Fail(why, "grasp_lift_drop: speed must be positive");
    if (!Positive(g->grasp_radius)) return Fail(why, "grasp_lift_drop: grasp_radius must be positive");
    if (!(std::isfinite(g->lift_height) && g->lift_height >= 0))
      return Fail(why, "grasp_lift_drop: lift_height must be >= 0");
  } else if (const auto* s = std::get_if<SettleAction>(&action)) {
    if (!Positive(s->max_time)) return Fail(why, "settle: max_time must be positive");
  } else if (const auto* r = std::get_if<RobotMotionAction>(&action)) {
    if (r->arms.empty()) return Fail(why, "robot_motion: no arm moves");
    if (!(std::isfinite(r->hold_time) && r->hold_time >= 0))
      return Fail(why, "robot_motion: hold_time must be >= 0");
    for (size_t a = 0; a < r->arms.size(); ++a) {
      const ArmTrajectory& t = r->arms[a];
      const std::string arm = "robot_motion: arm " + std::to_string(t.arm);
      if (t.arm < 0) return Fail(why, arm + ": arm index must be >= 0");
      for (size_t b = 0; b < a; ++b)
        if (r->arms[b].arm == t.arm) return Fail(why, arm + ": appears twice");
      if (t.points.empty()) return Fail(why, arm + ": no waypoints");
      if (t.points.front().time != 0.0) return Fail(why, arm + ": first waypoint time must be 0");
      for (size_t k = 0; k < t.points.size(); ++k) {
        const JointWaypoint& p = t.points[k];
        for (double q : p.q)
          if (!std::isfinite(q))
            return Fail(why, arm + ": waypoint " + std::to_string(k) + " has a non-finite joint");
        if (!std::isfinite(p.time) || (k > 0 && !(p.time > t.points[k - 1].time)))
          return Fail(why, arm + ": waypoint times must increase strictly (waypoint " +
                               std::to_string(k) + ")");
      }
    }
  }
  return true;
}

Outcome Cell::Execute(const Action& action) {
  std::string why;
  if (!ValidateAction(action, &why)) {
    Outcome refused = Outcome::Refused(why);
    refused.touch = Robot().touch;  // nothing moved: the grippers feel what they felt
    return refused;
  }
  return DoExecute(action);
}

Frame DepthSensor::Capture() {
  Frame f = DoCapture();
  std::string why;
  if (!f.IsValid(&why)) throw Error("depth sensor produced an invalid frame: " + why);
  return f;
}

}  // namespace cb
