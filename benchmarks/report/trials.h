#pragma once
// The flatten report's view of trial records (`trials.jsonl`, docs/trials_format.md, read by
// the one record reader of benchmarks/episode/) and the run's metadata (`run.json`).

#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "benchmarks/episode/episode_record.h"

namespace cb::report {

/// One perception-action iteration of a trial (docs/trials_format.md, "Iteration object").
/// The flatness and coverage figures are the perception method's own measure of the frame
/// ("own"); `referee` holds the ground truth's figures of the same cloth state ("referee").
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
  /// The referee's figures of the cloth as this iteration found it (benchmarks/referee/referee.h:
  /// coverage, layered_fraction, max_layers, max_wrinkle_height [m], wrinkled_fraction,
  /// global_instability, global_percent), independent of every perception method; absent in
  /// schema 2 records and for cells without ground truth (the report prints n/a).
  std::optional<bench::RefereeFigures> referee;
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

/// The flatten report's view of one episode record (benchmarks/episode/episode_record.h).
TrialRecord FlattenTrialFromEpisode(const bench::EpisodeRecord& record);

/// Reads a trials.jsonl with the one record reader (bench::ReadEpisodesJsonl: torn last line
/// skipped with a warning, a repeated trial keeps the later record, anything else malformed
/// throws cb::Error "<file>:<line>: ...") and gives the flatten report's view of each.
TrialsFile ReadTrialsJsonl(const std::filesystem::path& file);

/// Reads run.json as a JSON object. Returns an empty object when the file does not exist;
/// throws cb::Error naming the file when it exists but is not a JSON object.
nlohmann::json ReadRunJson(const std::filesystem::path& file);

}  // namespace cb::report
