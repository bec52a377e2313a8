#pragma once
// The flattening benchmark suite (thesis 3.7): cloth states x perception methods, each trial one
// episode (benchmarks/episode/) of the single-arm pull policy on its own cell, results in a run
// folder (docs/trials_format.md) through the suite harness (benchmarks/suite/).

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "benchmarks/episode/episode.h"
#include "benchmarks/runner/trial_runner.h"
#include "cell/cell_spec.h"
#include "perception/parse.h"
#include "policies/flattening/single_arm_policy.h"

namespace cb::bench {

/// One cloth state of a run.
struct FlattenConfig {
  std::string name;      ///< "exp1".."exp8" or "random-0000"...
  int index = 0;         ///< 1-based position in the run
  uint64_t seed = 0;     ///< crumpling seed
  int drops = 0;         ///< grasp-lift-drops used to make it
  std::string snapshot;  ///< snapshot file (made on demand for random states)
};

struct FlattenSuiteOptions {
  FlattenSuiteOptions() {
    episode.max_iterations = 30;
    // the thesis's range map holds the whole cloth (3.3): the camera follows it
    cell.camera_framing = CameraFraming::kFollowCloth;
    // ... on an open plane: the thesis's virtual cloth has no table edge to fall over, and the
    // pulls move a cloth about 3 cm per action on the committed states (up to 1 m in 30).
    cell.table_size = std::array<double, 2>{4.0, 4.0};
  }
  /// "flatten8" (the committed eight states) or "random:N" (N fresh states from `seed`).
  std::string configs = "flatten8";
  uint64_t seed = 1;  ///< base seed of random states
  /// Subset of the states by name (empty = all), e.g. {"exp1", "exp5"} for the CI regression.
  std::vector<std::string> only;
  std::vector<perception::ParseMethod> methods = {perception::ParseMethod::kGeometry,
                                                  perception::ParseMethod::kClustering};
  /// The episode: 30 actions at most (the thesis ran "till no wrinkle"), out-of-view check.
  EpisodeOptions episode;
  policies::SingleArmPolicyOptions policy;
  /// Makes each trial's policy (called once per trial, on the thread that runs it, plus once
  /// up front for its Name(), recorded as the trial's "policy"); empty = the built-in
  /// SingleArmPullPolicy(policy). A policy written elsewhere (e.g. in Python, docs/python.md)
  /// runs the same states, episodes, records and report. Strips show its decisions' frames
  /// without the pull drawn (only the built-in policy exposes its pull).
  std::function<std::unique_ptr<policies::Policy>()> policy_factory;
  perception::ParseOptions parse;  ///< method is set per trial
  /// The cell (camera, its framing, backend options); its state is set per trial.
  CellSpec cell;
  std::string scenes_dir;    ///< folder of the flatten8 snapshots (default: the data folder's)
  std::string material;      ///< material YAML for random states (default: cotton preset)
  RunnerOptions runner;
  bool write_strips = true;  ///< strips/<config>_<method>.png per trial
  bool write_report = true;  ///< tables, CSVs and plots at the end (cb_report)
  std::string command_line;  ///< recorded in run.json

  bool IsValid(std::string* why) const;
};

/// The states of a run (random states get their snapshot path inside `run_dir/states/`).
std::vector<FlattenConfig> ResolveFlattenConfigs(const FlattenSuiteOptions& options,
                                                 const std::string& run_dir);

/// The flatten suite's perception: ParseFrame with `options`, without maps or grasps.
perception::Parse PerceiveForFlattening(const Frame& frame, const perception::ParseOptions& options);

/// Runs the suite into `run_dir` (created): run.json, trials.jsonl, strips/, and the report.
/// Failed trials are recorded and the run goes on; throws cb::Error only for unusable options
/// or an unwritable folder.
RunnerSummary RunFlattenSuite(const FlattenSuiteOptions& options, const std::string& run_dir);

}  // namespace cb::bench
