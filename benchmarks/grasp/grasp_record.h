#pragma once
// Reading a grasping episode back (docs/trials_format.md, "Grasping"): its attempts, and the
// referee's verdict (touch through lift and hold, and the held cloth's height where the cell has
// ground truth). No simulator: the reports use it on trials.jsonl alone.

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "benchmarks/episode/episode_record.h"

namespace cb::bench {

/// One attempt of a grasp episode, read back from its iterations.
struct GraspAttempt {
  int attempt = 0;          ///< 1-based
  std::string strategy;     ///< "flatness" or "height"
  int n_candidates = 0;
  int planned = 0;          ///< candidate x arm pairs the planner was asked about
  std::vector<std::string> skip_reasons;
  bool executed = false;    ///< an approach was planned and sent
  int arm = -1;
  bool touch_after_close = false;
  bool touch_after_hold = false;
  int held_nodes = 0;       ///< ground truth after closing (0 without one)
  double held_min_z = 0;    ///< [m] ground truth after the lift (NaN without one / not lifted)
  bool success = false;     ///< the referee's verdict
  std::map<std::string, double> timings_ms;  ///< capture, parse, plan, retreat_plan
};

/// The attempts of a grasp episode with the referee's verdict per attempt (`success_height`).
std::vector<GraspAttempt> GraspAttempts(const EpisodeRecord& record, double success_height);

/// The referee's verdict over a grasp episode, as written into EpisodeRecord::result:
/// success, first_attempt_success, attempts_to_success (null: none), n_attempts (executed),
/// planner_refusals.
nlohmann::json GraspResult(const EpisodeRecord& record, double success_height);

}  // namespace cb::bench
