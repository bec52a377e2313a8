#include "benchmarks/report/flatten_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <set>
#include <sstream>

#include "benchmarks/report/km_plot.h"
#include "benchmarks/report/svg.h"
#include "cell/error.h"

namespace cb::report {
namespace {

using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Thesis reference values (Li Sun, ch. 3.7.3): Table 3.1, Table 3.2 and the averages quoted
// with Fig. 3.12, for printing beside ours.
struct ThesisRow {
  const char* label;
  std::vector<double> values;
  double average;
  double sd;
};
const std::vector<ThesisRow>& ThesisTable31() {
  static const std::vector<ThesisRow> rows = {
      {"Clustering (global)", {27, 8, 7, 13, 10, 13, 7, 8}, 11.625, 6.675},
      {"Geometry (global)", {11, 6, 6, 14, 10, 15, 5, 5}, 9.0, 4.071},
      {"Clustering (local)", {12, 12, 7, 20, 10, 12, 6, 8}, 10.875, 4.390},
      {"Geometry (local)", {7, 7, 18, 14, 9, 9, 10, 9}, 10.375, 3.777},
  };
  return rows;
}
const std::vector<ThesisRow>& ThesisTable32() {
  static const std::vector<ThesisRow> rows = {
      {"Clustering", {2.67, 11.54, 7.78, 10.40, 8.29, 10.04, 9.64, 12.10}, 9.10, 2.965},
      {"Geometry", {4.26, 4.97, 5.67, 4.18, 5.71, 3.87, 6.07, 7.10}, 5.23, 1.108},
  };
  return rows;
}
// Fig. 3.12 averages of the best flatness [%] (thesis 3.7.3 text).
constexpr double kThesisBestGlobalGeometry = 64.03;
constexpr double kThesisBestGlobalClustering = 62.72;
constexpr double kThesisBestLocalGeometry = 94.92;
constexpr double kThesisBestLocalClustering = 62.69;

std::string Fmt(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

std::string FmtP(double p) {
  if (!std::isfinite(p)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof(buf), p < 1e-4 ? "%.2e" : "%.4f", p);
  return buf;
}

std::string Capitalised(const std::string& s) {
  std::string out = s;
  if (!out.empty() && out[0] >= 'a' && out[0] <= 'z') out[0] = static_cast<char>(out[0] - 32);
  return out;
}

int MethodRank(const std::string& m) {
  if (m == "geometry") return 0;
  if (m == "clustering") return 1;
  return 2;
}

double Median(std::vector<double> v) { return stats::Median(v); }

json NumOrNull(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string CsvNum(double v) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.10g", v);
  return buf;
}

std::string CsvStr(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string MdEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|')
      out += "\\|";
    else if (c == '\n' || c == '\r')
      out += ' ';
    else
      out += c;
  }
  return out;
}

void WriteText(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw cb::Error(file.string() + ": cannot write");
  out << text;
  if (!out) throw cb::Error(file.string() + ": write failed");
}

}  // namespace

bool FlattenReportOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& msg) {
    if (why) *why = msg;
    return false;
  };
  if (!(rni_threshold >= 0.0 && rni_threshold <= 100.0)) {
    return fail("rni_threshold must be in [0, 100] %");
  }
  if (!(flat_max_wrinkle_height > 0.0) || !std::isfinite(flat_max_wrinkle_height)) {
    return fail("flat_max_wrinkle_height must be a positive height [m]");
  }
  if (!(flat_min_coverage >= 0.0 && flat_min_coverage <= 1.0)) {
    return fail("flat_min_coverage must be in [0, 1]");
  }
  if (!(ci_level > 0.0 && ci_level < 1.0)) return fail("ci_level must be in (0, 1)");
  if (bootstrap_resamples < 1) return fail("bootstrap_resamples must be >= 1");
  if (max_per_experiment_configs < 1) return fail("max_per_experiment_configs must be >= 1");
  if (max_curve_panels < 1) return fail("max_curve_panels must be >= 1");
  return true;
}

const std::vector<std::string>& EventNames() {
  static const std::vector<std::string> names = {"referee_global", "referee_flat", "own_global",
                                                 "own_local"};
  return names;
}

std::string EventMeasure(const std::string& event) {
  if (event.rfind("referee_", 0) == 0) return "referee";
  if (event.rfind("own_", 0) == 0) return "own";
  return "";
}

std::string EventDefinition(const std::string& event, const FlattenReportOptions& o) {
  const std::string level = Fmt(o.rni_threshold, 0) + " %";
  if (event == "referee_global") return "referee global flatness >= " + level;
  if (event == "referee_flat") {
    return "referee max wrinkle height < " + Fmt(1000.0 * o.flat_max_wrinkle_height, 1) +
           " mm and referee coverage >= " + Fmt(o.flat_min_coverage, 2);
  }
  if (event == "own_global") return "own global flatness >= " + level;
  if (event == "own_local") return "own local flatness >= " + level;
  return event;
}

const EventTime& TrialFigures::Event(const std::string& name) const {
  const auto it = events.find(name);
  if (it == events.end()) throw cb::Error("unknown time-to-event figure '" + name + "'");
  return it->second;
}

namespace {

// The condition of `event` at one iteration; nullopt when the iteration lacks the measure.
std::optional<bool> EventHolds(const std::string& event, const IterationRecord& it,
                               const FlattenReportOptions& o) {
  if (event == "own_global") return it.global_flatness >= o.rni_threshold;  // NaN: false
  if (event == "own_local") return it.local_flatness >= o.rni_threshold;
  if (!it.referee) return std::nullopt;
  if (event == "referee_global") return it.referee->global_percent >= o.rni_threshold;
  if (event == "referee_flat") {
    return it.referee->max_wrinkle_height < o.flat_max_wrinkle_height &&
           it.referee->coverage >= o.flat_min_coverage;
  }
  return std::nullopt;
}

// First iteration where the condition holds; else censored at the last one with the measure.
EventTime TimeToEvent(const std::string& event, const TrialRecord& trial,
                      const FlattenReportOptions& o) {
  EventTime e;
  // iterations are sorted by iter (the reader guarantees it)
  for (const IterationRecord& it : trial.iterations) {
    const std::optional<bool> holds = EventHolds(event, it, o);
    if (!holds) continue;
    e.available = true;
    e.iter = it.iter;
    if (*holds) {
      e.reached = true;
      break;
    }
  }
  return e;
}

// NaN-safe running maximum: NaN values are skipped.
void Max(double v, double* m) {
  if (std::isfinite(v) && !(v <= *m)) *m = v;
}

}  // namespace

TrialFigures ComputeTrialFigures(const TrialRecord& trial, const FlattenReportOptions& options) {
  TrialFigures f;
  f.trial_id = trial.trial_id;
  f.config = trial.config;
  f.config_index = trial.config_index;
  f.config_seed = trial.config_seed;
  f.method = trial.method;
  f.status = trial.status;
  f.failure = trial.failure;
  f.halt = trial.halt;
  f.max_iterations = trial.max_iterations;
  f.n_iterations = static_cast<int>(trial.iterations.size());
  f.last_iter = trial.iterations.empty() ? -1 : trial.iterations.back().iter;
  f.wall_time_s = trial.wall_time_s;
  for (const std::string& ev : EventNames()) f.events[ev] = TimeToEvent(ev, trial, options);

  f.best_global = f.best_local = f.final_global = f.final_local = kNaN;
  f.referee_best_global = f.referee_final_global = f.referee_final_coverage = kNaN;
  f.referee_final_layered_fraction = f.referee_final_max_wrinkle_height = kNaN;
  const bench::RefereeFigures* last_referee = nullptr;
  for (const IterationRecord& it : trial.iterations) {
    Max(it.global_flatness, &f.best_global);
    Max(it.local_flatness, &f.best_local);
    if (it.referee) {
      f.has_referee = true;
      Max(it.referee->global_percent, &f.referee_best_global);
      last_referee = &*it.referee;
      if (it.iter == 0) f.referee_initial = it.referee;
    }
  }
  if (!trial.iterations.empty()) {
    f.final_global = trial.iterations.back().global_flatness;
    f.final_local = trial.iterations.back().local_flatness;
  }
  if (last_referee != nullptr) {
    f.referee_final_global = last_referee->global_percent;
    f.referee_final_coverage = last_referee->coverage;
    f.referee_final_layered_fraction = last_referee->layered_fraction;
    f.referee_final_max_wrinkle_height = last_referee->max_wrinkle_height;
  }
  std::vector<double> diffs;
  for (size_t i = 1; i < trial.iterations.size(); ++i) {
    const double d = trial.iterations[i].global_flatness - trial.iterations[i - 1].global_flatness;
    if (std::isfinite(d)) diffs.push_back(d);
  }
  f.n_differences = static_cast<int>(diffs.size());
  f.sd_differences = stats::SampleSd(diffs);
  return f;
}

const std::vector<FigureInfo>& Figures() {
  static const std::vector<FigureInfo> figures = {
      {"own_sd_differences", "own", "SD of differences of global flatness", 2},
      {"own_best_global", "own", "best global flatness [%]", 2},
      {"own_best_local", "own", "best local flatness [%]", 2},
      {"own_final_global", "own", "final global flatness [%]", 2},
      {"own_final_local", "own", "final local flatness [%]", 2},
      {"referee_best_global", "referee", "best global flatness [%]", 2},
      {"referee_final_global", "referee", "final global flatness [%]", 2},
      {"referee_final_coverage", "referee", "final coverage", 3},
      {"referee_final_layered_fraction", "referee", "final layered fraction", 3},
      {"referee_final_max_wrinkle_mm", "referee", "final max wrinkle height [mm]", 2},
  };
  return figures;
}

double FigureValue(const TrialFigures& t, const std::string& figure) {
  if (figure == "own_sd_differences") return t.sd_differences;
  if (figure == "own_best_global") return t.best_global;
  if (figure == "own_best_local") return t.best_local;
  if (figure == "own_final_global") return t.final_global;
  if (figure == "own_final_local") return t.final_local;
  if (figure == "referee_best_global") return t.referee_best_global;
  if (figure == "referee_final_global") return t.referee_final_global;
  if (figure == "referee_final_coverage") return t.referee_final_coverage;
  if (figure == "referee_final_layered_fraction") return t.referee_final_layered_fraction;
  if (figure == "referee_final_max_wrinkle_mm") return 1000.0 * t.referee_final_max_wrinkle_height;
  return kNaN;
}

const TrialFigures* FlattenReport::Find(int config_index, const std::string& method) const {
  for (const TrialFigures& t : trials) {
    if (t.config_index == config_index && t.method == method) return &t;
  }
  return nullptr;
}

const MethodFigures* FlattenReport::FindMethod(const std::string& method) const {
  for (const MethodFigures& m : per_method) {
    if (m.method == method) return &m;
  }
  return nullptr;
}

namespace {

RangeSummary Range(const std::vector<double>& v) {
  RangeSummary r;
  r.n = static_cast<int>(v.size());
  r.mean = stats::Mean(v);
  r.min = r.max = kNaN;
  if (!v.empty()) {
    r.min = *std::min_element(v.begin(), v.end());
    r.max = *std::max_element(v.begin(), v.end());
  }
  return r;
}

bool SameFigure(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) ||
         std::fabs(a - b) <= 1e-9 * std::max({1.0, std::fabs(a), std::fabs(b)});
}

}  // namespace

FlattenReport BuildFlattenReport(TrialsFile data, json run, const FlattenReportOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw cb::Error("report options: " + why);
  if (data.trials.empty()) throw cb::Error(data.path.string() + ": no trial records");
  FlattenReport r;
  r.options = options;
  r.run = std::move(run);
  r.data = std::move(data);

  std::set<std::string> method_set;
  std::map<int, std::string> config_names;
  for (const TrialRecord& t : r.data.trials) {
    method_set.insert(t.method);
    const auto [it, inserted] = config_names.emplace(t.config_index, t.config);
    if (!inserted && it->second != t.config) {
      throw cb::Error(r.data.path.string() + ":" + std::to_string(t.line) + ": config_index " +
                      std::to_string(t.config_index) + " names both '" + it->second + "' and '" +
                      t.config + "'");
    }
  }
  r.methods.assign(method_set.begin(), method_set.end());
  std::stable_sort(
      r.methods.begin(), r.methods.end(),
      [](const std::string& a, const std::string& b) { return MethodRank(a) < MethodRank(b); });
  r.configs.assign(config_names.begin(), config_names.end());
  r.per_experiment = static_cast<int>(r.configs.size()) <= options.max_per_experiment_configs;

  if (r.run.is_object() && r.run.contains("suite") && r.run["suite"].is_string()) {
    r.suite = r.run["suite"].get<std::string>();
  } else {
    r.suite = r.data.trials.front().suite;
  }

  for (const TrialRecord& t : r.data.trials) r.trials.push_back(ComputeTrialFigures(t, options));
  std::map<std::string, int> rank_of;
  for (size_t i = 0; i < r.methods.size(); ++i) rank_of[r.methods[i]] = static_cast<int>(i);
  std::stable_sort(r.trials.begin(), r.trials.end(),
                   [&](const TrialFigures& a, const TrialFigures& b) {
                     if (a.config_index != b.config_index) return a.config_index < b.config_index;
                     return rank_of[a.method] < rank_of[b.method];
                   });

  // the horizon of the restricted means: the cap, the same for every method
  int cap = 0, largest_cap = 0, largest_iter = 0;
  for (const TrialFigures& t : r.trials) {
    if (t.status != "ok") continue;
    largest_iter = std::max(largest_iter, t.last_iter);
    if (t.max_iterations <= 0) continue;
    cap = cap == 0 ? t.max_iterations : std::min(cap, t.max_iterations);
    largest_cap = std::max(largest_cap, t.max_iterations);
  }
  r.tau = cap > 0 ? cap : largest_iter;
  r.tau_uniform = cap == largest_cap;

  const stats::BootstrapOptions boot{options.bootstrap_resamples, options.bootstrap_seed,
                                     options.ci_level};
  for (const std::string& m : r.methods) {
    MethodFigures mf;
    mf.method = m;
    std::map<std::string, std::vector<double>> values;
    std::map<std::string, std::vector<stats::SurvivalObservation>> observations;
    std::map<std::string, std::vector<double>> timings;
    for (const std::string& ev : EventNames()) {
      mf.events[ev].event = ev;
      mf.events[ev].tau = r.tau;
    }
    for (const TrialFigures& t : r.trials) {
      if (t.method != m) continue;
      ++mf.halts[t.halt];
      if (t.status != "ok") {
        ++mf.n_failed;
        for (const std::string& ev : EventNames()) ++mf.events[ev].failed;
        continue;
      }
      ++mf.n_ok;
      for (const std::string& ev : EventNames()) {
        const EventTime& e = t.Event(ev);
        EventSummary& es = mf.events[ev];
        if (!e.available) {
          ++es.no_data;
          continue;
        }
        ++es.n;
        ++(e.reached ? es.events : es.censored);
        observations[ev].push_back({static_cast<double>(e.iter), e.reached});
      }
      for (const FigureInfo& fig : Figures()) {
        const double v = FigureValue(t, fig.name);
        if (std::isfinite(v)) values[fig.name].push_back(v);
      }
    }
    for (const std::string& ev : EventNames()) {
      EventSummary& es = mf.events[ev];
      es.curve = stats::KaplanMeier(observations[ev], options.ci_level);
      es.median = stats::KaplanMeierMedian(es.curve);
      es.rmst = stats::RestrictedMeanSurvival(es.curve, r.tau, options.ci_level);
      es.reach = stats::WilsonInterval(es.events, es.n, options.ci_level);
    }
    for (const TrialRecord& t : r.data.trials) {
      if (t.method != m) continue;
      for (const IterationRecord& it : t.iterations) {
        for (const auto& [name, ms] : it.timings_ms) {
          // the runner writes act = 0 (and decide = 0 when it halted before deciding) where
          // no action was taken: placeholders, not measurements
          if (name == "act" && !it.has_action) continue;
          if (name == "decide" && !it.has_action && ms == 0.0) continue;
          timings[name].push_back(ms);
        }
        for (const auto& [name, ms] : it.stage_timings_ms) timings["stage:" + name].push_back(ms);
      }
    }
    for (const FigureInfo& fig : Figures()) {
      FigureSummary& fs = mf.figures[fig.name];
      fs.summary = stats::Summarize(values[fig.name], options.ci_level);
      fs.bootstrap = stats::BootstrapMeanInterval(values[fig.name], boot);
    }
    for (const auto& [name, v] : timings) mf.median_timings_ms[name] = Median(v);
    r.per_method.push_back(std::move(mf));
  }

  if (r.methods.size() >= 2) {
    const std::string& a = r.methods[0];
    const std::string& b = r.methods[1];
    // the states where both trials are ok
    std::vector<std::pair<const TrialFigures*, const TrialFigures*>> pairs;
    for (const auto& [index, name] : r.configs) {
      const TrialFigures* ta = r.Find(index, a);
      const TrialFigures* tb = r.Find(index, b);
      if (!ta || !tb || ta->status != "ok" || tb->status != "ok") continue;
      pairs.emplace_back(ta, tb);
    }
    for (const std::string& ev : EventNames()) {
      EventComparison c;
      c.event = ev;
      c.method_a = a;
      c.method_b = b;
      std::vector<stats::SurvivalObservation> oa, ob;
      for (const TrialFigures& t : r.trials) {
        if (t.status != "ok" || !t.Event(ev).available) continue;
        const stats::SurvivalObservation o{static_cast<double>(t.Event(ev).iter),
                                           t.Event(ev).reached};
        if (t.method == a) oa.push_back(o);
        if (t.method == b) ob.push_back(o);
      }
      c.log_rank = stats::LogRankTest(oa, ob);
      std::vector<double> xa, xb;
      std::vector<bool> ra, rb;
      for (const auto& [ta, tb] : pairs) {
        const EventTime& ea = ta->Event(ev);
        const EventTime& eb = tb->Event(ev);
        if (!ea.available || !eb.available) continue;
        ra.push_back(ea.reached);
        rb.push_back(eb.reached);
        if (ea.reached && eb.reached) {
          xa.push_back(ea.iter);
          xb.push_back(eb.iter);
        }
      }
      c.both_reached = stats::WilcoxonSignedRank(xa, xb);
      c.mcnemar = stats::McNemarExact(ra, rb);
      r.event_comparisons.push_back(c);
    }
    for (const FigureInfo& fig : Figures()) {
      std::vector<double> xa, xb;
      for (const auto& [ta, tb] : pairs) {
        const double va = FigureValue(*ta, fig.name);
        const double vb = FigureValue(*tb, fig.name);
        if (!std::isfinite(va) || !std::isfinite(vb)) continue;
        xa.push_back(va);
        xb.push_back(vb);
      }
      r.paired.push_back({fig.name, a, b, stats::WilcoxonSignedRank(xa, xb)});
    }
  }

  // initial states: iteration 0 of the state's trials (an ok one first, in method order)
  std::vector<double> g0, c0, l0, w0;
  for (const auto& [index, name] : r.configs) {
    InitialState s;
    s.config_index = index;
    s.config = name;
    for (int pass = 0; pass < 2; ++pass) {
      for (const TrialFigures& t : r.trials) {
        if (t.config_index != index || (pass == 0) != (t.status == "ok")) continue;
        if (s.trial_id.empty()) {
          s.trial_id = t.trial_id;
          s.seed = t.config_seed;
        }
        if (!t.referee_initial) continue;
        if (!s.referee) {
          s.referee = t.referee_initial;
          s.trial_id = t.trial_id;
          s.seed = t.config_seed;
        } else if (!SameFigure(s.referee->global_percent, t.referee_initial->global_percent) ||
                   !SameFigure(s.referee->coverage, t.referee_initial->coverage)) {
          s.trials_agree = false;
        }
      }
    }
    if (s.referee) {
      const bench::RefereeFigures& f = *s.referee;
      ++r.initial_summary.n;
      if (std::isfinite(f.global_percent)) g0.push_back(f.global_percent);
      if (std::isfinite(f.coverage)) c0.push_back(f.coverage);
      if (std::isfinite(f.layered_fraction)) l0.push_back(f.layered_fraction);
      if (std::isfinite(f.max_wrinkle_height)) w0.push_back(1000.0 * f.max_wrinkle_height);
      r.initial_summary.at_level += f.global_percent >= options.rni_threshold;
      r.initial_summary.flat += f.max_wrinkle_height < options.flat_max_wrinkle_height &&
                                f.coverage >= options.flat_min_coverage;
    }
    r.initial_states.push_back(s);
  }
  r.initial_summary.global = Range(g0);
  r.initial_summary.coverage = Range(c0);
  r.initial_summary.layered = Range(l0);
  r.initial_summary.wrinkle_mm = Range(w0);
  return r;
}

// ---------------------------------------------------------------------------------------------
// tables.md

namespace {

constexpr size_t kMaxRunCell = 400;  // characters of a run.json value in one table row

std::string RunValue(const json& v) {
  std::string s = v.is_string() ? v.get<std::string>() : v.dump();
  if (s.size() > kMaxRunCell) s = s.substr(0, kMaxRunCell) + " ...";
  return "`" + MdEscape(s) + "`";
}

// A time (iterations) as printed: integers plain, KM midpoints with one decimal.
std::string FmtTime(double t) {
  if (!std::isfinite(t)) return "NR";
  return std::fabs(t - std::round(t)) < 1e-9 ? Fmt(t, 0) : Fmt(t, 1);
}

// One cell of a per-experiment time-to-event table.
std::string EventCell(const TrialFigures* t, const std::string& ev) {
  if (t == nullptr) return "-";
  if (t->status != "ok") return "failed";
  const EventTime& e = t->Event(ev);
  if (!e.available) return "n/a";
  if (e.reached) return std::to_string(e.iter);
  // appended piecewise: GCC 12 warns falsely (-Wrestrict) on ">" + temporary
  std::string cell = ">";
  cell += std::to_string(e.iter);
  cell += " (c)";
  return cell;
}

// "7 [3, NR]", "not reached [12, NR]", "n/a" for an empty curve.
std::string MedianCell(const EventSummary& s) {
  if (s.n == 0) return "n/a";
  const std::string m = std::isnan(s.median.time) ? "not reached" : FmtTime(s.median.time);
  return m + " [" + FmtTime(s.median.ci_low) + ", " + FmtTime(s.median.ci_high) + "]";
}

std::string RmstCell(const EventSummary& s) {
  if (s.n == 0 || !std::isfinite(s.rmst.rmst)) return "n/a";
  return Fmt(s.rmst.rmst, 2) + " [" + Fmt(s.rmst.ci_low, 2) + ", " + Fmt(s.rmst.ci_high, 2) + "]" +
         (s.rmst.extrapolated ? " (h)" : "");
}

std::string ReachCell(const EventSummary& s) {
  if (s.n == 0) return "n/a";
  return std::to_string(s.events) + "/" + std::to_string(s.n) + " = " + Fmt(100 * s.reach.rate, 0) +
         " % [" + Fmt(100 * s.reach.low, 0) + ", " + Fmt(100 * s.reach.high, 0) + "] %";
}

std::string WilcoxonMethod(const stats::WilcoxonResult& w) {
  return w.n == 0 ? "no test" : w.exact ? "exact" : "normal approx.";
}

std::string Pct(double level) { return std::to_string(static_cast<int>(std::lround(100 * level))); }

void HeaderSection(const FlattenReport& r, const std::string& png_note, std::ostringstream& md) {
  md << "# Flattening benchmark report: " << (r.suite.empty() ? "(unknown suite)" : r.suite)
     << "\n\n## How this was produced\n\n";
  if (r.run.is_object() && !r.run.empty()) {
    md << "From `run.json` (the runner's record of the run):\n\n| field | value |\n| --- | --- |\n";
    // nested objects become dotted keys (options.policy.speed); arrays stay compact JSON
    bool cut = false;
    std::function<void(const std::string&, const json&)> row = [&](const std::string& key,
                                                                   const json& value) {
      if (value.is_object() && !value.empty()) {
        for (const auto& [k, v] : value.items()) row(key + "." + k, v);
        return;
      }
      const std::string cell = RunValue(value);
      cut = cut || cell.size() > kMaxRunCell;
      md << "| " << MdEscape(key) << " | " << cell << " |\n";
    };
    for (const auto& [key, value] : r.run.items()) row(key, value);
    md << "\n";
    if (cut) md << "(Long values are cut here; `summary.json` holds run.json in full.)\n\n";
  } else {
    md << "No `run.json` beside the records: suite, git revision, seeds, options, date and "
          "machine of the run are unknown.\n\n";
  }
  int n_failed = 0, n_referee = 0;
  for (const TrialFigures& t : r.trials) {
    n_failed += t.status != "ok";
    n_referee += t.has_referee;
  }
  md << "Records: `" << r.data.path.filename().string() << "`, " << r.trials.size() << " trials ("
     << r.trials.size() - n_failed << " ok, " << n_failed << " failed), " << r.configs.size()
     << " cloth states, methods: ";
  for (size_t i = 0; i < r.methods.size(); ++i) md << (i ? ", " : "") << r.methods[i];
  md << "; " << n_referee << " of " << r.trials.size() << " trials carry referee figures.\n\n";
  md << "Regenerated by `clothbench report` from the records alone. Two measures are reported "
        "side by side, each labelled: **referee** = figures of the cloth from the simulator's "
        "ground truth (benchmarks/referee/: coverage, layers, wrinkle heights, global flatness "
        "of an ideal render), computed by no perception method; **own** = the perception "
        "method's measure of its own frames (the thesis's figures). Times to an event are "
        "right-censored, never imputed: a trial that ended without the event is shown as "
        "`>N (c)` (N = its last iteration) and enters Kaplan-Meier curves, restricted means and "
        "log-rank tests as censored at N. Failed trials are counted and listed, and left out of "
        "every figure. "
     << png_note << "\n\n";
  if (!r.data.warnings.empty()) {
    md << "Reader warnings:\n\n";
    for (const std::string& w : r.data.warnings) md << "- " << MdEscape(w) << "\n";
    md << "\n";
  }
}

void InitialStatesSection(const FlattenReport& r, std::ostringstream& md) {
  const std::string level = Fmt(r.options.rni_threshold, 0);
  md << "## Initial states (referee, iteration 0)\n\n"
     << "How hard the states are, judged by the referee on the cloth as each trial found it.\n\n"
     << "| state | seed | referee global [%] | referee coverage | referee layered fraction | "
        "referee max layers | referee max wrinkle height [mm] | >= "
     << level << " % referee global |\n| --- | ---: | ---: | ---: | ---: | ---: | ---: | --- |\n";
  bool disagree = false;
  for (const InitialState& s : r.initial_states) {
    md << "| " << MdEscape(s.config) << (s.trials_agree ? "" : " (*)") << " | " << s.seed << " |";
    disagree = disagree || !s.trials_agree;
    if (!s.referee) {
      md << " n/a | n/a | n/a | n/a | n/a | n/a |\n";
      continue;
    }
    const bench::RefereeFigures& f = *s.referee;
    md << " " << Fmt(f.global_percent, 2) << " | " << Fmt(f.coverage, 3) << " | "
       << Fmt(f.layered_fraction, 3) << " | " << f.max_layers << " | "
       << Fmt(1000.0 * f.max_wrinkle_height, 2) << " | "
       << (f.global_percent >= r.options.rni_threshold ? "yes" : "no") << " |\n";
  }
  md << "\n";
  if (disagree) {
    md << "(*) the trials of this state do not start from the same referee figures (the first "
          "ok trial's are shown).\n\n";
  }
  const InitialStatesSummary& s = r.initial_summary;
  const int n_states = static_cast<int>(r.initial_states.size());
  if (s.n == 0) {
    md << "No trial has referee figures at iteration 0 (e.g. schema-2 records): the states' "
          "difficulty is unknown (n/a).\n\n";
  } else {
    auto range = [](const RangeSummary& x, int d, const std::string& unit) {
      return "mean " + Fmt(x.mean, d) + unit + ", range " + Fmt(x.min, d) + " to " +
             Fmt(x.max, d) + unit + " (n = " + std::to_string(x.n) + ")";
    };
    md << "Summary over the " << s.n << " of " << n_states
       << " states with referee figures: referee global flatness " << range(s.global, 2, " %")
       << "; coverage " << range(s.coverage, 3, "") << "; layered fraction "
       << range(s.layered, 3, "") << "; max wrinkle height " << range(s.wrinkle_mm, 2, " mm")
       << ". "
       << "**" << s.at_level << " of " << s.n << "** start at >= " << level
       << " % referee global flatness; " << s.flat << " of " << s.n
       << " start referee-flat (" << EventDefinition("referee_flat", r.options) << ").\n\n";
  }
  md << "Thesis (Table 3.1, own measure): every one of its 8 states needed at least 5 iterations "
        "to reach 50 % global flatness with either method, so all 8 started below 50 %.\n\n";
}

std::string EventLabel(const std::string& ev) { return "`" + ev + "` (" + EventMeasure(ev) + ")"; }

void EventsSection(const FlattenReport& r, std::ostringstream& md) {
  const std::string thr = Fmt(r.options.rni_threshold, 0);
  const std::string pct = Pct(r.options.ci_level);
  const std::string tau = FmtTime(r.tau);
  md << "## Table 3.1: iterations to " << thr << " % flatness and to a flat cloth (time to event)\n\n"
     << "Events (the first iteration at which the condition holds; 0 = the initial state):\n\n";
  for (const std::string& ev : EventNames()) {
    md << "- " << EventLabel(ev) << ": " << EventDefinition(ev, r.options) << "\n";
  }
  md << "\n";
  if (r.per_experiment) {
    md << "| event (measure) | method |";
    for (const auto& c : r.configs) md << " " << MdEscape(c.second) << " |";
    md << " n | reached | KM median [" << pct << " % CI] | RMST to " << tau << " [" << pct
       << " % CI] |\n| --- | --- |";
    for (size_t i = 0; i < r.configs.size(); ++i) md << " ---: |";
    md << " ---: | ---: | ---: | ---: |\n";
    for (const std::string& ev : EventNames()) {
      for (const std::string& m : r.methods) {
        const EventSummary& s = r.FindMethod(m)->events.at(ev);
        md << "| " << EventLabel(ev) << " | " << m << " |";
        for (const auto& c : r.configs) md << " " << EventCell(r.Find(c.first, m), ev) << " |";
        md << " " << s.n << " | " << s.events << " | " << MedianCell(s) << " | " << RmstCell(s)
           << " |\n";
      }
    }
    md << "\n`N`: the event first held at iteration N. `>N (c)`: **censored**, the trial ended at "
          "iteration N (its last record; see its halt below) without the event, so its time to "
          "the event is only known to exceed N; no number is imputed for it. `n/a`: the record "
          "has no such measure (no referee in schema-2 records). `failed`: the trial failed "
          "(left out, listed below). n = trials on the curve (ok, with the measure); reached = "
          "of them, with the event. There is deliberately no average column: a mean over "
          "censored trials would need invented values.\n\n";
  }
  md << "Per method and event (over ok trials with the measure; Kaplan-Meier median with "
        "Brookmeyer-Crowley "
     << pct << " % CI, `NR` = not reached; RMST = restricted mean iterations to the event "
     << "up to the cap tau = " << tau << ", i.e. the mean of min(T, tau), with its " << pct
     << " % normal CI" << (r.tau_uniform ? "" : " (the trials' caps differ: tau is the smallest)")
     << ", `(h)` = no trial on the curve was followed up to tau and the curve is held at its "
        "last value from its last observation (a trial that has ended no longer changes, so none "
        "of them reaches the event later); reach rate with the "
     << pct << " % Wilson interval):\n\n"
     << "| event (measure) | method | n | events | censored | no data | failed | KM median ["
     << pct << " % CI] | RMST to " << tau << " [" << pct << " % CI] | reached [" << pct
     << " % Wilson] |\n| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (const std::string& ev : EventNames()) {
    for (const MethodFigures& m : r.per_method) {
      const EventSummary& s = m.events.at(ev);
      md << "| " << EventLabel(ev) << " | " << m.method << " | " << s.n << " | " << s.events
         << " | " << s.censored << " | " << s.no_data << " | " << s.failed << " | "
         << MedianCell(s) << " | " << RmstCell(s) << " | " << ReachCell(s) << " |\n";
    }
  }
  md << "\nKaplan-Meier curves: `km_<event>.svg` (fraction of trials not yet at the event against "
        "iteration; ticks = censored trials).\n\n";
  if (!r.event_comparisons.empty()) {
    const std::string& a = r.event_comparisons[0].method_a;
    const std::string& b = r.event_comparisons[0].method_b;
    md << a << " vs " << b << ", per event: log-rank test over both curves (O/E = events "
       << "observed / expected under equal curves); paired Wilcoxon signed-rank test of the "
          "event times (d = "
       << a << " - " << b
       << ") on the states where **both** reached the event (n pairs, zeros dropped); exact "
          "McNemar test of reached / not reached on the states where both trials are ok with "
          "the measure (only discordant states inform):\n\n"
       << "| event (measure) | log-rank chi2 | p | O/E " << a << " | O/E " << b
       << " | both reached: n | zeros | W+ | W- | p | McNemar: states | " << a << " only | " << b
       << " only | p |\n| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | "
          "---: | ---: | ---: | ---: |\n";
    for (const EventComparison& c : r.event_comparisons) {
      const stats::LogRankResult& lr = c.log_rank;
      const stats::WilcoxonResult& w = c.both_reached;
      md << "| " << EventLabel(c.event) << " | " << Fmt(lr.chi2, 3) << " | " << FmtP(lr.p_value)
         << " | " << Fmt(lr.observed[0], 0) << "/" << Fmt(lr.expected[0], 2) << " | "
         << Fmt(lr.observed[1], 0) << "/" << Fmt(lr.expected[1], 2) << " | " << w.n_pairs
         << " | " << w.n_zeros << " | " << Fmt(w.w_plus, 1) << " | " << Fmt(w.w_minus, 1) << " | "
         << FmtP(w.p_value) << (w.n > 0 ? " (" + WilcoxonMethod(w) + ")" : "") << " | "
         << c.mcnemar.n_pairs << " | " << c.mcnemar.a_only << " | " << c.mcnemar.b_only << " | "
         << FmtP(c.mcnemar.p_value) << " |\n";
    }
    md << "\n(`n/a`: no test possible, e.g. no event in either group or no pair.)\n\n";
  }
  md << "Thesis Table 3.1 (reference; own measure, every trial reached 50 %, so its averages "
        "involve no censoring):\n\n";
}

// One row of a per-experiment figure table: cells by config, then n, mean, SD and intervals.
void FigureRow(const FlattenReport& r, const std::string& label, const std::string& method,
               const FigureInfo& fig, bool thesis_style, std::ostringstream& md) {
  md << "| " << label << " |";
  for (const auto& [index, name] : r.configs) {
    const TrialFigures* t = r.Find(index, method);
    std::string cell = "-";
    if (t != nullptr) cell = t->status == "ok" ? Fmt(FigureValue(*t, fig.name), fig.decimals) : "failed";
    md << " " << cell << " |";
  }
  const FigureSummary& s = r.FindMethod(method)->figures.at(fig.name);
  md << " " << s.summary.n << " | " << Fmt(s.summary.mean, fig.decimals) << " | "
     << Fmt(s.summary.sd, 3) << " |";
  if (!thesis_style) {
    md << " [" << Fmt(s.summary.ci_low, fig.decimals) << ", " << Fmt(s.summary.ci_high, fig.decimals)
       << "] | [" << Fmt(s.bootstrap.low, fig.decimals) << ", " << Fmt(s.bootstrap.high, fig.decimals)
       << "] |";
  }
  md << "\n";
}

void FigureHeader(const FlattenReport& r, const std::string& corner, bool thesis_style,
                  std::ostringstream& md) {
  const std::string pct = Pct(r.options.ci_level);
  md << "| " << corner << " |";
  for (const auto& c : r.configs) md << " " << MdEscape(c.second) << " |";
  md << " n | average | SD |";
  if (!thesis_style) md << " " << pct << " % t CI | " << pct << " % bootstrap CI |";
  md << "\n| --- |";
  for (size_t i = 0; i < r.configs.size(); ++i) md << " ---: |";
  md << " ---: | ---: | ---: |";
  if (!thesis_style) md << " --- | --- |";
  md << "\n";
}

// Summary rows (no per-state columns): many states.
void FigureSummaryTable(const FlattenReport& r, const std::vector<const FigureInfo*>& figs,
                        std::ostringstream& md) {
  const std::string pct = Pct(r.options.ci_level);
  md << "| figure (measure) | method | n | mean | SD | median | " << pct << " % t CI | " << pct
     << " % bootstrap CI |\n| --- | --- | ---: | ---: | ---: | ---: | --- | --- |\n";
  for (const FigureInfo* fig : figs) {
    for (const MethodFigures& m : r.per_method) {
      const FigureSummary& f = m.figures.at(fig->name);
      const stats::Summary& s = f.summary;
      const int d = fig->decimals;
      md << "| " << fig->title << " (" << fig->measure << ") | " << m.method << " | " << s.n
         << " | " << Fmt(s.mean, d) << " | " << Fmt(s.sd, 3) << " | " << Fmt(s.median, d)
         << " | [" << Fmt(s.ci_low, d) << ", " << Fmt(s.ci_high, d) << "] | ["
         << Fmt(f.bootstrap.low, d) << ", " << Fmt(f.bootstrap.high, d) << "] |\n";
    }
  }
  md << "\n";
}

const FigureInfo& Figure(const std::string& name) {
  for (const FigureInfo& f : Figures()) {
    if (f.name == name) return f;
  }
  throw cb::Error("unknown figure '" + name + "'");
}

void PairedLines(const FlattenReport& r, const std::vector<const FigureInfo*>& figs,
                 std::ostringstream& md) {
  if (r.paired.empty()) return;
  md << "Paired Wilcoxon signed-rank test, " << r.paired[0].method_a << " vs "
     << r.paired[0].method_b << " (d = " << r.paired[0].method_a << " - " << r.paired[0].method_b
     << ", states where both are ok and the figure is defined, zeros dropped, two-sided):\n\n"
     << "| figure (measure) | pairs | zeros | n | W+ | W- | p | method |\n"
     << "| --- | ---: | ---: | ---: | ---: | ---: | ---: | --- |\n";
  for (const FigureInfo* fig : figs) {
    for (const PairedComparison& p : r.paired) {
      if (p.figure != fig->name) continue;
      const stats::WilcoxonResult& w = p.wilcoxon;
      md << "| " << fig->title << " (" << fig->measure << ") | " << w.n_pairs << " | "
         << w.n_zeros << " | " << w.n << " | " << Fmt(w.w_plus, 1) << " | " << Fmt(w.w_minus, 1)
         << " | " << FmtP(w.p_value) << " | " << WilcoxonMethod(w) << " |\n";
    }
  }
  md << "\n";
}

void ThesisTable(const std::vector<ThesisRow>& rows, const std::string& corner, int decimals,
                 std::ostringstream& md) {
  md << "| " << corner << " | exp1 | exp2 | exp3 | exp4 | exp5 | exp6 | exp7 | exp8 | average "
     << "| SD |\n| --- |";
  for (int i = 0; i < 10; ++i) md << " ---: |";  // 8 experiments, average, SD
  md << "\n";
  for (const ThesisRow& row : rows) {
    md << "| " << row.label << " |";
    for (double v : row.values) md << " " << Fmt(v, decimals) << " |";
    md << " " << Fmt(row.average, 3) << " | " << Fmt(row.sd, 3) << " |\n";
  }
  md << "\n";
}

// A block of figures: per-experiment rows (method x figure) or the summary table, and the
// paired tests.
void FigureBlock(const FlattenReport& r, const std::string& corner,
                 const std::vector<std::string>& names, std::ostringstream& md) {
  std::vector<const FigureInfo*> figs;
  for (const std::string& n : names) figs.push_back(&Figure(n));
  if (r.per_experiment) {
    FigureHeader(r, corner, false, md);
    for (const FigureInfo* fig : figs) {
      for (const std::string& m : r.methods) {
        FigureRow(r, Capitalised(m) + ": " + fig->title + " (" + fig->measure + ")", m, *fig,
                  false, md);
      }
    }
    md << "\n";
  } else {
    FigureSummaryTable(r, figs, md);
  }
  PairedLines(r, figs, md);
}

}  // namespace

std::string FormatTablesMarkdown(const FlattenReport& r, const std::string& png_note) {
  std::ostringstream md;
  HeaderSection(r, png_note, md);
  InitialStatesSection(r, md);
  EventsSection(r, md);
  ThesisTable(ThesisTable31(), "RNI", 0, md);

  const std::string pct = Pct(r.options.ci_level);
  md << "## Table 3.2: SD of per-iteration differences of global flatness (own measure)\n\n";
  const FigureInfo& sd = Figure("own_sd_differences");
  if (r.per_experiment) {
    FigureHeader(r, "SD of difference (own)", true, md);
    for (const std::string& m : r.methods) FigureRow(r, Capitalised(m), m, sd, true, md);
    md << "\n`n/a`: fewer than two differences. n = ok trials with a value.\n\n";
  } else {
    FigureSummaryTable(r, {&sd}, md);
  }
  PairedLines(r, {&sd}, md);
  md << "Thesis Table 3.2 (reference, own measure):\n\n";
  ThesisTable(ThesisTable32(), "SD of difference", 2, md);

  md << "## Quality and final state: referee\n\n"
     << "The referee's judgement of each trial (ground truth, the same for every method): the "
        "best global flatness over the trial (thesis Fig. 3.12 on the referee) and the cloth as "
        "the trial left it (its last record). Mean with the "
     << pct << " % Student t interval and the " << pct << " % percentile bootstrap interval ("
     << r.options.bootstrap_resamples << " resamples, seed " << r.options.bootstrap_seed
     << "); n = ok trials with referee figures.\n\n";
  FigureBlock(r, "figure (measure)",
              {"referee_best_global", "referee_final_global", "referee_final_coverage",
               "referee_final_layered_fraction", "referee_final_max_wrinkle_mm"},
              md);

  md << "## Quality (Fig. 3.12): best flatness reached in each trial, own measure [%]\n\n"
     << "What each method measured of its own frames (the thesis's figure); n = ok trials with a "
        "value.\n\n";
  FigureBlock(r, "figure (measure)",
              {"own_best_global", "own_best_local", "own_final_global", "own_final_local"}, md);
  md << "Thesis averages (reference, own measure, n = 8): global "
     << Fmt(kThesisBestGlobalGeometry, 2) << " % geometry vs " << Fmt(kThesisBestGlobalClustering, 2)
     << " % clustering; local " << Fmt(kThesisBestLocalGeometry, 2) << " % geometry vs "
     << Fmt(kThesisBestLocalClustering, 2) << " % clustering.\n\n";

  md << "## Halting reasons\n\n";
  std::set<std::string> reasons;
  for (const MethodFigures& m : r.per_method) {
    for (const auto& h : m.halts) reasons.insert(h.first);
  }
  md << "| method |";
  for (const std::string& h : reasons) md << " " << MdEscape(h) << " |";
  md << " total |\n| --- |";
  for (size_t i = 0; i < reasons.size(); ++i) md << " ---: |";
  md << " ---: |\n";
  for (const MethodFigures& m : r.per_method) {
    md << "| " << m.method << " |";
    for (const std::string& h : reasons) {
      const auto it = m.halts.find(h);
      md << " " << (it == m.halts.end() ? 0 : it->second) << " |";
    }
    md << " " << m.n_ok + m.n_failed << " |\n";
  }
  md << "\n## Failed trials\n\n";
  bool any_failed = false;
  for (const TrialFigures& t : r.trials) {
    if (t.status == "ok") continue;
    any_failed = true;
    md << "- `" << t.trial_id << "` (halt: " << t.halt << ", after " << t.n_iterations
       << " iteration records): " << MdEscape(t.failure.empty() ? "(no reason given)" : t.failure)
       << "\n";
  }
  if (!any_failed) md << "None.\n";

  md << "\n## Median timings per iteration [ms]\n\n";
  std::set<std::string> names;
  for (const MethodFigures& m : r.per_method) {
    for (const auto& t : m.median_timings_ms) names.insert(t.first);
  }
  if (names.empty()) {
    md << "No timings recorded.\n";
  } else {
    md << "| timing |";
    for (const std::string& m : r.methods) md << " " << m << " |";
    md << "\n| --- |";
    for (size_t i = 0; i < r.methods.size(); ++i) md << " ---: |";
    md << "\n";
    for (const std::string& n : names) {
      md << "| " << MdEscape(n) << " |";
      for (const MethodFigures& m : r.per_method) {
        const auto it = m.median_timings_ms.find(n);
        md << " " << (it == m.median_timings_ms.end() ? "-" : Fmt(it->second, 2)) << " |";
      }
      md << "\n";
    }
  }
  md << "\n## Files\n\n`summary.json` (all figures), `rni.csv` (times to each event, censoring "
        "flags), `sd_differences.csv`, `quality.csv`, `iterations.csv`, `km_<event>.svg` "
        "(Kaplan-Meier curves), `flatness_curves.svg` (Fig. 3.11, own measure), `quality.svg` "
        "(Fig. 3.12, own measure), `timings.svg`. Definitions: docs/reports.md.\n";
  return md.str();
}

// ---------------------------------------------------------------------------------------------
// summary.json and CSVs

namespace {

json SummaryToJson(const stats::Summary& s) {
  return {{"n", s.n},
          {"mean", NumOrNull(s.mean)},
          {"sd", NumOrNull(s.sd)},
          {"median", NumOrNull(s.median)},
          {"ci_level", s.ci_level},
          {"ci_low", NumOrNull(s.ci_low)},
          {"ci_high", NumOrNull(s.ci_high)}};
}

json ThesisRowsJson(const std::vector<ThesisRow>& rows) {
  json out = json::object();
  for (const ThesisRow& row : rows) {
    out[row.label] = {{"values", row.values}, {"average", row.average}, {"sd", row.sd}};
  }
  return out;
}

json EventTimeJson(const EventTime& e) {
  if (!e.available) return {{"available", false}};
  return {{"available", true}, {"reached", e.reached}, {"censored", !e.reached}, {"iter", e.iter}};
}

json WilcoxonJson(const stats::WilcoxonResult& w) {
  return {{"n_pairs", w.n_pairs}, {"n_zeros", w.n_zeros}, {"n", w.n},
          {"ties", w.has_ties},   {"w_plus", w.w_plus},   {"w_minus", w.w_minus},
          {"exact", w.exact},     {"z", NumOrNull(w.z)},  {"p_value", NumOrNull(w.p_value)}};
}

json RefereeJsonOrNull(const std::optional<bench::RefereeFigures>& f) {
  if (!f) return nullptr;
  return bench::RefereeToJson(*f);
}

json RangeJson(const RangeSummary& r) {
  return {{"n", r.n}, {"mean", NumOrNull(r.mean)}, {"min", NumOrNull(r.min)},
          {"max", NumOrNull(r.max)}};
}

json EventSummaryJson(const EventSummary& s) {
  const stats::SurvivalQuantile& m = s.median;
  const stats::RestrictedMean& rm = s.rmst;
  return {{"n", s.n},
          {"events", s.events},
          {"censored", s.censored},
          {"no_data", s.no_data},
          {"failed", s.failed},
          {"km_median",
           {{"reached", std::isfinite(m.time)},
            {"time", NumOrNull(m.time)},
            {"ci_level", m.ci_level},
            {"ci_low", NumOrNull(m.ci_low)},
            {"ci_high", NumOrNull(m.ci_high)}}},
          {"rmst",
           {{"tau", rm.tau},
            {"rmst", NumOrNull(rm.rmst)},
            {"std_err", NumOrNull(rm.std_err)},
            {"ci_level", rm.ci_level},
            {"ci_low", NumOrNull(rm.ci_low)},
            {"ci_high", NumOrNull(rm.ci_high)},
            {"extrapolated", rm.extrapolated}}},
          {"reach_rate",
           {{"events", s.reach.successes},
            {"n", s.reach.n},
            {"rate", NumOrNull(s.reach.rate)},
            {"ci_level", s.reach.level},
            {"ci_low", NumOrNull(s.reach.low)},
            {"ci_high", NumOrNull(s.reach.high)}}}};
}

}  // namespace

json SummaryJson(const FlattenReport& r) {
  json j;
  j["run"] = r.run;
  j["suite"] = r.suite;
  int n_failed = 0, n_referee = 0;
  for (const TrialFigures& t : r.trials) {
    n_failed += t.status != "ok";
    n_referee += t.has_referee;
  }
  j["source"] = {{"trials_file", r.data.path.filename().string()},
                 {"trials", r.trials.size()},
                 {"ok", static_cast<int>(r.trials.size()) - n_failed},
                 {"failed", n_failed},
                 {"with_referee", n_referee},
                 {"warnings", r.data.warnings}};
  json events = json::object();
  for (const std::string& ev : EventNames()) {
    events[ev] = {{"measure", EventMeasure(ev)}, {"condition", EventDefinition(ev, r.options)}};
  }
  json figures = json::object();
  for (const FigureInfo& f : Figures()) {
    figures[f.name] = {{"measure", f.measure}, {"title", f.title}};
  }
  j["definitions"] = {
      {"rni_threshold_percent", r.options.rni_threshold},
      {"flat_max_wrinkle_height_m", r.options.flat_max_wrinkle_height},
      {"flat_min_coverage", r.options.flat_min_coverage},
      {"events", events},
      {"event_time",
       "first iter at which the condition holds (0 = initial state); otherwise right-censored "
       "at the iter of the trial's last record with the measure; never imputed"},
      {"figures", figures},
      {"measures",
       {{"referee", "simulator ground truth (benchmarks/referee), no perception method"},
        {"own", "the perception method's measure of its own frames"}}},
      {"tau", r.tau},
      {"tau_uniform", r.tau_uniform},
      {"ci_level", r.options.ci_level},
      {"bootstrap", {{"resamples", r.options.bootstrap_resamples},
                     {"seed", r.options.bootstrap_seed},
                     {"method", "percentile, mt19937_64"}}},
      {"sd_differences", "sample SD (n - 1) of own global_flatness[i+1] - global_flatness[i]"},
      {"failed_trials", "counted and listed, left out of every figure and curve"},
      {"km", "Kaplan-Meier; median CI Brookmeyer-Crowley on log(-log) bands; null = not reached"},
      {"rmst", "restricted mean time to the event up to tau, Greenwood-type SE, normal CI"},
      {"paired_test",
       "two-sided Wilcoxon signed-rank, d = a - b, zeros dropped; exact for "
       "n <= 25 without ties, else normal with tie and continuity correction"}};
  j["methods"] = r.methods;
  json configs = json::array();
  for (const auto& [index, name] : r.configs) configs.push_back({{"index", index}, {"name", name}});
  j["configs"] = configs;
  json trials = json::array();
  for (const TrialFigures& t : r.trials) {
    json ev = json::object();
    for (const std::string& e : EventNames()) ev[e] = EventTimeJson(t.Event(e));
    json fig = json::object();
    for (const FigureInfo& f : Figures()) fig[f.name] = NumOrNull(FigureValue(t, f.name));
    trials.push_back({{"trial_id", t.trial_id},
                      {"config", t.config},
                      {"config_index", t.config_index},
                      {"method", t.method},
                      {"status", t.status},
                      {"failure", t.failure},
                      {"halt", t.halt},
                      {"max_iterations", t.max_iterations},
                      {"iterations", t.n_iterations},
                      {"last_iter", t.last_iter},
                      {"has_referee", t.has_referee},
                      {"events", ev},
                      {"n_differences", t.n_differences},
                      {"figures", fig},
                      {"referee_initial", RefereeJsonOrNull(t.referee_initial)},
                      {"wall_time_s", NumOrNull(t.wall_time_s)}});
  }
  j["trials"] = trials;
  json states = json::array();
  for (const InitialState& s : r.initial_states) {
    states.push_back({{"config", s.config},
                      {"config_index", s.config_index},
                      {"seed", s.seed},
                      {"trial_id", s.trial_id},
                      {"trials_agree", s.trials_agree},
                      {"referee", RefereeJsonOrNull(s.referee)}});
  }
  const InitialStatesSummary& is = r.initial_summary;
  j["initial_states"] = {{"states", states},
                         {"summary",
                          {{"n", is.n},
                           {"referee_global_percent", RangeJson(is.global)},
                           {"referee_coverage", RangeJson(is.coverage)},
                           {"referee_layered_fraction", RangeJson(is.layered)},
                           {"referee_max_wrinkle_height_mm", RangeJson(is.wrinkle_mm)},
                           {"at_level", is.at_level},
                           {"flat", is.flat}}}};
  json per_method = json::object();
  for (const MethodFigures& m : r.per_method) {
    json ev = json::object();
    for (const auto& [name, s] : m.events) ev[name] = EventSummaryJson(s);
    json fig = json::object();
    for (const auto& [name, f] : m.figures) {
      json fj = SummaryToJson(f.summary);
      fj["measure"] = Figure(name).measure;
      fj["bootstrap"] = {{"n", f.bootstrap.n},
                         {"resamples", f.bootstrap.resamples},
                         {"seed", f.bootstrap.seed},
                         {"ci_level", f.bootstrap.level},
                         {"ci_low", NumOrNull(f.bootstrap.low)},
                         {"ci_high", NumOrNull(f.bootstrap.high)}};
      fig[name] = fj;
    }
    per_method[m.method] = {{"ok", m.n_ok},
                            {"failed", m.n_failed},
                            {"events", ev},
                            {"figures", fig},
                            {"halts", m.halts},
                            {"median_timings_ms", m.median_timings_ms}};
  }
  j["per_method"] = per_method;
  json comparisons = json::array();
  for (const EventComparison& c : r.event_comparisons) {
    const stats::LogRankResult& lr = c.log_rank;
    comparisons.push_back(
        {{"event", c.event},
         {"measure", EventMeasure(c.event)},
         {"method_a", c.method_a},
         {"method_b", c.method_b},
         {"log_rank",
          {{"n", {lr.n[0], lr.n[1]}},
           {"observed", {lr.observed[0], lr.observed[1]}},
           {"expected", {lr.expected[0], lr.expected[1]}},
           {"variance", lr.variance},
           {"chi2", NumOrNull(lr.chi2)},
           {"p_value", NumOrNull(lr.p_value)}}},
         {"wilcoxon_both_reached", WilcoxonJson(c.both_reached)},
         {"mcnemar",
          {{"n_pairs", c.mcnemar.n_pairs},
           {"both", c.mcnemar.both},
           {"a_only", c.mcnemar.a_only},
           {"b_only", c.mcnemar.b_only},
           {"neither", c.mcnemar.neither},
           {"p_value", NumOrNull(c.mcnemar.p_value)}}}});
  }
  j["event_comparisons"] = comparisons;
  json paired = json::array();
  for (const PairedComparison& p : r.paired) {
    json pj = WilcoxonJson(p.wilcoxon);
    pj["figure"] = p.figure;
    pj["measure"] = Figure(p.figure).measure;
    pj["method_a"] = p.method_a;
    pj["method_b"] = p.method_b;
    paired.push_back(pj);
  }
  j["paired"] = paired;
  json failed = json::array();
  for (const TrialFigures& t : r.trials) {
    if (t.status != "ok") {
      failed.push_back({{"trial_id", t.trial_id}, {"halt", t.halt}, {"failure", t.failure}});
    }
  }
  j["failed"] = failed;
  j["thesis_reference"] = {
      {"measure", "own"},
      {"table_3_1_rni", ThesisRowsJson(ThesisTable31())},
      {"table_3_2_sd_differences", ThesisRowsJson(ThesisTable32())},
      {"fig_3_12_best_average",
       {{"global",
         {{"geometry", kThesisBestGlobalGeometry}, {"clustering", kThesisBestGlobalClustering}}},
        {"local",
         {{"geometry", kThesisBestLocalGeometry}, {"clustering", kThesisBestLocalClustering}}}}}};
  return j;
}

std::string RniCsv(const FlattenReport& r) {
  std::string s =
      "trial_id,config,config_index,method,status,max_iterations,event,measure,available,iter,"
      "reached,censored\n";
  for (const TrialFigures& t : r.trials) {
    for (const std::string& ev : EventNames()) {
      const EventTime& e = t.Event(ev);
      s += CsvStr(t.trial_id) + "," + CsvStr(t.config) + "," + std::to_string(t.config_index) +
           "," + CsvStr(t.method) + "," + t.status + "," + std::to_string(t.max_iterations) + "," +
           ev + "," + EventMeasure(ev) + "," + (e.available ? "1" : "0") + "," +
           (e.available ? std::to_string(e.iter) : std::string()) + "," +
           (e.available ? (e.reached ? "1" : "0") : "") + "," +
           (e.available ? (e.reached ? "0" : "1") : "") + "\n";
    }
  }
  return s;
}

std::string SdDifferencesCsv(const FlattenReport& r) {
  std::string s = "trial_id,config,config_index,method,status,n_differences,sd_differences\n";
  for (const TrialFigures& t : r.trials) {
    s += CsvStr(t.trial_id) + "," + CsvStr(t.config) + "," + std::to_string(t.config_index) + "," +
         CsvStr(t.method) + "," + t.status + "," + std::to_string(t.n_differences) + "," +
         CsvNum(t.sd_differences) + "\n";
  }
  return s;
}

std::string QualityCsv(const FlattenReport& r) {
  std::string s = "trial_id,config,config_index,method,status,iterations";
  for (const FigureInfo& f : Figures()) {
    if (f.name != "own_sd_differences") s += "," + f.name;
  }
  s += "\n";
  for (const TrialFigures& t : r.trials) {
    s += CsvStr(t.trial_id) + "," + CsvStr(t.config) + "," + std::to_string(t.config_index) + "," +
         CsvStr(t.method) + "," + t.status + "," + std::to_string(t.n_iterations);
    for (const FigureInfo& f : Figures()) {
      if (f.name == "own_sd_differences") continue;
      s += ',';
      s += CsvNum(FigureValue(t, f.name));
    }
    s += "\n";
  }
  return s;
}

std::string IterationsCsv(const FlattenReport& r) {
  // fixed timing columns first, then any other names seen (sorted, so the layout is stable)
  const std::vector<std::string> fixed = {"capture", "parse", "flatness", "decide", "act"};
  std::set<std::string> extra, stages;
  for (const TrialRecord& t : r.data.trials) {
    for (const IterationRecord& it : t.iterations) {
      for (const auto& kv : it.timings_ms) {
        if (std::find(fixed.begin(), fixed.end(), kv.first) == fixed.end()) extra.insert(kv.first);
      }
      for (const auto& kv : it.stage_timings_ms) stages.insert(kv.first);
    }
  }
  std::string s =
      "trial_id,config,config_index,method,status,iter,global_flatness_raw,global_flatness,"
      "local_flatness_raw,local_flatness,coverage,wrinkle_count,referee_global_percent,"
      "referee_global_instability,referee_coverage,referee_layered_fraction,referee_max_layers,"
      "referee_max_wrinkle_height,referee_wrinkled_fraction";
  for (const std::string& n : fixed) s += "," + n + "_ms";
  for (const std::string& n : extra) s += "," + CsvStr(n + "_ms");
  for (const std::string& n : stages) s += "," + CsvStr("stage_" + n + "_ms");
  s += "\n";
  auto timing = [](const std::map<std::string, double>& m, const std::string& k) {
    const auto it = m.find(k);
    return it == m.end() ? std::string() : CsvNum(it->second);
  };
  // rows in the report's trial order (config index, method)
  for (const TrialFigures& f : r.trials) {
    const TrialRecord* rec = nullptr;
    for (const TrialRecord& t : r.data.trials) {
      if (t.trial_id == f.trial_id) rec = &t;
    }
    for (const IterationRecord& it : rec->iterations) {
      s += CsvStr(rec->trial_id) + "," + CsvStr(rec->config) + "," +
           std::to_string(rec->config_index) + "," + CsvStr(rec->method) + "," + rec->status + "," +
           std::to_string(it.iter) + "," + CsvNum(it.global_flatness_raw) + "," +
           CsvNum(it.global_flatness) + "," + CsvNum(it.local_flatness_raw) + "," +
           CsvNum(it.local_flatness) + "," + CsvNum(it.coverage) + "," +
           (it.wrinkle_count >= 0 ? std::to_string(it.wrinkle_count) : std::string());
      // appended piecewise: GCC 12 warns falsely (-Wrestrict) on "," + temporary
      auto cell = [&s](const std::string& v) {
        s += ',';
        s += v;
      };
      if (it.referee) {
        const bench::RefereeFigures& ref = *it.referee;
        cell(CsvNum(ref.global_percent));
        cell(CsvNum(ref.global_instability));
        cell(CsvNum(ref.coverage));
        cell(CsvNum(ref.layered_fraction));
        cell(std::to_string(ref.max_layers));
        cell(CsvNum(ref.max_wrinkle_height));
        cell(CsvNum(ref.wrinkled_fraction));
      } else {
        for (int k = 0; k < 7; ++k) cell("");
      }
      for (const std::string& n : fixed) cell(timing(it.timings_ms, n));
      for (const std::string& n : extra) cell(timing(it.timings_ms, n));
      for (const std::string& n : stages) cell(timing(it.stage_timings_ms, n));
      s += "\n";
    }
  }
  return s;
}

std::string KaplanMeierEventSvg(const FlattenReport& r, const std::string& event) {
  std::vector<KaplanMeierGroup> groups;
  for (const MethodFigures& m : r.per_method) {
    const auto it = m.events.find(event);
    if (it == m.events.end()) throw cb::Error("unknown time-to-event figure '" + event + "'");
    groups.push_back({m.method, it->second.curve});
  }
  KaplanMeierPlotOptions o;
  // short enough for the plot's width: the measure is named once
  std::string condition = EventDefinition(event, r.options);
  const std::string measure = EventMeasure(event);
  for (size_t p; (p = condition.find(measure + " ")) != std::string::npos;) {
    condition.erase(p, measure.size() + 1);
  }
  o.title = "Time to " + event + " (" + measure + "): " + condition;
  o.y_label = "fraction of trials not yet reached";
  o.x_max = r.tau > 0 ? r.tau : 0;
  return KaplanMeierSvg(groups, o);
}

WrittenReport WriteFlattenReport(const std::filesystem::path& run_dir,
                                 const FlattenReportOptions& options) {
  std::error_code ec;
  if (!std::filesystem::is_directory(run_dir, ec)) {
    throw cb::Error(run_dir.string() + ": not a run folder (no such directory)");
  }
  TrialsFile data = ReadTrialsJsonl(run_dir / "trials.jsonl");
  json run = ReadRunJson(run_dir / "run.json");
  const FlattenReport r = BuildFlattenReport(std::move(data), std::move(run), options);

  WrittenReport w;
  w.warnings = r.data.warnings;
  w.n_trials = static_cast<int>(r.trials.size());
  for (const TrialFigures& t : r.trials) w.n_failed += t.status != "ok";

  std::vector<std::pair<std::string, std::string>> svgs = {
      {"flatness_curves.svg", FlatnessCurvesSvg(r)},
      {"quality.svg", QualitySvg(r)},
      {"timings.svg", TimingsSvg(r)}};
  for (const std::string& ev : EventNames()) {
    svgs.emplace_back("km_" + ev + ".svg", KaplanMeierEventSvg(r, ev));
  }
  std::vector<std::filesystem::path> svg_files;
  for (const auto& [name, text] : svgs) {
    WriteText(run_dir / name, text);
    svg_files.push_back(run_dir / name);
  }
  std::string png_note;
  std::vector<std::filesystem::path> pngs;
  if (!options.write_png) {
    png_note = "PNG copies of the plots: not requested.";
  } else {
    const std::filesystem::path rsvg = FindOnPath("rsvg-convert");
    if (rsvg.empty()) {
      png_note =
          "PNG copies of the plots: not written (rsvg-convert, Debian package "
          "librsvg2-bin, is not installed); the SVGs are complete.";
    } else {
      std::string why;
      bool ok = true;
      for (const auto& svg : svg_files) {
        std::filesystem::path png = svg;
        png.replace_extension(".png");
        if (!RasteriseSvg(rsvg, svg, png, &why)) {
          ok = false;
          break;
        }
        pngs.push_back(png);
      }
      w.png_written = ok;
      png_note = ok ? "PNG copies of the plots written with rsvg-convert."
                    : "PNG copies of the plots: not written (" + why + ").";
    }
  }

  WriteText(run_dir / "tables.md", FormatTablesMarkdown(r, png_note));
  w.files.push_back(run_dir / "tables.md");
  WriteText(run_dir / "summary.json", SummaryJson(r).dump(2) + "\n");
  w.files.push_back(run_dir / "summary.json");
  const std::vector<std::pair<std::string, std::string>> csvs = {
      {"rni.csv", RniCsv(r)},
      {"sd_differences.csv", SdDifferencesCsv(r)},
      {"quality.csv", QualityCsv(r)},
      {"iterations.csv", IterationsCsv(r)}};
  for (const auto& [name, text] : csvs) {
    WriteText(run_dir / name, text);
    w.files.push_back(run_dir / name);
  }
  for (const auto& f : svg_files) w.files.push_back(f);
  for (const auto& f : pngs) w.files.push_back(f);
  return w;
}

}  // namespace cb::report
