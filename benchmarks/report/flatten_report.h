#pragma once
// The flattening benchmark report (thesis 3.7.2-3.7.3): from a run folder's trials.jsonl (and
// run.json) it derives per-trial efficiency (RNI), stability (SD of differences) and quality
// (best flatness), summarises them per method (mean, SD, median, 95 % t interval), compares the
// methods with a paired Wilcoxon signed-rank test, and writes tables.md, summary.json, CSVs and
// SVG (optionally PNG) plots beside the records. See docs/reports.md.

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "benchmarks/report/trials.h"
#include "benchmarks/stats/stats.h"

namespace cb::report {

/// Options of the flattening report.
struct FlattenReportOptions {
  /// Flatness [%] whose first reach defines the RNI (thesis 3.7.3: "RNI to reach 50 %").
  double rni_threshold = 50.0;
  /// Confidence level of the mean's interval (two-sided Student t).
  double ci_level = 0.95;
  /// Up to this many cloth states the tables have one column per state, as the thesis's
  /// Tables 3.1 and 3.2 (8 experiments); beyond it, summary columns replace them.
  int max_per_experiment_configs = 8;
  /// Panels of single states in flatness_curves.svg (thesis Fig. 3.11 has 8); with more
  /// states, a panel of mean curves is added.
  int max_curve_panels = 8;
  /// Also write a PNG of each SVG when rsvg-convert is on $PATH (skipped silently otherwise).
  bool write_png = true;
  /// True when the options make sense; otherwise false with the reason in *why.
  bool IsValid(std::string* why) const;
};

/// The figures of one trial (docs/trials_format.md, "Derived figures").
struct TrialFigures {
  std::string trial_id;    ///< "<config>/<method>"
  std::string config;      ///< cloth state name
  int config_index = 0;    ///< 1-based state index
  std::string method;      ///< perception method
  std::string status;      ///< "ok" or "failed"
  std::string failure;     ///< failure message ("" when ok)
  std::string halt;        ///< halting reason
  int max_iterations = 0;  ///< the loop's cap
  int n_iterations = 0;    ///< iteration records (including iter 0)
  /// Smallest iter with global_flatness >= threshold; max_iterations + 1 when censored.
  int rni_global = 0;
  bool rni_global_censored = false;  ///< the threshold was never reached
  /// Smallest iter with local_flatness >= threshold; max_iterations + 1 when censored.
  int rni_local = 0;
  bool rni_local_censored = false;  ///< the threshold was never reached
  int n_differences = 0;            ///< finite global_flatness[i+1] - global_flatness[i]
  double sd_differences = 0;        ///< their sample SD (NaN when fewer than 2)
  double best_global = 0;           ///< max global_flatness [%] (NaN when none)
  double best_local = 0;            ///< max local_flatness [%] (NaN when none)
  double final_global = 0;          ///< global_flatness of the last iteration (NaN when none)
  double final_local = 0;           ///< local_flatness of the last iteration (NaN when none)
  double wall_time_s = 0;           ///< trial wall time [s]
};

/// Per-trial figures; NaN flatness values (null in the file) are ignored.
TrialFigures ComputeTrialFigures(const TrialRecord& trial, const FlattenReportOptions& options);

/// The five compared figures, in report order.
inline const std::vector<std::string>& FigureNames() {
  static const std::vector<std::string> names = {"rni_global", "rni_local", "sd_differences",
                                                 "best_global", "best_local"};
  return names;
}

/// The value of a named figure of a trial (RNI as counted in averages).
double FigureValue(const TrialFigures& t, const std::string& figure);

/// One method's figures over its successful trials.
struct MethodFigures {
  std::string method;                             ///< method name
  int n_ok = 0;                                   ///< trials with status ok (used below)
  int n_failed = 0;                               ///< failed trials (listed, not used)
  std::map<std::string, stats::Summary> summary;  ///< by figure name (FigureNames())
  int censored_global = 0;                        ///< ok trials that never reached the threshold
  int censored_local = 0;                         ///< same for local flatness
  std::map<std::string, int> halts;               ///< halting reason -> trials (ok and failed)
  /// Median timing [ms] over all iterations by name; perception stages as "stage:<name>".
  std::map<std::string, double> median_timings_ms;
};

/// A paired comparison of one figure between two methods over the states where both are ok.
struct PairedComparison {
  std::string figure;              ///< figure name
  std::string method_a;            ///< first method (d = a - b)
  std::string method_b;            ///< second method
  stats::WilcoxonResult wilcoxon;  ///< two-sided signed-rank test
};

/// Everything the writers need, derived from one run.
struct FlattenReport {
  FlattenReportOptions options;      ///< options used
  nlohmann::json run;                ///< run.json ({} when absent)
  TrialsFile data;                   ///< the records read
  std::string suite;                 ///< suite name (run.json, else the records)
  std::vector<std::string> methods;  ///< display order: geometry, clustering, others
  std::vector<std::pair<int, std::string>> configs;  ///< (index, name) sorted by index
  std::vector<TrialFigures> trials;                  ///< by config index, then method order
  std::vector<MethodFigures> per_method;             ///< in `methods` order
  std::vector<PairedComparison> paired;              ///< methods[0] vs methods[1], each figure
  bool per_experiment = true;  ///< configs.size() <= max_per_experiment_configs
  /// The figures of (config index, method), or null when that trial is absent.
  const TrialFigures* Find(int config_index, const std::string& method) const;
};

/// Derives the report from records already read. Throws cb::Error when there are no trials
/// or the options are invalid.
FlattenReport BuildFlattenReport(TrialsFile data, nlohmann::json run,
                                 const FlattenReportOptions& options);

/// tables.md text. `png_note` says whether PNGs were written (and why not).
std::string FormatTablesMarkdown(const FlattenReport& report, const std::string& png_note);

/// summary.json content: the same figures, machine-readable.
nlohmann::json SummaryJson(const FlattenReport& report);

/// rni.csv, sd_differences.csv, quality.csv, iterations.csv contents (one row per trial, one
/// row per trial iteration for the last).
std::string RniCsv(const FlattenReport& report);
std::string SdDifferencesCsv(const FlattenReport& report);  ///< see RniCsv
std::string QualityCsv(const FlattenReport& report);        ///< see RniCsv
std::string IterationsCsv(const FlattenReport& report);     ///< see RniCsv

/// flatness_curves.svg (thesis Fig. 3.11), quality.svg (Fig. 3.12) and timings.svg texts.
std::string FlatnessCurvesSvg(const FlattenReport& report);
std::string QualitySvg(const FlattenReport& report);  ///< see FlatnessCurvesSvg
std::string TimingsSvg(const FlattenReport& report);  ///< see FlatnessCurvesSvg

/// What WriteFlattenReport did.
struct WrittenReport {
  std::vector<std::filesystem::path> files;  ///< every file written, in writing order
  std::vector<std::string> warnings;         ///< reader warnings (e.g. truncated last line)
  bool png_written = false;                  ///< PNG copies of the plots were made
  int n_trials = 0;                          ///< trial records used
  int n_failed = 0;                          ///< of which failed
};

/// Reads run_dir/trials.jsonl (+ run_dir/run.json) and writes tables.md, summary.json,
/// rni.csv, sd_differences.csv, quality.csv, iterations.csv, flatness_curves.svg,
/// quality.svg, timings.svg (and .png copies when possible) into run_dir.
/// Throws cb::Error naming the file on unreadable or malformed input.
WrittenReport WriteFlattenReport(const std::filesystem::path& run_dir,
                                 const FlattenReportOptions& options = {});

}  // namespace cb::report
