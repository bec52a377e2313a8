#pragma once
// The grasping benchmark suite (thesis 4.6.1): items x trials, each trial on its own simulated
// cell with the URDF arms, records appended to run_dir/trials.jsonl by the trial runner
// (resumable, Ctrl-C safe), run.json with how the run was made, and the report at the end.

#include <cstdint>
#include <string>
#include <vector>

#include "benchmarks/grasp/grasp_items.h"
#include "benchmarks/grasp/grasp_trial.h"
#include "benchmarks/runner/trial_runner.h"

namespace cb::bench {

/// Options of a grasp run.
struct GraspSuiteOptions {
  std::string items = "all";  ///< "all" or a comma-separated list of items / categories
  int trials = 20;            ///< per item (thesis Table 4.1: 20 per item)
  uint64_t seed = 1;          ///< base seed; each trial's drop seed is derived from it
  std::string index;          ///< item index YAML (default: the committed one)
  std::string urdf;           ///< arms' URDF (default: urdf/clopema.urdf of the source tree)
  GraspTrialOptions trial;
  RunnerOptions runner;
  bool write_report = true;  ///< tables, CSVs and plots at the end
  std::string command_line;  ///< recorded in run.json
  bool IsValid(std::string* why) const;
};

/// The trials of a run in order (item index order, then trial).
std::vector<GraspTrialSpec> ResolveGraspTrials(const GraspSuiteOptions& options);

/// Runs the suite into `run_dir` (created): run.json, trials.jsonl and the report. Failed
/// trials are recorded with their message and the run goes on; throws cb::Error only for
/// unusable options or an unwritable folder.
RunnerSummary RunGraspSuite(const GraspSuiteOptions& options, const std::string& run_dir);

}  // namespace cb::bench
