#pragma once
// The grasping benchmark report (thesis 4.6.1, Tables 4.1 and 4.2): from a run folder's
// trials.jsonl (and run.json) alone it derives first-attempt success rates and attempts per
// success per item and category, with the thesis's numbers beside ours, and writes tables.md,
// summary.json, trials.csv, attempts.csv, items.csv, success_per_category.svg and
// attempts_histogram.svg (PNG copies when rsvg-convert is installed). docs/reports.md.

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "benchmarks/episode/episode_record.h"

namespace cb::report {

/// One executed or planned grasp attempt of a record (docs/reports.md, "Grasp trial records").
struct GraspAttemptRecord {
  int attempt = 0;        ///< 1-based
  std::string strategy;   ///< "flatness" or "height"
  bool executed = false;  ///< a grasp was carried out (false: nothing plannable)
  bool success = false;
  bool touch_after_close = false;
  int n_candidates = 0;
  std::vector<std::string> skip_reasons;     ///< planner refusals before the chosen candidate
  std::map<std::string, double> timings_ms;  ///< capture_ms, parse_ms, plan_ms, ...
};

/// One grasp trial record.
struct GraspTrialRecord {
  std::string trial_id, item, category, status, failure, halt;
  int item_index = 0, trial = 0, max_attempts = 0;
  std::uint64_t seed = 0;
  bool success = false;
  bool first_attempt_success = false;
  int attempts_to_success = 0;  ///< 0 when no success
  int n_attempts = 0;           ///< executed grasps
  double wall_time_s = 0;       ///< NaN when absent (failed records)
  std::vector<GraspAttemptRecord> attempts;
  int line = 0;  ///< 1-based line in trials.jsonl
};

/// The report's view of one grasp episode (docs/trials_format.md, "Grasping"); throws
/// cb::Error naming the trial when its result is missing.
GraspTrialRecord GraspTrialFromEpisode(const bench::EpisodeRecord& record);

/// The records of a run, sorted by (item_index, trial); duplicates keep the later line; a cut
/// last line is skipped with a warning. Throws cb::Error naming the file for other problems.
struct GraspTrials {
  std::filesystem::path path;
  std::vector<GraspTrialRecord> trials;
  std::vector<std::string> warnings;
};
GraspTrials ReadGraspTrials(const std::filesystem::path& file);

/// A success proportion with its 95 % Wilson score interval.
struct Proportion {
  int k = 0, n = 0;
  double rate = 0, low = 0, high = 0;  ///< [0, 1]; NaN when n = 0
};
/// k of n with the Wilson score interval at normal quantile z (1.96 for 95 %).
Proportion WilsonProportion(int k, int n, double z = 1.959963984540054);

/// Figures of a group of trials (an item, a category, or all).
struct GraspGroupFigures {
  std::string name;
  int n = 0;                 ///< ok trials
  int n_failed = 0;          ///< failed trials (left out of the figures)
  Proportion first_attempt;  ///< Table 4.1
  Proportion success_within_cap;
  double mean_attempts = 0;  ///< Table 4.2: mean attempts over successful trials (NaN: none)
  double sd_attempts = 0;
  std::vector<int> attempts_histogram;  ///< [k-1] = successes needing k attempts
  int no_success = 0;                   ///< ok trials without a success
  std::map<std::string, int> halts;
};

/// Everything the writers need.
struct GraspReport {
  nlohmann::json run;  ///< run.json ({} when absent)
  GraspTrials data;
  int max_attempts = 0;
  std::vector<std::string> categories;  ///< in record order of first appearance
  std::map<std::string, std::vector<std::string>> items_by_category;
  std::map<std::string, GraspGroupFigures> per_item, per_category;
  GraspGroupFigures overall;
  double category_mean_first_attempt = 0;  ///< mean of category rates [0, 1] (thesis average)
  double category_mean_attempts = 0;       ///< mean of category means (thesis 1.17)
  std::map<std::string, std::pair<int, int>> per_strategy;  ///< executed, succeeded
  std::map<std::string, int> refusal_classes;               ///< reason class -> count
  std::map<std::string, double> median_timings_ms;          ///< by timing name, all attempts
  double median_trial_wall_s = 0, sum_trial_wall_s = 0;
};

/// Derives the figures. Throws cb::Error when there are no records.
GraspReport BuildGraspReport(GraspTrials data, nlohmann::json run);

/// The class of a planner refusal for counting: the reason up to its second ": ", digits as #.
std::string RefusalClass(const std::string& reason);

std::string GraspTablesMarkdown(const GraspReport& r, const std::string& png_note);
nlohmann::json GraspSummaryJson(const GraspReport& r);
std::string GraspTrialsCsv(const GraspReport& r);    ///< one row per trial
std::string GraspAttemptsCsv(const GraspReport& r);  ///< one row per attempt
std::string GraspItemsCsv(const GraspReport& r);     ///< one row per item, category, overall
std::string SuccessPerCategorySvg(const GraspReport& r);
std::string AttemptsHistogramSvg(const GraspReport& r);

/// What WriteGraspReport did.
struct WrittenGraspReport {
  std::vector<std::filesystem::path> files;
  std::vector<std::string> warnings;
  bool png_written = false;
  int n_trials = 0, n_failed = 0;
};

/// Reads run_dir/trials.jsonl (+ run.json) and writes the report files into run_dir.
WrittenGraspReport WriteGraspReport(const std::filesystem::path& run_dir, bool write_png = true);

/// True when run_dir holds a grasp run (run.json suite "grasp", or else the first record's).
bool IsGraspRun(const std::filesystem::path& run_dir);

}  // namespace cb::report
