#pragma once
// Reading flattening trial records (`trials.jsonl`, docs/trials_format.md) and the run's
// metadata (`run.json`). Only what the reports use is kept; unknown fields are ignored so that
// the runner may add fields without breaking old readers.

#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace cb::report {

/// One perception-action iteration of a trial (docs/trials_format.md, "Iteration object").
struct IterationRecord {
  int iter = 0;                    ///< actions applied before this capture (0 = initial)
  double global_flatness_raw = 0;  ///< mean normal-histogram entropy [nats]
  double global_flatness = 0;      ///< normalised global flatness [%]
  double local_flatness_raw = 0;   ///< largest wrinkle's score [log mm^2]
  double local_flatness = 0;       ///< normalised local flatness [%]
  double coverage = 0;             ///< visible / flat cloth area
  int wrinkle_count = 0;           ///< wrinkles detected
  bool has_action = false;         ///< an action was decided at this iteration
  std::string outcome_status;      ///< outcome.status of that action ("" when none)
  /// Top-level timings [ms] by name (capture, parse, flatness, decide, act); absent = not run.
  std::map<std::string, double> timings_ms;
  /// Per perception stage timings [ms] (timings_ms.stages).
  std::map<std::string, double> stage_timings_ms;
};

/// One trial: a cloth state flattened by one method (docs/trials_format.md, "Trial object").
struct TrialRecord {
  std::string suite;                        ///< "flatten8" or "flatten-random"
  std::string trial_id;                     ///< "<config>/<method>"
  std::string config;                       ///< cloth state name
  int config_index = 0;                     ///< 1-based state index in the run
  std::uint64_t config_seed = 0;            ///< crumpling seed of the state
  std::string method;                       ///< "geometry", "clustering", ...
  std::string status;                       ///< "ok" or "failed"
  std::string failure;                      ///< why it failed ("" when ok)
  std::string halt;                         ///< what stopped the loop
  int max_iterations = 0;                   ///< iteration cap of the loop
  double flatness_target = 100;             ///< global flatness halting target [%]
  std::vector<IterationRecord> iterations;  ///< sorted by iter, unique
  double wall_time_s = 0;                   ///< wall time of the trial [s]
  int line = 0;                             ///< 1-based line of trials.jsonl it came from
};

/// The trials of one run with what the reader had to say about the file.
struct TrialsFile {
  std::filesystem::path path;         ///< the trials.jsonl read
  std::vector<TrialRecord> trials;    ///< sorted by trial_id
  std::vector<std::string> warnings;  ///< e.g. a truncated last line that was skipped
};

/// Parses one trial object; throws cb::Error "<where>: field '<name>': <problem>" when a field
/// the reports need is missing or has the wrong type, or iterations repeat an `iter`.
TrialRecord ParseTrialRecord(const nlohmann::json& j, const std::string& where);

/// Reads a trials.jsonl. Blank lines are skipped. A last line that is not valid JSON is taken
/// for a write cut short by a crash: it is skipped with a warning. Any other malformed line
/// throws cb::Error "<file>:<line>: ..." . A trial_id seen twice keeps the later record (a
/// resumed run may retry a trial) and adds a warning naming both lines. A missing or
/// unreadable file throws cb::Error naming it.
TrialsFile ReadTrialsJsonl(const std::filesystem::path& file);

/// Reads run.json as a JSON object. Returns an empty object when the file does not exist;
/// throws cb::Error naming the file when it exists but is not a JSON object.
nlohmann::json ReadRunJson(const std::filesystem::path& file);

}  // namespace cb::report
