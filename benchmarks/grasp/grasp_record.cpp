#include "benchmarks/grasp/grasp_record.h"

#include <cmath>
#include <limits>

namespace cb::bench {
namespace {

int IntOr(const nlohmann::json& j, const char* key, int fallback) {
  return j.contains(key) && j[key].is_number_integer() ? j[key].get<int>() : fallback;
}

}  // namespace

std::vector<GraspAttempt> GraspAttempts(const EpisodeRecord& r, double success_height) {
  std::vector<GraspAttempt> out;
  for (const IterationRecord& it : r.iterations) {
    const nlohmann::json& d = it.decision.details;
    const std::string step = d.value("step", "");
    const int attempt = IntOr(d, "attempt", 0);
    if (step == "plan") {
      GraspAttempt a;
      a.attempt = attempt;
      a.strategy = d.value("strategy", "");
      a.n_candidates = IntOr(d, "n_candidates", 0);
      a.planned = IntOr(d, "planned", 0);
      if (d.contains("skips") && d["skips"].is_array())
        for (const auto& s : d["skips"]) a.skip_reasons.push_back(s.value("reason", ""));
      a.executed = !it.actions.empty();
      a.arm = IntOr(d, "arm", -1);
      a.held_min_z = std::numeric_limits<double>::quiet_NaN();
      a.timings_ms["capture"] = it.timings.capture_ms;
      a.timings_ms["parse"] = it.timings.parse_ms;
      a.timings_ms["plan"] = it.timings.decide_ms;
      out.push_back(a);
      continue;
    }
    if (out.empty() || out.back().attempt != attempt) continue;
    GraspAttempt& a = out.back();
    if (step == "close") {
      a.touch_after_close = it.judgement.value("touch_after_close", false);
      if (!it.actions.empty() && it.actions[0].held && a.arm >= 0 &&
          a.arm < static_cast<int>(it.actions[0].held->held_nodes.size()))
        a.held_nodes = it.actions[0].held->held_nodes[a.arm];
    } else if (step == "lift") {
      a.touch_after_hold = it.judgement.value("touch_after_hold", false);
      const bool judged = !it.actions.empty() && it.actions[0].held && a.arm >= 0 &&
                          a.arm < static_cast<int>(it.actions[0].held->held_min_z.size());
      if (judged) a.held_min_z = it.actions[0].held->held_min_z[a.arm];
      // the referee: touch through the hold and, with ground truth, the height
      a.success = a.touch_after_hold &&
                  (!judged || (std::isfinite(a.held_min_z) && a.held_min_z >= success_height));
    } else if (step == "retreat") {
      a.timings_ms["retreat_plan"] = it.timings.decide_ms;
    }
  }
  return out;
}

nlohmann::json GraspResult(const EpisodeRecord& r, double success_height) {
  const std::vector<GraspAttempt> attempts = GraspAttempts(r, success_height);
  int success_attempt = 0, executed = 0, refusals = 0;
  for (const auto& a : attempts) {
    executed += a.executed;
    refusals += static_cast<int>(a.skip_reasons.size());
    if (a.success && success_attempt == 0) success_attempt = a.attempt;
  }
  return {{"success", success_attempt > 0},
          {"first_attempt_success", success_attempt == 1},
          {"attempts_to_success",
           success_attempt > 0 ? nlohmann::json(success_attempt) : nlohmann::json(nullptr)},
          {"n_attempts", executed},
          {"planner_refusals", refusals}};
}

}  // namespace cb::bench
