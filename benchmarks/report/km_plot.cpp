#include "benchmarks/report/km_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "benchmarks/report/svg.h"

namespace cb::report {
namespace {

// The flattening report's method colours and dashes (flatten_report_plots.cpp), so that a
// method keeps its look across the report's figures.
struct GroupStyle {
  std::string color;
  std::string dash;
};

GroupStyle StyleOf(size_t index) {
  static const std::vector<GroupStyle> styles = {
      {"#d62728", ""}, {"#1f77b4", "6,4"}, {"#9467bd", "2,3"}, {"#17becf", "8,3,2,3"}};
  return styles[index % styles.size()];
}

// `color` ("#rrggbb") mixed with white, 1 - `keep` of the way: a band fill that leaves the
// curves and grid readable without relying on SVG opacity.
std::string Tint(const std::string& color, double keep) {
  unsigned r = 0, g = 0, b = 0;
  if (color.size() != 7 || std::sscanf(color.c_str(), "#%02x%02x%02x", &r, &g, &b) != 3) {
    return "#dddddd";
  }
  auto mix = [keep](unsigned c) {
    return static_cast<unsigned>(std::lround(255.0 - keep * (255.0 - c)));
  };
  char buf[8];
  std::snprintf(buf, sizeof(buf), "#%02x%02x%02x", mix(r), mix(g), mix(b));
  return buf;
}

// Where a group's curve ends on the plot: its last observation, clipped to the axis.
double EndOf(const stats::KaplanMeierCurve& c, double x_hi) { return std::min(c.max_time, x_hi); }

// The step function of value(step) (1 before the first event) from 0 to `end`, as data points.
template <typename Value>
std::vector<std::pair<double, double>> Steps(const stats::KaplanMeierCurve& c, double end,
                                             Value value) {
  std::vector<std::pair<double, double>> pts = {{0.0, 1.0}};
  double y = 1.0;
  for (const stats::KaplanMeierStep& s : c.steps) {
    if (s.time > end) break;
    pts.emplace_back(s.time, y);
    y = value(s);
    pts.emplace_back(s.time, y);
  }
  if (end > pts.back().first) pts.emplace_back(end, y);
  return pts;
}

std::string LegendText(const KaplanMeierGroup& g) {
  const stats::SurvivalQuantile m = stats::KaplanMeierMedian(g.curve);
  char median[32];
  if (std::isnan(m.time)) {
    std::snprintf(median, sizeof(median), "NR");
  } else {
    std::snprintf(median, sizeof(median), "%g", m.time);
  }
  char buf[96];
  std::snprintf(buf, sizeof(buf), " (n = %d, %d reached, median %s)", g.curve.n, g.curve.n_events,
                median);
  return g.label + buf;
}

constexpr double kLeft = 70, kTop = 50, kW = 440, kH = 300, kLegendW = 300;

void Draw(SvgDocument& doc, const std::vector<KaplanMeierGroup>& groups,
          const KaplanMeierPlotOptions& options) {
  double x_hi = options.x_max;
  if (!(x_hi > 0)) {
    x_hi = 1;
    for (const KaplanMeierGroup& g : groups) {
      if (g.curve.n > 0) x_hi = std::max(x_hi, g.curve.max_time);
    }
  }
  PlotFrame frame(&doc, kLeft, kTop, kW, kH, 0, x_hi, 0, 1);
  frame.SetMinXTickStep(1);
  frame.DrawAxes(options.x_label, options.y_label, "", 6, 5, 12);
  if (!options.title.empty()) doc.Text(20, 26, options.title, 15, "start", 0, true);

  auto to_pixels = [&frame](const std::vector<std::pair<double, double>>& pts) {
    std::vector<std::pair<double, double>> px;
    for (const auto& [x, y] : pts) px.emplace_back(frame.X(x), frame.Y(y));
    return px;
  };
  // bands first, so that every curve stays on top of every band
  if (options.ci_band) {
    for (size_t i = 0; i < groups.size(); ++i) {
      const stats::KaplanMeierCurve& c = groups[i].curve;
      if (c.n == 0 || c.steps.empty() || std::isnan(c.steps.front().ci_low)) continue;
      const double end = EndOf(c, x_hi);
      std::vector<std::pair<double, double>> band =
          Steps(c, end, [](const stats::KaplanMeierStep& s) { return s.ci_high; });
      const std::vector<std::pair<double, double>> low =
          Steps(c, end, [](const stats::KaplanMeierStep& s) { return s.ci_low; });
      band.insert(band.end(), low.rbegin(), low.rend());
      const std::string fill = Tint(StyleOf(i).color, 0.22);
      doc.Polygon(to_pixels(band), fill, Stroke{fill, 0.0, ""});
    }
  }
  for (size_t i = 0; i < groups.size(); ++i) {
    const stats::KaplanMeierCurve& c = groups[i].curve;
    if (c.n == 0) continue;
    const GroupStyle st = StyleOf(i);
    doc.Polyline(to_pixels(Steps(c, EndOf(c, x_hi),
                                 [](const stats::KaplanMeierStep& s) { return s.survival; })),
                 Stroke{st.color, 1.8, st.dash});
    for (const stats::CensorMark& m : c.censor_marks) {
      if (m.time > x_hi) break;
      const double x = frame.X(m.time), y = frame.Y(m.survival);
      doc.Line(x, y - 5, x, y + 5, Stroke{st.color, 1.2, ""});
    }
  }
  // legend: one line per group, then the censoring tick
  const double lx = kLeft + kW + 20;
  for (size_t i = 0; i < groups.size(); ++i) {
    const GroupStyle st = StyleOf(i);
    const double ly = kTop + 12 + i * 22.0;
    doc.Line(lx, ly, lx + 30, ly, Stroke{st.color, 1.8, st.dash});
    doc.Text(lx + 38, ly + 4, LegendText(groups[i]), 11);
  }
  const double ly = kTop + 12 + groups.size() * 22.0;
  doc.Line(lx + 15, ly - 5, lx + 15, ly + 5, Stroke{"#000000", 1.2, ""});
  doc.Text(lx + 38, ly + 4, "censored (not reached by then)", 11);
  if (options.ci_band) {
    double level = 0.95;
    for (const KaplanMeierGroup& g : groups) {
      if (g.curve.n > 0) {
        level = g.curve.ci_level;
        break;
      }
    }
    char buf[64];
    std::snprintf(buf, sizeof(buf), "pointwise %g %% band (log-log)", 100.0 * level);
    doc.Rect(lx + 5, ly + 14, 20, 10, Tint("#000000", 0.22));
    doc.Text(lx + 38, ly + 23, buf, 11);
  }
}

}  // namespace

std::string KaplanMeierSvg(const std::vector<KaplanMeierGroup>& groups,
                           const KaplanMeierPlotOptions& options) {
  SvgDocument doc(kLeft + kW + kLegendW, kTop + kH + 70);
  Draw(doc, groups, options);
  return doc.str();
}

void SaveKaplanMeierSvg(const std::filesystem::path& file,
                        const std::vector<KaplanMeierGroup>& groups,
                        const KaplanMeierPlotOptions& options) {
  SvgDocument doc(kLeft + kW + kLegendW, kTop + kH + 70);
  Draw(doc, groups, options);
  doc.Save(file);
}

}  // namespace cb::report
