#pragma once
// The one suite harness: a suite is a trial list, the options to record and a
// report; RunSuite writes run.json (how the run was made), runs the trials with the trial runner
// (threads, --resume, one record per line of trials.jsonl), completes run.json with the wall time
// and counts, and writes the report. Adding a suite is one file (docs/architecture.md).

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "benchmarks/episode/episode_record.h"
#include "benchmarks/runner/trial_runner.h"

namespace cb::bench {

/// One trial of a suite.
struct SuiteTrial {
  /// suite, trial_id, config, config_index, seed, method, policy and trial are copied into the
  /// record `run` returns (and into the failed record when `run` throws).
  EpisodeRecord identity;
  /// Runs the trial on its own cell; must be self-contained (own cell, own seed).
  std::function<EpisodeRecord()> run;
};

/// A suite run.
struct SuiteRun {
  std::string suite;   ///< "flatten8", "grasp", "benchmark8", ...
  std::string kind;    ///< the report that reads it: "flatten", "grasp", "dual_arm"
  nlohmann::json options = nlohmann::json::object();  ///< recorded in run.json
  nlohmann::json extra = nlohmann::json::object();    ///< more run.json members (seeds, ...)
  std::vector<SuiteTrial> trials;
  /// Writes tables and plots from the run folder (empty: none).
  std::function<void(const std::string& run_dir)> report;
};

/// Runs the suite into `run_dir` (created). Failed trials are recorded and the run goes on;
/// throws cb::Error only for an unwritable folder, duplicate trial ids, or a resume
/// (`runner.resume`) of a folder whose run.json holds another shard or another run definition.
/// With a shard (`runner.shard`, docs/cluster.md) run.json keeps the whole trial list in
/// `trial_ids` and adds `shard` (index, count, rule, the shard's trial_ids), and no report is
/// written (clothbench merge writes it). `runner.list_only` prints the shard's trial ids only.
RunnerSummary RunSuite(const SuiteRun& run, const std::string& run_dir,
                       const RunnerOptions& runner, const std::string& command_line,
                       bool write_report);

/// run.json's `shard.rule` and `merged.rule`: how the shards were dealt out (shard.h).
inline constexpr const char* kShardRule =
    "trials ranked by the 64-bit FNV-1a hash of trial_id (ties by position in trial_ids); the "
    "trial of rank r is in shard r mod count";

/// What defines a run in its run.json: every member but those of one invocation (command, date,
/// machine, wall time, trial counts, shard, merged) and options.jobs (results do not depend on
/// it). Two folders with equal definitions hold records of the same study.
nlohmann::json RunJsonDefinition(const nlohmann::json& run);
/// The first difference of two run.json definitions ("<path>: <a> vs <b>"), "" when equal.
std::string RunDefinitionDifference(const nlohmann::json& a, const nlohmann::json& b);

/// The git revision the program was built from (`git describe --always --dirty` at build time)
/// or "unknown" outside a git checkout.
std::string SourceRevision();
/// A one-line description of this machine (CPU model, cores, memory, OS).
std::string MachineDescription();
/// Now, as "YYYY-MM-DDTHH:MM:SSZ".
std::string UtcNow();

}  // namespace cb::bench
