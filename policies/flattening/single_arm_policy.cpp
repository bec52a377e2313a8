#include "policies/flattening/single_arm_policy.h"

#include <cmath>

#include "cell/error.h"

namespace cb::policies {

bool SingleArmPolicyOptions::IsValid(std::string* why) const {
  if (flatness_target && !std::isfinite(*flatness_target)) {
    if (why) *why = "flatness_target must be finite";
    return false;
  }
  return pull.IsValid(why);
}

SingleArmPullPolicy::SingleArmPullPolicy(const SingleArmPolicyOptions& options)
    : options_(options) {
  std::string why;
  if (!options_.IsValid(&why)) throw Error("single-arm policy: " + why);
}

Decision SingleArmPullPolicy::Decide(const Observation& obs) {
  Decision d;
  last_ = {};
  const perception::Parse& parse = *obs.parse;
  if (parse.wrinkles.empty()) {
    d.halt = HaltReason::kNoWrinkle;
    d.why = "no wrinkle detected";
    return d;
  }
  if (options_.flatness_target && parse.flatness.global_percent >= *options_.flatness_target) {
    d.halt = HaltReason::kTarget;
    d.why = "global flatness reached the target";
    return d;
  }
  if (!obs.may_act) return d;
  last_ = DecideSingleArmPull(*obs.frame, parse.wrinkles, options_.pull);
  if (!last_.pull) {
    d.halt = HaltReason::kNoAction;
    d.why = last_.why_none;
    return d;
  }
  d.kind = "pull";
  d.actions.emplace_back(std::in_place_type<PullAction>, *last_.pull);
  d.details = {{"wrinkle_index", last_.wrinkle_index},
               {"wrinkle_score", last_.wrinkle_score},
               {"grasp_px", {last_.border_px.x(), last_.border_px.y()}},
               {"wrinkle_centre_px", {last_.centre_px.x(), last_.centre_px.y()}}};
  return d;
}

}  // namespace cb::policies
