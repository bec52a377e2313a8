// The report's SVG plots: flatness curves (thesis Fig. 3.11), quality scatter (Fig. 3.12) and
// median timings, drawn with the project's own SVG writer.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>

#include "benchmarks/report/flatten_report.h"
#include "benchmarks/report/svg.h"

namespace cb::report {
namespace {

// Colours follow the thesis's Fig. 3.11 (geometry: red global, yellow local; clustering: blue
// global, green local); further methods take the next entries.
struct MethodStyle {
  std::string global_color;
  std::string local_color;
  std::string dash;
  Marker quality_marker;
};

MethodStyle StyleOf(size_t method_index) {
  static const std::vector<MethodStyle> styles = {
      {"#d62728", "#e0a800", "", Marker::kCircle},
      {"#1f77b4", "#2ca02c", "6,4", Marker::kSquare},
      {"#9467bd", "#8c564b", "2,3", Marker::kTriangle},
      {"#17becf", "#7f7f7f", "8,3,2,3", Marker::kTriangle},
  };
  return styles[method_index % styles.size()];
}

const TrialRecord* RecordOf(const FlattenReport& r, int config_index, const std::string& method) {
  for (const TrialRecord& t : r.data.trials) {
    if (t.config_index == config_index && t.method == method) return &t;
  }
  return nullptr;
}

// Mean curve of one method over its ok trials; a trial that halted before iteration i
// contributes its last value (the cloth stays as it was left).
void MeanCurve(const FlattenReport& r, const std::string& method, bool global,
               std::vector<double>* xs, std::vector<double>* ys) {
  std::vector<const TrialRecord*> trials;
  int last = -1;
  for (const TrialRecord& t : r.data.trials) {
    if (t.method != method || t.status != "ok" || t.iterations.empty()) continue;
    trials.push_back(&t);
    last = std::max(last, t.iterations.back().iter);
  }
  for (int i = 0; i <= last; ++i) {
    double sum = 0;
    int n = 0;
    for (const TrialRecord* t : trials) {
      double v = std::nan("");
      for (const IterationRecord& it : t->iterations) {
        if (it.iter > i) break;
        const double f = global ? it.global_flatness : it.local_flatness;
        if (std::isfinite(f)) v = f;
      }
      if (std::isfinite(v)) {
        sum += v;
        ++n;
      }
    }
    xs->push_back(i);
    ys->push_back(n > 0 ? sum / n : std::nan(""));
  }
}

void Legend(SvgDocument* doc, const std::vector<std::string>& methods, double x, double y) {
  for (size_t m = 0; m < methods.size(); ++m) {
    const MethodStyle st = StyleOf(m);
    for (int g = 0; g < 2; ++g) {
      const std::string color = g == 0 ? st.global_color : st.local_color;
      const double x0 = x + (m * 2 + g) * 210.0;
      doc->Line(x0, y, x0 + 36, y, Stroke{color, 2.0, st.dash});
      doc->DrawMarker(g == 0 ? Marker::kCircle : Marker::kTriangle, x0 + 18, y, 7, color);
      doc->Text(x0 + 44, y + 4, methods[m] + (g == 0 ? " global" : " local"), 12);
    }
  }
}

}  // namespace

std::string FlatnessCurvesSvg(const FlattenReport& r) {
  const int n_single =
      std::min<int>(static_cast<int>(r.configs.size()), r.options.max_curve_panels);
  const bool mean_panel = static_cast<int>(r.configs.size()) > r.options.max_curve_panels;
  const int panels = n_single + (mean_panel ? 1 : 0);
  const int cols = std::min(4, std::max(1, panels));
  const int rows = (panels + cols - 1) / cols;
  // panel cell: 60 px left for the y axis, 300 x 190 plot, 50 px below for the x axis
  constexpr double kCellW = 380, kCellH = 280, kPlotW = 300, kPlotH = 190, kLeft = 62, kTop = 34;
  constexpr double kHeader = 70;
  SvgDocument doc(std::max(cols * kCellW, 4 * 210.0 + 40), kHeader + rows * kCellH);
  doc.Text(20, 24,
           "Flatness against iteration (cf. thesis Fig. 3.11): " +
               std::string(r.suite.empty() ? "run" : r.suite),
           15, "start", 0, true);
  Legend(&doc, r.methods, 24, 50);

  for (int p = 0; p < panels; ++p) {
    const double ox = (p % cols) * kCellW + kLeft;
    const double oy = kHeader + (p / cols) * kCellH + kTop;
    const bool is_mean = mean_panel && p == panels - 1;
    // x range: the longest trial shown in this panel
    int max_iter = 1;
    std::string title;
    if (is_mean) {
      for (const TrialRecord& t : r.data.trials) {
        if (t.status == "ok" && !t.iterations.empty()) {
          max_iter = std::max(max_iter, t.iterations.back().iter);
        }
      }
      title = "mean of " + std::to_string(r.configs.size()) + " states (ok trials)";
    } else {
      const auto& [index, name] = r.configs[p];
      title = name;
      for (const std::string& m : r.methods) {
        const TrialRecord* t = RecordOf(r, index, m);
        if (t != nullptr && !t->iterations.empty()) {
          max_iter = std::max(max_iter, t->iterations.back().iter);
        }
        if (t != nullptr && t->status != "ok") title += " (" + m + " failed)";
      }
    }
    PlotFrame frame(&doc, ox, oy, kPlotW, kPlotH, 0, max_iter, 0, 100);
    frame.SetMinXTickStep(1);
    frame.DrawAxes("iteration", "flatness [%]", title, 6, 5, 11);
    for (size_t m = 0; m < r.methods.size(); ++m) {
      const MethodStyle st = StyleOf(m);
      for (int g = 0; g < 2; ++g) {
        std::vector<double> xs, ys;
        if (is_mean) {
          MeanCurve(r, r.methods[m], g == 0, &xs, &ys);
        } else {
          const TrialRecord* t = RecordOf(r, r.configs[p].first, r.methods[m]);
          if (t == nullptr) continue;
          for (const IterationRecord& it : t->iterations) {
            xs.push_back(it.iter);
            ys.push_back(g == 0 ? it.global_flatness : it.local_flatness);
          }
        }
        const std::string color = g == 0 ? st.global_color : st.local_color;
        // markers only where they stay readable (thesis: circles global, triangles local)
        const Marker marker =
            xs.size() <= 40 ? (g == 0 ? Marker::kCircle : Marker::kTriangle) : Marker::kNone;
        frame.Series(xs, ys, Stroke{color, 1.6, st.dash}, marker, 5);
      }
    }
  }
  return doc.str();
}

std::string QualitySvg(const FlattenReport& r) {
  constexpr double kLeft = 75, kTop = 60, kW = 440, kH = 380;
  SvgDocument doc(kLeft + kW + 230, kTop + kH + 70);
  doc.Text(20, 26, "Best flatness per trial (cf. thesis Fig. 3.12)", 15, "start", 0, true);
  PlotFrame frame(&doc, kLeft, kTop, kW, kH, 0, 100, 0, 100);
  frame.DrawAxes("best global flatness [%]", "best local flatness [%]", "", 5, 5, 12);
  const bool label_points = r.configs.size() <= 20;
  for (size_t m = 0; m < r.methods.size(); ++m) {
    const MethodStyle st = StyleOf(m);
    std::vector<double> gx, ly;
    for (const TrialFigures& t : r.trials) {
      if (t.method != r.methods[m] || t.status != "ok") continue;
      if (!std::isfinite(t.best_global) || !std::isfinite(t.best_local)) continue;
      gx.push_back(t.best_global);
      ly.push_back(t.best_local);
      if (label_points) {
        doc.Text(frame.X(t.best_global) + 6, frame.Y(t.best_local) - 4,
                 std::to_string(t.config_index), 9, "start", 0, false, st.global_color);
      }
    }
    frame.Series(gx, ly, Stroke{st.global_color, 0.0, ""}, st.quality_marker, 8);
    // the method's mean as a large hollow marker
    const double mx = stats::Mean(gx), my = stats::Mean(ly);
    if (std::isfinite(mx) && std::isfinite(my)) {
      doc.DrawMarker(st.quality_marker, frame.X(mx), frame.Y(my), 16, st.global_color, false);
    }
    const double lx = kLeft + kW + 20, lyy = kTop + 20 + m * 44.0;
    doc.DrawMarker(st.quality_marker, lx + 8, lyy, 8, st.global_color);
    doc.Text(lx + 22, lyy + 4, r.methods[m] + " (one per trial)", 12);
    doc.DrawMarker(st.quality_marker, lx + 8, lyy + 20, 16, st.global_color, false);
    doc.Text(lx + 22, lyy + 24, r.methods[m] + " mean", 12);
  }
  if (label_points) {
    doc.Text(kLeft + kW + 20, kTop + 20 + r.methods.size() * 44.0 + 10, "numbers: state index", 11);
  }
  return doc.str();
}

std::string TimingsSvg(const FlattenReport& r) {
  // categories in pipeline order, then other names, then perception stages (sorted)
  const std::vector<std::string> fixed = {"capture", "parse", "flatness", "decide", "act"};
  std::set<std::string> all;
  for (const MethodFigures& m : r.per_method) {
    for (const auto& t : m.median_timings_ms) all.insert(t.first);
  }
  std::vector<std::string> cats;
  for (const std::string& f : fixed) {
    if (all.count(f)) cats.push_back(f);
  }
  for (const std::string& n : all) {
    if (std::find(fixed.begin(), fixed.end(), n) == fixed.end() && n.rfind("stage:", 0) != 0) {
      cats.push_back(n);
    }
  }
  for (const std::string& n : all) {
    if (n.rfind("stage:", 0) == 0) cats.push_back(n);
  }
  constexpr double kLabelW = 190, kPlotW = 420, kTop = 70, kBar = 13;
  const double row_h = r.methods.size() * kBar + 10;
  const double plot_h = std::max(1.0, static_cast<double>(cats.size())) * row_h;
  SvgDocument doc(kLabelW + kPlotW + 190, kTop + plot_h + 70);
  doc.Text(20, 26, "Median timings per iteration [ms]", 15, "start", 0, true);
  if (cats.empty()) {
    doc.Text(kLabelW, kTop + 20, "no timings recorded", 13);
    return doc.str();
  }
  // log scale: a settled action takes seconds, a perception stage milliseconds
  double min_ms = std::numeric_limits<double>::infinity(), max_ms = 0;
  for (const MethodFigures& m : r.per_method) {
    for (const auto& t : m.median_timings_ms) {
      if (t.second > 0) min_ms = std::min(min_ms, t.second);
      max_ms = std::max(max_ms, t.second);
    }
  }
  if (!(max_ms > 0)) min_ms = max_ms = 1;
  const double lo = std::floor(std::log10(min_ms));
  const double hi = std::max(lo + 1, std::ceil(std::log10(max_ms) + 1e-9));
  PlotFrame frame(&doc, kLabelW, kTop, kPlotW, plot_h, lo, hi, 0, 1);
  frame.DrawAxes("", "", "", 0, 0, 11);
  const Stroke grid{"#dddddd", 0.7, ""};
  for (double e = lo; e <= hi + 1e-9; e += 1) {
    doc.Line(frame.X(e), kTop, frame.X(e), kTop + plot_h, grid);
    doc.Text(frame.X(e), kTop + plot_h + 16, FormatTick(std::pow(10.0, e)), 11, "middle");
  }
  doc.Text(kLabelW + 0.5 * kPlotW, kTop + plot_h + 40, "median time [ms] (log scale)", 11,
           "middle");
  for (size_t c = 0; c < cats.size(); ++c) {
    const double y0 = kTop + c * row_h + 5;
    const std::string label =
        cats[c].rfind("stage:", 0) == 0 ? "stage " + cats[c].substr(6) : cats[c];
    doc.Text(kLabelW - 8, y0 + 0.5 * r.methods.size() * kBar + 4, label, 11, "end");
    for (size_t m = 0; m < r.per_method.size(); ++m) {
      const auto it = r.per_method[m].median_timings_ms.find(cats[c]);
      if (it == r.per_method[m].median_timings_ms.end()) continue;
      const double v = std::max(it->second, std::pow(10.0, lo));
      const double w = frame.X(std::log10(v)) - kLabelW;
      const double y = y0 + m * kBar;
      doc.Rect(kLabelW, y, std::max(0.5, w), kBar - 2, StyleOf(m).global_color);
      char buf[32];
      std::snprintf(buf, sizeof(buf), "%.2f", it->second);
      doc.Text(kLabelW + w + 4, y + kBar - 4, buf, 9);
    }
  }
  for (size_t m = 0; m < r.methods.size(); ++m) {
    const double lx = kLabelW + kPlotW + 20, ly = kTop + 10 + m * 20.0;
    doc.Rect(lx, ly - 9, 12, 12, StyleOf(m).global_color);
    doc.Text(lx + 18, ly + 2, r.methods[m], 12);
  }
  return doc.str();
}

}  // namespace cb::report
