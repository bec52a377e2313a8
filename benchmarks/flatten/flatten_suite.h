#pragma once
// The flattening benchmark suite (thesis 3.7): cloth states x perception methods, each trial the
// single-arm loop on its own simulated cell, results in a run folder (DESIGN.md section 5).

#include <cstdint>
#include <string>
#include <vector>

#include "benchmarks/flatten/flatten_loop.h"
#include "benchmarks/runner/trial_runner.h"
#include "perception/parse.h"
#include "sim/sim_cell.h"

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
  /// "flatten8" (the committed eight states) or "random:N" (N fresh states from `seed`).
  std::string configs = "flatten8";
  uint64_t seed = 1;  ///< base seed of random states
  /// Subset of the states by name (empty = all), e.g. {"exp1", "exp5"} for the CI regression.
  std::vector<std::string> only;
  std::vector<perception::ParseMethod> methods = {perception::ParseMethod::kGeometry,
                                                  perception::ParseMethod::kClustering};
  FlattenLoopOptions loop;
  perception::ParseOptions parse;  ///< method is set per trial
  sim::SimCellOptions cell;
  std::string scenes_dir;    ///< folder of the flatten8 snapshots (default: the source tree's)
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

/// The Perceived figures of one frame through ParseFrame with `options`.
Perceived PerceiveWithParse(const Frame& frame, const perception::ParseOptions& options);

/// Runs the suite into `run_dir` (created): run.json, trials.jsonl, strips/, and the report.
/// Failed trials are recorded and the run goes on; throws cb::Error only for unusable options
/// or an unwritable folder.
RunnerSummary RunFlattenSuite(const FlattenSuiteOptions& options, const std::string& run_dir);

/// The git revision of the source tree ("unknown" without git), with "-dirty" when modified.
std::string SourceRevision();
/// A one-line description of this machine (CPU model, cores, memory, OS).
std::string MachineDescription();

}  // namespace cb::bench
