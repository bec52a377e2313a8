#pragma once
// The dual-arm flattening suites (thesis 4.6.2) over the simulated cell with the URDF arms:
// - "benchmark8": the eight single-wrinkle states x 5 repeats, dual-arm policy (Table 4.3);
// - "towels": thirty highly wrinkled towel states (seeds 101-130; "towels-tuning": eight more,
//   seeds 901-908, for choosing constants), dual-arm and single-arm policies (Table 4.4,
//   the simulated part: our virtual camera stands for the robot head);
// - "garments": ten dual-arm trials each of towel, t-shirt and shorts (Table 4.5), on the
//   garment presets of scenes/garments/ (crumpled per trial from a seed).
// Each trial is one episode (benchmarks/episode/) of the dual-arm policy on its own cell (MakeCell);
// results go to a run folder through the suite harness (docs/trials_format.md).

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "benchmarks/episode/episode.h"
#include "benchmarks/runner/trial_runner.h"
#include "cell/cell_spec.h"
#include "perception/parse.h"
#include "policies/dual_arm/dual_arm_flattening_policy.h"

namespace cb::bench {

/// One cloth state x policy x repeat of a run.
struct DualArmTrialConfig {
  std::string state;       ///< "exp1".."exp8", "towel1".., "tshirt3", ...
  int index = 0;           ///< 1-based state index in its group
  std::string group;       ///< "benchmark8", "towel", "tshirt", "shorts"
  std::string snapshot;    ///< snapshot file (made on demand for garment states)
  std::string material;    ///< material YAML for on-demand states ("" = the snapshot's)
  uint64_t state_seed = 0; ///< crumpling seed of on-demand states
  double angle_deg = 0;    ///< benchmark8: the wrinkle's angle
  int repeat = 1;          ///< 1-based
  policies::DualArmMode mode = policies::DualArmMode::kDual;
  std::string trial_id;    ///< "<state>/<policy>/r<repeat>"
};

/// Options of a suite run.
struct DualArmSuiteOptions {
  /// The arms' free-space legs over a resting cloth need no cloth steps (SimRobotOptions::
  /// freeze_speed, 1 mm/s as in the grasp suite: a fifth of the 5 mm/s rest criterion).
  DualArmSuiteOptions() {
    cell.freeze_speed = 0.001;
    // The thesis's largest RNI is 14 (Table 4.4, single arm, robot head) and 19 with the
    // Xtion; 20 bounds a trial without cutting any run the thesis reports.
    episode.max_iterations = 20;
  }
  std::string suite = "benchmark8";  ///< "benchmark8", "towels" or "garments"
  /// Repeats per state (thesis 4.6.2: "each experiment is repeated 5 times" for benchmark8;
  /// Tables 4.4 and 4.5 have one trial per experiment). 0 = the suite's default (5, 1, 1).
  int repeats = 0;
  /// Policies (empty = the suite's: benchmark8 and garments dual; towels dual and single).
  std::vector<policies::DualArmMode> modes;
  std::vector<std::string> only;  ///< subset of states by name (empty = all)
  EpisodeOptions episode;
  policies::DualArmOptions policy;  ///< mode set per trial
  /// Makes each trial's policy for its mode (called once per trial while the run is set up, for
  /// its Name(), recorded as the trial's "policy", and once on the thread that runs it); empty =
  /// the built-in DualArmFlatteningPolicy(policy). A policy written elsewhere (e.g. in Python,
  /// docs/python.md) runs the same states, episodes, records and report; pictures are drawn
  /// only for the built-in policy (only it exposes its planned poses).
  std::function<std::unique_ptr<policies::Policy>(policies::DualArmMode)> policy_factory;
  perception::ParseOptions parse;
  CellSpec cell;                  ///< cell.urdf empty = urdf/clopema.urdf of the source tree
  std::string scenes_dir;         ///< scenes/dual_arm of the source tree by default
  std::string garments_dir;       ///< scenes/garments of the source tree by default
  RunnerOptions runner;
  /// Pictures per iteration: "all" trials, "first" (repeat 1 only) or "none".
  std::string pictures = "first";
  bool write_report = true;
  std::string command_line;  ///< recorded in run.json
  bool IsValid(std::string* why) const;
};

/// The trials of a run (throws cb::Error for a missing manifest or an unknown state name;
/// for garments, for missing garment presets, naming the folder).
std::vector<DualArmTrialConfig> ResolveDualArmTrials(const DualArmSuiteOptions& options,
                                                     const std::string& run_dir);

/// Runs one trial (own cell) and returns its record.
EpisodeRecord RunDualArmTrial(const DualArmTrialConfig& config, const DualArmSuiteOptions& options,
                               const std::string& run_dir);

/// Runs the suite into `run_dir`: run.json, trials.jsonl, pictures/, and the report.
RunnerSummary RunDualArmSuite(const DualArmSuiteOptions& options, const std::string& run_dir);

/// The garment presets the garments suite needs (towel, tshirt, shorts YAML files in
/// `garments_dir`); `why` names what is missing.
bool GarmentPresetsAvailable(const std::string& garments_dir, std::string* why);

}  // namespace cb::bench
