#pragma once
// What every `clothbench run ...` command does around its suite: the command line for run.json,
// the run folder (--out, or --resume of an earlier run), and the closing summary lines.

#include <string>

#include "benchmarks/runner/trial_runner.h"

namespace cb::app {

/// argv joined by spaces (recorded in run.json).
std::string CommandLine(int argc, char** argv);

/// The run folder: `resume` when given (it must hold trials.jsonl: cb::Error otherwise; sets
/// runner->resume), else `out`.
std::string ResolveRunFolder(const std::string& out, const std::string& resume,
                             bench::RunnerOptions* runner);

/// "run folder: DIR", "N trials run, F failed, S skipped" and, when written, "tables: ...".
void PrintRunSummary(const std::string& dir, const bench::RunnerSummary& summary);

}  // namespace cb::app
