#pragma once
// What every `clothbench run ...` command does around its suite: the command line for run.json,
// the run folder (--out, or --resume of an earlier run), the shard of the trial list (--shard,
// --list-trials; docs/cluster.md), and the closing summary lines.

#include <CLI/CLI.hpp>
#include <string>

#include "benchmarks/runner/trial_runner.h"

namespace cb::app {

/// argv joined by spaces (recorded in run.json).
std::string CommandLine(int argc, char** argv);

/// --shard and --list-trials as given.
struct ShardArgs {
  std::string shard;  ///< "K/N" or ""
  bool list_trials = false;
};

/// Adds --shard K/N and --list-trials to a run command.
void AddShardOptions(CLI::App* command, ShardArgs* args);

/// The run folder: `resume` when given (it must hold trials.jsonl: cb::Error otherwise; sets
/// runner->resume), else `out`. Sets runner->shard from `shard.shard` (cb::Error for a malformed
/// K/N) and runner->list_only from `shard.list_trials`.
std::string ResolveRunFolder(const std::string& out, const std::string& resume,
                             const ShardArgs& shard, bench::RunnerOptions* runner);

/// "run folder: DIR", "N trials run, F failed, S skipped" and, when written, "tables: ...";
/// nothing for --list-trials. Throws cb::Error "stopped before the end: U of the trials did not
/// run; finish with --resume DIR" when a stop left trials unfinished, so that the program (and a
/// Slurm array task) ends with a non-zero exit code.
void PrintRunSummary(const std::string& dir, const bench::RunnerOptions& runner,
                     const bench::RunnerSummary& summary);

}  // namespace cb::app
