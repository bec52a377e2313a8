#pragma once
// The trial runner: runs independent trials on N threads, appends each finished trial to a JSON
// Lines file (flushed at once, so a crash or Ctrl-C loses no finished trial), skips trials already
// in the file when resuming, and turns a trial's exception into a failed record.

#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "benchmarks/runner/shard.h"
#include "cell/error.h"

namespace cb::bench {

/// One trial: a unique id and the work, which returns the trial's record (a JSON object; the
/// runner adds "trial_id" if missing). The work must be self-contained (own cell, own seed) so
/// that results do not depend on which thread or in which order it runs.
struct TrialJob {
  std::string trial_id;
  std::function<nlohmann::json()> run;
  /// Extra fields for the failed record written when `run` throws (config, method, ...).
  nlohmann::json failure_fields = nlohmann::json::object();
};

struct RunnerOptions {
  int jobs = 1;              ///< threads; results do not depend on it
  bool resume = false;       ///< skip trials whose id is already in the file
  std::string label = "trial";  ///< for progress messages
  /// The slice of the job list this invocation runs (shard.h: by the ranks of the jobs' ids);
  /// the other jobs are neither run nor counted. Their ids must still be unique.
  Shard shard;
  /// Print the ids of the shard's jobs to stdout, one a line, and run nothing, touching no file
  /// (`--list-trials`; RunSuite writes no run.json then either).
  bool list_only = false;
  /// Called after each finished trial with (finished, to run, trial id, failed), one call at a
  /// time (under the runner's lock), on the thread that ran the trial; empty = none. For a
  /// caller's own progress display (the Python binding, docs/python.md); the log line stays.
  std::function<void(int finished, int total, const std::string& trial_id, bool failed)>
      on_trial_done;
};

struct RunnerSummary {
  int run = 0, skipped = 0, failed = 0;
  int unfinished = 0;  ///< jobs of the shard neither run nor skipped (a stop was requested)
};

/// The trial ids already present in a trials.jsonl file (an incomplete last line is ignored);
/// an absent file gives an empty set.
std::set<std::string> FinishedTrialIds(const std::string& trials_path);

/// Runs the jobs of `options.shard`, appending records to `trials_path` (created if absent). Stops starting new
/// trials once `StopRequested()` is true (set by SIGINT/SIGTERM through InstallStopHandler()).
/// On resume, a last line that is not a complete JSON object (a write cut short by a crash) is
/// cut off the file with a warning naming the file and the bytes dropped, so that new records
/// do not follow it; malformed lines before the last one are left for the readers to report.
RunnerSummary RunTrials(const std::vector<TrialJob>& jobs, const std::string& trials_path,
                        const RunnerOptions& options);

/// The items whose name (`name_of(item)`) is in `names` (`--only`), in the order of `names`,
/// every match of each; empty `names` = all. Throws cb::Error "no <what> named '<name>' in
/// <where>" for a name without a match and "'<name>' named twice in --only" for a repeated
/// name (a repeat would run the same trials twice under one trial id).
template <class T, class NameOf>
std::vector<T> PickByName(const std::vector<T>& all, const std::vector<std::string>& names,
                          NameOf name_of, const std::string& what, const std::string& where);

/// Creates `dir` (and its parents); throws cb::Error naming the folder when it cannot.
void CreateRunFolder(const std::string& dir);

/// Makes the first SIGINT/SIGTERM request a stop (finished trials are kept, running ones finish
/// or are abandoned at exit); a second one terminates at once.
void InstallStopHandler();
/// Whether a stop was requested (by a signal after InstallStopHandler, or RequestStopForTesting).
bool StopRequested();
/// Requests a stop as the first SIGINT would, without a signal: lets a test stop a run from
/// inside one of its trials. Not for production code.
void RequestStopForTesting();
/// Clears a stop request (the next signal is again the first), so that a later RunTrials in the
/// same process runs its trials; for tests.
void ResetStop();

template <class T, class NameOf>
std::vector<T> PickByName(const std::vector<T>& all, const std::vector<std::string>& names,
                          NameOf name_of, const std::string& what, const std::string& where) {
  if (names.empty()) return all;
  std::vector<T> picked;
  for (size_t k = 0; k < names.size(); ++k) {
    const std::string& name = names[k];
    for (size_t i = 0; i < k; ++i)
      if (names[i] == name) throw Error("'" + name + "' named twice in --only");
    bool found = false;
    for (const auto& item : all)
      if (name_of(item) == name) {
        picked.push_back(item);
        found = true;
      }
    if (!found) throw Error("no " + what + " named '" + name + "' in " + where);
  }
  return picked;
}

}  // namespace cb::bench
