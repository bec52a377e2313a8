#pragma once
// The dual-arm flattening report (thesis Tables 4.3, 4.4, 4.5), regenerated from a run folder's
// trials.jsonl (and run.json for how it was produced) alone: summary.json, tables.md (the
// thesis's numbers beside ours), trials.csv, iterations.csv, rni.svg, rni_km_policy.svg,
// rni_km_referee.svg (+ PNGs when rsvg-convert is installed). Definitions (docs/reports.md,
// "Dual-arm flattening"):
// - flattened (policy rule): the policy halted on its own rule of thesis 4.6.2 (every perceived
//   flattening distance < 0.5 cm). It judges the cloth by perception, so a folded cloth whose
//   visible surface is smooth counts as flat;
// - flattened (referee): the final state's referee figures (benchmarks/referee/referee.h: ground
//   truth, no perception) meet RefereeFlatCriterion (coverage >= 0.9, max wrinkle height < 5 mm);
// - RNI: iterations until the policy rule halted the trial (policy-rule RNI), or until the first
//   state meeting the referee criterion (referee RNI). A trial that did not get there is
//   right-censored at its last iteration and its value is never printed or averaged as if
//   measured (it is marked "(c)"): Kaplan-Meier medians, restricted means to the cap, log-rank;
// - the unit of every interval and test is the state: repeats of a state (benchmark8's five
//   differ only by +-3 deg and +-1 cm) are summarised per state first, so the effective n is the
//   number of distinct states;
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

/// When the referee counts a cloth state as flat. Thesis 4.6.2 calls a garment flattened when
/// every perceived flattening distance is below 0.5 cm ("barely perceptible"); the referee puts
/// the same 0.5 cm scale on the ground truth (no point of the top layer 5 mm or more above its
/// resting height) and asks that the cloth lie spread out (at least 90 % of its flat area covered),
/// so that a folded cloth with a smooth top is not flat.
struct RefereeFlatCriterion {
  double min_coverage = 0.9;          ///< referee coverage >= this
  double max_wrinkle_height = 0.005;  ///< [m] referee max_wrinkle_height < this (thesis 0.5 cm)
  /// True when `r` meets the criterion (false when a figure it needs is NaN).
  bool Holds(const RefereeFigures& r) const;
};

/// The figures of one trial record.
struct DualArmTrialFigures {
  std::string trial_id, config, group, policy, status, failure, halt;
  int config_index = 0;
  int repeat = 1;
  double angle_deg = 0;
  /// Flattened by the POLICY RULE: the trial is ok and the policy halted on its 0.5 cm rule
  /// (halt flat or no_wrinkle), as its perception saw the cloth.
  bool flattened = false;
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

  int max_iterations = 0;  ///< the trial's action budget (horizon of the restricted means)
  /// The time-to-event clock is an iteration's `iter` (decisions acted on before the state it
  /// records). last_iter = `iter` of the last iteration: the policy-rule RNI when `flattened`,
  /// else the time at which the trial is censored.
  int last_iter = 0;

  // The referee (ground truth) of the first iteration (the initial state) and of the last one
  // (the final state); NaN when the records carry none (schema 2, cells without ground truth).
  bool has_referee = false;  ///< the first and the last iteration carry referee figures
  double initial_coverage = 0, final_coverage = 0;                  ///< projected / flat area
  double initial_layered_fraction = 0, final_layered_fraction = 0;  ///< >= 2 layers / flat area
  double initial_max_wrinkle_height = 0, final_max_wrinkle_height = 0;  ///< [m]
  double initial_wrinkled_fraction = 0, final_wrinkled_fraction = 0;    ///< > 5 mm / flat area
  double initial_global_percent = 0, final_global_percent = 0;  ///< [%] ideal-render global
  int final_max_layers = 0;  ///< most layers over one point of the final state (0: unknown)
  /// Flattened by the REFEREE: has_referee, the trial is ok, and its final state meets the
  /// RefereeFlatCriterion.
  bool flattened_by_referee = false;
  /// Referee RNI: the `iter` of the first iteration whose referee figures meet the criterion
  /// (referee_event = true); otherwise the `iter` of the last iteration with referee figures, at
  /// which the trial is censored (referee_event = false). -1 when no iteration has them.
  int referee_rni = -1;
  bool referee_event = false;
};

/// Figures of one trial record (benchmarks/episode/episode_record.h; the dual-arm policy's
/// decision details, docs/trials_format.md), the referee's judged by `criterion`.
DualArmTrialFigures ComputeDualArmFigures(const EpisodeRecord& trial,
                                          const RefereeFlatCriterion& criterion = {});

/// summary.json: per group and policy (and per state) the outcome rates by policy rule and by
/// referee with Wilson intervals, the RNI as time to event (Kaplan-Meier median, restricted mean
/// to the cap), the final referee figures with t intervals, the within- and between-state spread
/// of repeats, the paired dual vs single tests, the trials the policy rule called flat and the
/// referee did not, timings, and the thesis's numbers (fields: docs/reports.md). `criterion` is
/// recorded as the definition the trials were judged by.
nlohmann::json DualArmSummary(const std::vector<DualArmTrialFigures>& trials,
                              const nlohmann::json& run,
                              const RefereeFlatCriterion& criterion = {});

/// tables.md from the summary and run.json.
std::string DualArmTablesMarkdown(const nlohmann::json& summary, const nlohmann::json& run);

/// trials.csv (one row per trial) and iterations.csv (one row per iteration).
std::string DualArmTrialsCsv(const std::vector<DualArmTrialFigures>& trials);
std::string DualArmIterationsCsv(const std::vector<EpisodeRecord>& trials);  ///< see above

/// rni.svg: RNI per experiment, ours (mean, with each trial) beside the thesis's.
std::string DualArmRniSvg(const nlohmann::json& summary);

/// rni_km_policy.svg (referee false) and rni_km_referee.svg (true): Kaplan-Meier curves of the
/// fraction of trials not yet flat against iteration, one per group and policy, by the policy
/// rule or by the referee (censored trials as ticks).
std::string DualArmKaplanMeierSvg(const std::vector<DualArmTrialFigures>& trials, bool referee);

/// True when run_dir holds a dual-arm run (run.json kind "dual_arm", or its records' suite is
/// benchmark8, towels or garments).
bool IsDualArmRun(const std::filesystem::path& run_dir);

/// Reads run_dir/trials.jsonl (+ run.json) and writes the report files into run_dir; returns
/// them. Throws cb::Error naming the file on unreadable input or when there is no trial.
std::vector<std::filesystem::path> WriteDualArmReport(const std::filesystem::path& run_dir);

}  // namespace cb::bench
