#pragma once
// Kaplan-Meier plots of time-to-event figures (e.g. the iteration at which a trial first reached
// 50 % flatness, censored at the last iteration of trials that never did): one step curve per
// labelled group of the fraction not yet reached against iteration, with a tick at each
// censoring and optionally the pointwise confidence band, drawn with the report's SVG writer.

#include <filesystem>
#include <string>
#include <vector>

#include "benchmarks/stats/survival.h"

namespace cb::report {

/// One curve of the plot.
struct KaplanMeierGroup {
  std::string label;              ///< legend text, e.g. the method's name
  stats::KaplanMeierCurve curve;  ///< from stats::KaplanMeier
};

/// Layout and content of a Kaplan-Meier plot.
struct KaplanMeierPlotOptions {
  std::string title = "Trials not yet at the level";
  std::string x_label = "iteration";
  std::string y_label = "fraction not yet reached";
  /// Right end of the x axis; 0: the largest max_time of the groups (at least 1).
  double x_max = 0;
  /// Shade each curve's pointwise confidence band (stats::KaplanMeier's log(-log) band).
  bool ci_band = false;
};

/// The plot as an SVG document. Each group with observations is drawn as exactly one polyline:
/// the right-continuous step function from (0, 1) through each event time t_j (a vertical drop
/// to S(t_j)), held to the group's last observation. Each distinct censoring time gets a
/// vertical tick of the group's colour at the curve's height there (the usual "+" marks).
/// With `ci_band`, a light polygon of the stepped band is drawn beneath the curve. The legend
/// gives n, the number of events and the median (stats::KaplanMeierMedian; "NR" when not
/// reached). Colours and dashes follow the flattening report's method styles.
std::string KaplanMeierSvg(const std::vector<KaplanMeierGroup>& groups,
                           const KaplanMeierPlotOptions& options = {});

/// Writes KaplanMeierSvg to `file`; throws cb::Error naming the file when it cannot be written.
void SaveKaplanMeierSvg(const std::filesystem::path& file,
                        const std::vector<KaplanMeierGroup>& groups,
                        const KaplanMeierPlotOptions& options = {});

}  // namespace cb::report
