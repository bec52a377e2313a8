#include "policies/grasping/grasping_policy.h"

#include "cell/error.h"

namespace cb::policies {
namespace {

using nlohmann::json;

json Vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json PoseJson(const Eigen::Isometry3d& p) {
  const Eigen::Quaterniond q(p.linear());
  return {{"position", Vec(p.translation())},
          {"quaternion_wxyz", json::array({q.w(), q.x(), q.y(), q.z()})}};
}

json Joints(const ArmJoints& q) { return json(std::vector<double>(q.begin(), q.end())); }

}  // namespace

bool GraspingPolicyOptions::IsValid(std::string* why) const {
  if (max_attempts < 1 || max_attempts > 100) {
    if (why) *why = "max_attempts must be in [1, 100]";
    return false;
  }
  return planner.IsValid(why);
}

GraspingPolicy::GraspingPolicy(const GraspingPolicyOptions& options) : options_(options) {
  std::string why;
  if (!options_.IsValid(&why)) throw Error("grasping policy: " + why);
}

void GraspingPolicy::Reset() {
  step_ = Step::kPlan;
  attempt_ = 0;
  arm_ = -1;
  held_ = false;
  failed_points_.clear();
}

bool GraspingPolicy::Touch(const std::vector<Outcome>& outcomes) const {
  if (outcomes.empty() || !outcomes.back().ok()) return false;
  const Outcome& o = outcomes.back();
  return arm_ >= 0 && arm_ < static_cast<int>(o.touch.size()) && o.touch[arm_];
}

json GraspingPolicy::Judge(const std::vector<Outcome>& outcomes) {
  if (step_ == Step::kAfterClose) {
    held_ = Touch(outcomes);
    return {{"touch_after_close", held_}};
  }
  if (step_ == Step::kAfterLift) return {{"touch_after_hold", Touch(outcomes)}};
  return json::object();
}

Decision GraspingPolicy::Plan(const Observation& obs) {
  Decision d;
  const GraspStrategy strategy = StrategyForAttempt(attempt_, options_.first_strategy);
  const perception::Parse& parse = *obs.parse;
  d.details = {{"step", "plan"},
               {"attempt", attempt_ + 1},
               {"strategy", GraspStrategyName(strategy)},
               {"n_wrinkles", parse.wrinkles.size()},
               {"n_candidates", parse.grasps.size()}};
  if (!obs.model) {
    d.halt = HaltReason::kNoRobot;
    d.why = "the cell has no arms";
    return d;
  }
  const GraspPlan plan = PlanGrasp(*obs.model, obs.robot, parse.grasps, obs.frame->camera,
                                   strategy, options_.planner, failed_points_);
  json skips = json::array();
  for (const auto& s : plan.skips)
    skips.push_back({{"candidate", s.candidate}, {"arm", s.arm}, {"reason", s.reason}});
  d.details["skips"] = skips;
  d.details["planned"] = plan.planned;
  if (!plan.ok) {
    // nothing to grasp in this view: re-capturing the unchanged cloth would see the same
    d.halt = parse.grasps.empty() ? HaltReason::kNoCandidates : HaltReason::kNoPlannableCandidate;
    d.why = plan.why;
    return d;
  }
  const perception::GraspCandidate& c = parse.grasps[plan.candidate];
  arm_ = plan.arm;
  point_ = plan.poses.point;
  d.details["arm"] = plan.arm;
  d.details["candidate"] = {{"index", plan.candidate},
                            {"rank", plan.rank},
                            {"height_rank", c.height_rank},
                            {"flatness_rank", c.flatness_rank},
                            {"px", json::array({c.px.x(), c.px.y()})},
                            {"point", Vec(plan.poses.point)},
                            {"normal", Vec(plan.poses.normal)},
                            {"normal_replaced", plan.poses.normal_replaced},
                            {"gripper_rotation", c.gripper_rotation},
                            {"height", c.height},
                            {"width", c.width},
                            {"flatness", c.flatness}};
  d.details["poses"] = {{"before", PoseJson(plan.poses.before)},
                        {"after", PoseJson(plan.poses.after)},
                        {"depth", plan.poses.depth},
                        {"q_before", Joints(plan.q_before)},
                        {"q_after", Joints(plan.q_after)},
                        {"approach_joint_move", plan.approach_joint_move}};
  d.kind = "approach";
  d.actions.push_back(plan.approach);
  d.observe_next = false;
  d.stop_on_refusal = false;  // a refused approach is a failed attempt: retreat, try again
  step_ = Step::kClose;
  return d;
}

Decision GraspingPolicy::Retreat(const Observation& obs, json details) {
  // release (if anything is held), rise, go home; the cloth settles before the next capture
  failed_points_.push_back(point_);
  Decision d;
  d.details = std::move(details);
  d.details["step"] = "retreat";
  d.details["attempt"] = attempt_ + 1;
  const PlannedMotion back = PlanReleaseAndRetreat(*obs.model, obs.robot, arm_, options_.planner);
  if (!back.ok) {
    // the arm could not go home: the next capture would see it over the cloth
    d.halt = HaltReason::kRetreatFailed;
    d.why = back.why;
    return d;
  }
  d.kind = "retreat";
  d.actions.push_back(back.motion);
  d.stop_on_refusal = false;
  // the next attempt needs a new frame; after the last one there is none to take
  d.observe_next = attempt_ + 1 < options_.max_attempts;
  step_ = Step::kAfterRetreat;
  return d;
}

Decision GraspingPolicy::Decide(const Observation& obs) {
  Decision d;
  switch (step_) {
    case Step::kPlan:
      if (!obs.may_act) return d;
      return Plan(obs);
    case Step::kClose: {
      if (obs.last_outcomes.empty() || !obs.last_outcomes.back().ok()) {
        held_ = false;
        return Retreat(obs, {{"approach", "not_ok"}});
      }
      d.kind = "close";
      d.details = {{"step", "close"}, {"attempt", attempt_ + 1}};
      d.actions.push_back(
          GripperInPlace(arm_, obs.robot.joints[arm_], GripperCommand::kClose, options_.planner));
      d.observe_next = false;
      d.stop_on_refusal = false;
      step_ = Step::kAfterClose;
      return d;
    }
    case Step::kAfterClose: {
      if (!held_) return Retreat(obs, json::object());
      const PlannedMotion lift = PlanLift(*obs.model, obs.robot, arm_, options_.planner);
      if (!lift.ok) return Retreat(obs, {{"lift", {{"status", "not_planned"}, {"reason", lift.why}}}});
      d.kind = "lift";
      d.details = {{"step", "lift"}, {"attempt", attempt_ + 1}};
      d.actions.push_back(lift.motion);
      d.observe_next = false;
      d.stop_on_refusal = false;
      step_ = Step::kAfterLift;
      return d;
    }
    case Step::kAfterLift:
      if (Touch(obs.last_outcomes)) {
        d.halt = HaltReason::kSuccess;
        d.why = "the touch signal stayed on through the lift and hold";
        d.details = {{"step", "judge"}, {"attempt", attempt_ + 1}};
        return d;
      }
      return Retreat(obs, json::object());
    case Step::kAfterRetreat:
      if (obs.last_outcomes.empty() || !obs.last_outcomes.back().ok()) {
        d.halt = HaltReason::kRetreatFailed;
        d.why = obs.last_outcomes.empty() ? "retreat not executed" : obs.last_outcomes.back().reason;
        return d;
      }
      ++attempt_;
      step_ = Step::kPlan;
      if (attempt_ >= options_.max_attempts) {
        d.halt = HaltReason::kMaxAttempts;
        d.why = "every attempt failed";
        return d;
      }
      if (!obs.may_act) return d;
      return Plan(obs);
  }
  return d;
}

}  // namespace cb::policies
