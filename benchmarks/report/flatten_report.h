#pragma once
// The flattening benchmark report (thesis 3.7.2-3.7.3): from a run folder's trials.jsonl (and
// run.json) it derives per trial the times to four events (RNI-like: referee global flatness,
// referee-flat, own global, own local flatness at the level; right-censored at the last
// iteration when not reached, never imputed), stability (SD of differences, own measure) and
// quality / final state (own measure and referee); summarises them per method (Kaplan-Meier
// median, restricted mean and Wilson reach rate for the events; mean, t and bootstrap
// intervals for the figures), compares the methods (log-rank, paired Wilcoxon, McNemar), and
// writes tables.md, summary.json, CSVs and SVG (optionally PNG) plots beside the records.
// See docs/reports.md.

#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "benchmarks/report/trials.h"
#include "benchmarks/stats/stats.h"
#include "benchmarks/stats/survival.h"

namespace cb::report {

/// Options of the flattening report.
struct FlattenReportOptions {
  /// Flatness [%] whose first reach is the event of `own_global`, `own_local` and
  /// `referee_global` (thesis 3.7.3: "RNI to reach 50 %").
  double rni_threshold = 50.0;
  /// `referee_flat`: the referee's largest wrinkle height must be below this [m] (thesis 3.6
  /// halts when no wrinkle of 0.5 cm remains) ...
  double flat_max_wrinkle_height = 0.005;
  /// ... and the referee's coverage at least this (a flat sheet is 1).
  double flat_min_coverage = 0.9;
  /// Confidence level of every interval (t, bootstrap, Wilson, Kaplan-Meier, RMST).
  double ci_level = 0.95;
  /// Resamples and seed of the percentile bootstrap interval of each mean (stats.h).
  int bootstrap_resamples = 10000;
  std::uint64_t bootstrap_seed = 5489u;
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

/// The time-to-event figures of a trial, in report order:
///   referee_global  the referee's global_percent >= rni_threshold
///   referee_flat    the referee's max_wrinkle_height < flat_max_wrinkle_height and its
///                   coverage >= flat_min_coverage (no wrinkle of the thesis's 0.5 cm scale)
///   own_global      the method's own global_flatness >= rni_threshold (Table 3.1 "global")
///   own_local       the method's own local_flatness >= rni_threshold (Table 3.1 "local")
const std::vector<std::string>& EventNames();

/// "referee" or "own": who measures the event's condition ("" for an unknown name).
std::string EventMeasure(const std::string& event);

/// The event's condition in words with the options' thresholds, e.g. "referee global
/// flatness >= 50 %".
std::string EventDefinition(const std::string& event, const FlattenReportOptions& options);

/// One time-to-event figure of one trial: the first iteration at which the condition held, or
/// the trial is right-censored at its last iteration with the measure (no value is imputed).
struct EventTime {
  bool available = false;  ///< the trial recorded the measure (false: n/a, e.g. no referee)
  bool reached = false;    ///< the condition held at some recorded iteration
  /// reached: the first iter at which it held (0 = the initial state already met it);
  /// not reached: the iter of the last record with the measure (the time to the event is only
  /// known to exceed it); -1 when not available.
  int iter = -1;
  bool censored() const { return available && !reached; }
};

/// The figures of one trial (docs/reports.md, "Per-trial figures"). "own" figures are the
/// perception method's measures of itself; "referee" figures come from the ground truth.
struct TrialFigures {
  std::string trial_id;      ///< "<config>/<method>"
  std::string config;        ///< cloth state name
  int config_index = 0;      ///< 1-based state index
  std::uint64_t config_seed = 0;  ///< crumpling seed of the state
  std::string method;        ///< perception method
  std::string status;        ///< "ok" or "failed"
  std::string failure;       ///< failure message ("" when ok)
  std::string halt;          ///< halting reason
  int max_iterations = 0;    ///< the loop's cap
  int n_iterations = 0;      ///< iteration records (including iter 0)
  int last_iter = -1;        ///< iter of the last record (-1 when none)
  bool has_referee = false;  ///< some iteration carries referee figures
  /// By EventNames(); every name is present.
  std::map<std::string, EventTime> events;
  /// The named event; throws cb::Error for a name not in EventNames().
  const EventTime& Event(const std::string& name) const;
  // own measure
  int n_differences = 0;      ///< finite global_flatness[i+1] - global_flatness[i]
  double sd_differences = 0;  ///< their sample SD (NaN when fewer than 2) (Table 3.2)
  double best_global = 0;     ///< max own global_flatness [%] (NaN when none) (Fig. 3.12)
  double best_local = 0;      ///< max own local_flatness [%] (NaN when none)
  double final_global = 0;    ///< own global_flatness of the last iteration (NaN when none)
  double final_local = 0;     ///< own local_flatness of the last iteration (NaN when none)
  // referee (NaN when the trial has no referee figures)
  double referee_best_global = 0;               ///< max referee global_percent [%]
  double referee_final_global = 0;              ///< referee global_percent of the last record
  double referee_final_coverage = 0;            ///< referee coverage of the last record
  double referee_final_layered_fraction = 0;    ///< referee layered_fraction of the last record
  double referee_final_max_wrinkle_height = 0;  ///< [m] referee max_wrinkle_height, last record
  /// The referee's figures of iteration 0 (the initial state); absent without them.
  std::optional<bench::RefereeFigures> referee_initial;
  double wall_time_s = 0;  ///< trial wall time [s]
};

/// Per-trial figures; NaN flatness values (null in the file) are ignored.
TrialFigures ComputeTrialFigures(const TrialRecord& trial, const FlattenReportOptions& options);

/// A per-trial figure summarised per method and compared between methods (not a time to an
/// event: those are EventNames()).
struct FigureInfo {
  std::string name;     ///< e.g. "referee_final_global"
  std::string measure;  ///< "referee" or "own"
  std::string title;    ///< table label, e.g. "final global flatness [%]"
  int decimals = 2;     ///< table decimals
};

/// The compared per-trial figures, in report order: own_sd_differences (Table 3.2),
/// own_best_global, own_best_local (Fig. 3.12), own_final_global, own_final_local,
/// referee_best_global, referee_final_global, referee_final_coverage,
/// referee_final_layered_fraction, referee_final_max_wrinkle_mm (in mm).
const std::vector<FigureInfo>& Figures();

/// The value of a named figure (Figures()) of a trial; NaN when undefined or unknown.
double FigureValue(const TrialFigures& t, const std::string& figure);

/// One method's censoring-aware summary of one event over its ok trials with the measure.
struct EventSummary {
  std::string event;  ///< EventNames() entry
  int n = 0;          ///< trials on the curve: ok and with the measure
  int events = 0;     ///< of which reached the event
  int censored = 0;   ///< of which ended without it (n - events)
  int no_data = 0;    ///< ok trials without the measure (n/a; not on the curve)
  int failed = 0;     ///< failed trials (not on the curve; listed)
  double tau = 0;     ///< horizon of the restricted mean (the report's cap)
  stats::KaplanMeierCurve curve;   ///< Kaplan-Meier estimate of P(not yet reached by t)
  stats::SurvivalQuantile median;  ///< KM median with Brookmeyer-Crowley CI (NaN = not reached)
  stats::RestrictedMean rmst;      ///< restricted mean time to the event up to tau
  stats::ProportionInterval reach;  ///< events / n with the Wilson interval
};

/// One method's summary of one figure (Figures()) over its ok trials where it is defined.
struct FigureSummary {
  stats::Summary summary;            ///< n, mean, SD, median, Student t interval of the mean
  stats::BootstrapInterval bootstrap;  ///< percentile bootstrap interval of the mean
};

/// One method's figures.
struct MethodFigures {
  std::string method;                            ///< method name
  int n_ok = 0;                                  ///< trials with status ok (used below)
  int n_failed = 0;                              ///< failed trials (listed, not used)
  std::map<std::string, EventSummary> events;    ///< by event name
  std::map<std::string, FigureSummary> figures;  ///< by figure name
  std::map<std::string, int> halts;              ///< halting reason -> trials (ok and failed)
  /// Median timing [ms] over all iterations by name; perception stages as "stage:<name>".
  std::map<std::string, double> median_timings_ms;
};

/// A paired comparison of one figure between two methods over the states where both are ok
/// and the figure is defined for both.
struct PairedComparison {
  std::string figure;              ///< figure name
  std::string method_a;            ///< first method (d = a - b)
  std::string method_b;            ///< second method
  stats::WilcoxonResult wilcoxon;  ///< two-sided signed-rank test
};

/// The comparison of one event between two methods.
struct EventComparison {
  std::string event;     ///< event name
  std::string method_a;  ///< first method (d = a - b)
  std::string method_b;  ///< second method
  /// Log-rank test over both methods' curves (every ok trial with the measure).
  stats::LogRankResult log_rank;
  /// Wilcoxon signed-rank test of the event times on the states where both reached it.
  stats::WilcoxonResult both_reached;
  /// Exact McNemar test of reached / not reached on the states where both trials are ok and
  /// have the measure.
  stats::McNemarResult mcnemar;
};

/// The initial state of one cloth state: the referee's figures of iteration 0.
struct InitialState {
  int config_index = 0;
  std::string config;
  std::uint64_t seed = 0;
  std::string trial_id;  ///< the trial read (an ok one first, in method order)
  std::optional<bench::RefereeFigures> referee;  ///< absent when no trial has them
  /// Every trial of the state with iteration 0 referee figures gives the same global_percent
  /// and coverage (within 1e-9): they started from the same cloth.
  bool trials_agree = true;
};

/// Count, mean and range of one initial figure over the states that have it.
struct RangeSummary {
  int n = 0;
  double mean = 0;  ///< NaN when n = 0
  double min = 0;   ///< NaN when n = 0
  double max = 0;   ///< NaN when n = 0
};

/// The initial states, summarised (how hard the benchmark's states are).
struct InitialStatesSummary {
  RangeSummary global;         ///< referee global_percent [%]
  RangeSummary coverage;       ///< referee coverage
  RangeSummary layered;        ///< referee layered_fraction
  RangeSummary wrinkle_mm;     ///< referee max_wrinkle_height [mm]
  int n = 0;                   ///< states with referee figures at iteration 0
  int at_level = 0;            ///< of which start with referee global >= rni_threshold
  int flat = 0;                ///< of which start referee-flat (referee_flat's condition)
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
  std::vector<EventComparison> event_comparisons;    ///< methods[0] vs [1], each event
  std::vector<PairedComparison> paired;              ///< methods[0] vs [1], each figure
  std::vector<InitialState> initial_states;          ///< one per config, by index
  InitialStatesSummary initial_summary;              ///< over initial_states
  /// Horizon of the restricted means: the smallest max_iterations of the ok trials (the cap;
  /// else the largest recorded iter).
  double tau = 0;
  bool tau_uniform = true;     ///< every ok trial has max_iterations == tau
  bool per_experiment = true;  ///< configs.size() <= max_per_experiment_configs
  /// The figures of (config index, method), or null when that trial is absent.
  const TrialFigures* Find(int config_index, const std::string& method) const;
  /// The per-method figures of `method`, or null.
  const MethodFigures* FindMethod(const std::string& method) const;
};

/// Derives the report from records already read. Throws cb::Error when there are no trials
/// or the options are invalid.
FlattenReport BuildFlattenReport(TrialsFile data, nlohmann::json run,
                                 const FlattenReportOptions& options);

/// tables.md text. `png_note` says whether PNGs were written (and why not).
std::string FormatTablesMarkdown(const FlattenReport& report, const std::string& png_note);

/// summary.json content: the same figures, machine-readable.
nlohmann::json SummaryJson(const FlattenReport& report);

/// rni.csv (one row per trial and event: time, reached, censored), sd_differences.csv,
/// quality.csv (one row per trial, own and referee figures), iterations.csv (one row per trial
/// iteration, own and referee figures) contents.
std::string RniCsv(const FlattenReport& report);
std::string SdDifferencesCsv(const FlattenReport& report);  ///< see RniCsv
std::string QualityCsv(const FlattenReport& report);        ///< see RniCsv
std::string IterationsCsv(const FlattenReport& report);     ///< see RniCsv

/// flatness_curves.svg (thesis Fig. 3.11), quality.svg (Fig. 3.12) and timings.svg texts.
std::string FlatnessCurvesSvg(const FlattenReport& report);
std::string QualitySvg(const FlattenReport& report);  ///< see FlatnessCurvesSvg
std::string TimingsSvg(const FlattenReport& report);  ///< see FlatnessCurvesSvg

/// km_<event>.svg: the Kaplan-Meier curves of one event, one per method (km_plot.h).
std::string KaplanMeierEventSvg(const FlattenReport& report, const std::string& event);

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
/// quality.svg, timings.svg, km_<event>.svg for each EventNames() entry (and .png copies when
/// possible) into run_dir.
/// Throws cb::Error naming the file on unreadable or malformed input.
WrittenReport WriteFlattenReport(const std::filesystem::path& run_dir,
                                 const FlattenReportOptions& options = {});

}  // namespace cb::report
