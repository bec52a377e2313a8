#pragma once
// The dual-arm flattening report (thesis Tables 4.3, 4.4, 4.5), regenerated from a run folder's
// trials.jsonl (and run.json for how it was produced) alone: summary.json, tables.md (the
// thesis's numbers beside ours), trials.csv, iterations.csv, rni.svg (+ PNG when rsvg-convert is
// installed). Definitions (docs/reports.md, "Dual-arm flattening"):
// - RNI of a trial: actions until the halting rule held (every flattening distance < 0.5 cm);
//   a trial that stopped otherwise (no plan, cap, refused, out of view) is censored;
// - dual-arm planning success rate: decisions where Alg. 7 found a planable pair / decisions
//   of dual-mode trials (a decision: an iteration where the policy was asked);
// - grasp success rate: executed actions where every arm used felt cloth after closing /
//   executed actions.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "benchmarks/episode/episode_record.h"

namespace cb::bench {

/// The figures of one trial record.
struct DualArmTrialFigures {
  std::string trial_id, config, group, policy, status, failure, halt;
  int config_index = 0;
  int repeat = 1;
  double angle_deg = 0;
  bool flattened = false;  ///< halted by the 4.6.2 rule
  int actions = 0;         ///< executed actions
  int decisions = 0;       ///< iterations where the policy was asked
  int dual_planned = 0;    ///< of which Alg. 7 found a pair
  int single_actions = 0;  ///< actions by one arm
  int no_plan = 0;         ///< decisions with nothing planable
  int grasps = 0;          ///< executed actions whose grasp motion ran
  int grasp_successes = 0; ///< of which every arm used felt cloth
  double final_global_flatness = 0;  ///< [%] of the last capture (NaN when unknown)
  double wall_time_s = 0;
  std::vector<double> iteration_ms;       ///< wall time of each iteration with an action
  std::vector<double> dual_iteration_ms;  ///< of those by two arms
};

/// Figures of one trial record (benchmarks/episode/episode_record.h; the dual-arm policy's
/// decision details, docs/trials_format.md).
DualArmTrialFigures ComputeDualArmFigures(const EpisodeRecord& trial);

/// summary.json: per state and policy (and per group for garments) the RNI figures, rates,
/// timings, and the thesis's numbers.
nlohmann::json DualArmSummary(const std::vector<DualArmTrialFigures>& trials,
                              const nlohmann::json& run);

/// tables.md from the summary and run.json.
std::string DualArmTablesMarkdown(const nlohmann::json& summary, const nlohmann::json& run);

/// trials.csv (one row per trial) and iterations.csv (one row per iteration).
std::string DualArmTrialsCsv(const std::vector<DualArmTrialFigures>& trials);
std::string DualArmIterationsCsv(const std::vector<EpisodeRecord>& trials);  ///< see above

/// rni.svg: RNI per experiment, ours (mean, with each trial) beside the thesis's.
std::string DualArmRniSvg(const nlohmann::json& summary);

/// True when run_dir holds a dual-arm run (run.json kind "dual_arm", or its records' suite is
/// benchmark8, towels or garments).
bool IsDualArmRun(const std::filesystem::path& run_dir);

/// Reads run_dir/trials.jsonl (+ run.json) and writes the report files into run_dir; returns
/// them. Throws cb::Error naming the file on unreadable input or when there is no trial.
std::vector<std::filesystem::path> WriteDualArmReport(const std::filesystem::path& run_dir);

}  // namespace cb::bench
