#include "policies/dual_arm/dual_arm_flattening_policy.h"

#include <algorithm>
#include <cmath>

#include "cell/error.h"

namespace cb::policies {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

nlohmann::json V2(const Eigen::Vector2d& v) { return {v.x(), v.y()}; }
nlohmann::json V3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json ExplorationJson(const PoseExplorationResult& r) {
  return {{"ok", r.ok},
          {"ideal", r.ideal},
          {"left_deg", r.left * kRadToDeg},
          {"right_deg", r.right * kRadToDeg},
          {"error", r.error},
          {"evaluations", r.evaluations}};
}

}  // namespace

nlohmann::json DualArmDecisionJson(const DualArmDecision& d,
                                   const std::vector<perception::Wrinkle>& wrinkles) {
  nlohmann::json j = {{"kind", d.kind},
                      {"halt", d.halt},
                      {"why", d.why},
                      {"max_flattening_distance", d.max_distance}};
  if (d.wrinkle_index >= 0 && d.wrinkle_index < static_cast<int>(wrinkles.size())) {
    const auto& w = wrinkles[d.wrinkle_index];
    j["wrinkle"] = {{"index", d.wrinkle_index},
                    {"volume", w.volume},
                    {"length", w.length},
                    {"mean_height", w.mean_height},
                    {"mean_width", w.mean_width},
                    {"flattening_distance", w.flattening_distance},
                    {"triplets", w.triplets.size()}};
  }
  if (d.geometry.ok) {
    const auto& a = d.geometry.axis;
    j["wrinkle"]["centre_px"] = V2(a.centre_px);
    j["wrinkle"]["direction_px"] = V2(a.axis_px);
    // the wrinkle's angle from the robot's view: image right = world +x, image up = world +y
    j["wrinkle"]["angle_deg"] = std::atan2(-a.axis_px.y(), a.axis_px.x()) * kRadToDeg;
    j["pull_dir_px"] = V2(d.geometry.pull_dir_px);
  }
  auto params = [](const FlatteningParameters& p) {
    return nlohmann::json{{"grasp_px", V2(p.grasp_px)},
                          {"grasp_point", V3(p.grasp_point)},
                          {"grasp_dir", V2(p.grasp_dir)},
                          {"pull_dir", V2(p.pull_dir)},
                          {"distance", p.distance}};
  };
  nlohmann::json dual = nlohmann::json::array();
  for (const auto& p : d.dual_params) dual.push_back(p ? params(*p) : nlohmann::json());
  j["dual_params"] = dual;
  j["single_params"] = d.single_params ? params(*d.single_params) : nlohmann::json();
  j["single_arm"] = d.single_arm;
  j["dual_planned"] = d.dual_planned;
  j["dual_assignment"] = d.dual_assignment;
  j["exploration"] = ExplorationJson(d.exploration);
  j["single_exploration"] = ExplorationJson(d.single_exploration);
  j["arms"] = d.arms;
  nlohmann::json offs = nlohmann::json::array();
  for (double o : d.offsets) offs.push_back(o * kRadToDeg);
  j["offsets_deg"] = offs;
  nlohmann::json refusals = nlohmann::json::array();
  for (const auto& r : d.refusals) {
    nlohmann::json ro = nlohmann::json::array();
    for (double o : r.offsets) ro.push_back(o * kRadToDeg);
    refusals.push_back({{"arms", r.arms}, {"offsets_deg", ro}, {"why", r.why}});
  }
  j["refusals"] = refusals;
  nlohmann::json poses = nlohmann::json::array();
  for (const auto& arm_poses : d.poses) {
    nlohmann::json one = nlohmann::json::array();
    for (const auto& w : arm_poses) one.push_back(V3(w.pose.translation()));
    poses.push_back(one);
  }
  j["pose_positions"] = poses;
  return j;
}

DualArmFlatteningPolicy::DualArmFlatteningPolicy(const DualArmOptions& options)
    : options_(options) {
  std::string why;
  if (!options_.IsValid(&why)) throw Error("dual-arm policy: " + why);
}

std::string DualArmFlatteningPolicy::Name() const {
  return options_.mode == DualArmMode::kDual ? "dual-arm" : "single-arm";
}

void DualArmFlatteningPolicy::Reset() {
  last_ = {};
  missed_ = 0;
}

Decision DualArmFlatteningPolicy::Decide(const Observation& obs) {
  Decision out;
  last_ = {};
  const std::vector<perception::Wrinkle>& wrinkles = obs.parse->wrinkles;
  if (wrinkles.empty()) {
    out.halt = HaltReason::kNoWrinkle;
    out.why = "no wrinkle detected";
    return out;
  }
  if (IsFlat(wrinkles, options_.halt_distance)) {
    out.halt = HaltReason::kFlat;
    out.why = "every flattening distance is below the halting distance";
    return out;
  }
  if (!obs.may_act) return out;
  if (!obs.model) {
    out.halt = HaltReason::kNoRobot;
    out.why = "the cell has no arms";
    return out;
  }
  DualArmOptions policy = options_;
  policy.wrinkle_rank += missed_;  // after missed grasps, the next wrinkle by volume
  last_ = DecideDualArm(*obs.frame, wrinkles, *obs.model, obs.robot, policy);
  out.details = DualArmDecisionJson(last_, wrinkles);
  out.details["wrinkle_rank"] = policy.wrinkle_rank;
  out.kind = last_.kind;
  out.why = last_.why;
  if (last_.kind == "halt") {
    out.halt = HaltFromName(last_.halt);
    return out;
  }
  out.actions.assign(last_.motions.begin(), last_.motions.end());
  return out;
}

nlohmann::json DualArmFlatteningPolicy::Judge(const std::vector<Outcome>& outcomes) {
  // grasp success: every arm used feels cloth between its fingers after closing (motion 0)
  bool success = !outcomes.empty() && outcomes[0].ok() && !last_.arms.empty();
  if (success)
    for (int arm : last_.arms)
      success = success && arm < static_cast<int>(outcomes[0].touch.size()) && outcomes[0].touch[arm];
  missed_ = success ? 0 : missed_ + 1;
  return {{"grasp_success", success}};
}

}  // namespace cb::policies
