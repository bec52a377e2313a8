#include "benchmarks/report/flatten_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <set>
#include <sstream>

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

std::string RniCell(const TrialFigures& t, bool global) {
  if (t.status != "ok") return "failed";
  const bool censored = global ? t.rni_global_censored : t.rni_local_censored;
  if (censored) return ">" + std::to_string(t.max_iterations);
  return std::to_string(global ? t.rni_global : t.rni_local);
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
  if (!(ci_level > 0.0 && ci_level < 1.0)) return fail("ci_level must be in (0, 1)");
  if (max_per_experiment_configs < 1) return fail("max_per_experiment_configs must be >= 1");
  if (max_curve_panels < 1) return fail("max_curve_panels must be >= 1");
  return true;
}

TrialFigures ComputeTrialFigures(const TrialRecord& trial, const FlattenReportOptions& options) {
  TrialFigures f;
  f.trial_id = trial.trial_id;
  f.config = trial.config;
  f.config_index = trial.config_index;
  f.method = trial.method;
  f.status = trial.status;
  f.failure = trial.failure;
  f.halt = trial.halt;
  f.max_iterations = trial.max_iterations;
  f.n_iterations = static_cast<int>(trial.iterations.size());
  f.wall_time_s = trial.wall_time_s;
  f.rni_global = f.rni_local = trial.max_iterations + 1;
  f.rni_global_censored = f.rni_local_censored = true;
  f.best_global = f.best_local = f.final_global = f.final_local = kNaN;
  // iterations are sorted by iter (the reader guarantees it): the first reach is the RNI
  for (const IterationRecord& it : trial.iterations) {
    if (f.rni_global_censored && it.global_flatness >= options.rni_threshold) {
      f.rni_global = it.iter;
      f.rni_global_censored = false;
    }
    if (f.rni_local_censored && it.local_flatness >= options.rni_threshold) {
      f.rni_local = it.iter;
      f.rni_local_censored = false;
    }
    if (std::isfinite(it.global_flatness) &&
        !(it.global_flatness <= f.best_global)) {  // NaN-safe max
      f.best_global = it.global_flatness;
    }
    if (std::isfinite(it.local_flatness) && !(it.local_flatness <= f.best_local)) {
      f.best_local = it.local_flatness;
    }
  }
  if (!trial.iterations.empty()) {
    f.final_global = trial.iterations.back().global_flatness;
    f.final_local = trial.iterations.back().local_flatness;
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

double FigureValue(const TrialFigures& t, const std::string& figure) {
  if (figure == "rni_global") return t.rni_global;
  if (figure == "rni_local") return t.rni_local;
  if (figure == "sd_differences") return t.sd_differences;
  if (figure == "best_global") return t.best_global;
  if (figure == "best_local") return t.best_local;
  return kNaN;
}

const TrialFigures* FlattenReport::Find(int config_index, const std::string& method) const {
  for (const TrialFigures& t : trials) {
    if (t.config_index == config_index && t.method == method) return &t;
  }
  return nullptr;
}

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

  for (const std::string& m : r.methods) {
    MethodFigures mf;
    mf.method = m;
    std::map<std::string, std::vector<double>> values;
    std::map<std::string, std::vector<double>> timings;
    for (const TrialFigures& t : r.trials) {
      if (t.method != m) continue;
      ++mf.halts[t.halt];
      if (t.status != "ok") {
        ++mf.n_failed;
        continue;
      }
      ++mf.n_ok;
      if (t.rni_global_censored) ++mf.censored_global;
      if (t.rni_local_censored) ++mf.censored_local;
      for (const std::string& fig : FigureNames()) {
        const double v = FigureValue(t, fig);
        if (std::isfinite(v)) values[fig].push_back(v);
      }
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
    for (const std::string& fig : FigureNames()) {
      mf.summary[fig] = stats::Summarize(values[fig], options.ci_level);
    }
    for (const auto& [name, v] : timings) mf.median_timings_ms[name] = Median(v);
    r.per_method.push_back(std::move(mf));
  }

  if (r.methods.size() >= 2) {
    const std::string& a = r.methods[0];
    const std::string& b = r.methods[1];
    for (const std::string& fig : FigureNames()) {
      std::vector<double> xa, xb;
      for (const auto& [index, name] : r.configs) {
        const TrialFigures* ta = r.Find(index, a);
        const TrialFigures* tb = r.Find(index, b);
        if (!ta || !tb || ta->status != "ok" || tb->status != "ok") continue;
        xa.push_back(FigureValue(*ta, fig));
        xb.push_back(FigureValue(*tb, fig));
      }
      r.paired.push_back({fig, a, b, stats::WilcoxonSignedRank(xa, xb)});
    }
  }
  return r;
}

// ---------------------------------------------------------------------------------------------
// tables.md

namespace {

std::string FigureTitle(const std::string& fig) {
  if (fig == "rni_global") return "RNI to global threshold";
  if (fig == "rni_local") return "RNI to local threshold";
  if (fig == "sd_differences") return "SD of differences (global)";
  if (fig == "best_global") return "best global flatness [%]";
  if (fig == "best_local") return "best local flatness [%]";
  return fig;
}

int FigureDecimals(const std::string& fig) { return fig.rfind("rni", 0) == 0 ? 3 : 2; }

constexpr size_t kMaxRunCell = 400;  // characters of a run.json value in one table row

std::string RunValue(const json& v) {
  std::string s = v.is_string() ? v.get<std::string>() : v.dump();
  if (s.size() > kMaxRunCell) s = s.substr(0, kMaxRunCell) + " ...";
  return "`" + MdEscape(s) + "`";
}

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
  int n_failed = 0;
  for (const TrialFigures& t : r.trials) n_failed += t.status != "ok";
  md << "Records: `" << r.data.path.filename().string() << "`, " << r.trials.size() << " trials ("
     << r.trials.size() - n_failed << " ok, " << n_failed << " failed), " << r.configs.size()
     << " cloth states, methods: ";
  for (size_t i = 0; i < r.methods.size(); ++i) md << (i ? ", " : "") << r.methods[i];
  md << ".\n\nRegenerated by `clothbench report` from the records alone. RNI threshold "
     << Fmt(r.options.rni_threshold, 1) << " %; a trial that never reaches it is censored: "
     << "shown as `>max` and counted as max_iterations + 1 in averages. Failed trials are "
     << "listed at the end and left out of every figure. " << png_note << "\n\n";
  if (!r.data.warnings.empty()) {
    md << "Reader warnings:\n\n";
    for (const std::string& w : r.data.warnings) md << "- " << MdEscape(w) << "\n";
    md << "\n";
  }
}

// One row of a per-experiment table: cells by config, then average and SD.
void PerExperimentRow(const FlattenReport& r, const std::string& label, const std::string& method,
                      const std::string& fig, std::ostringstream& md) {
  md << "| " << label << " |";
  for (const auto& [index, name] : r.configs) {
    const TrialFigures* t = r.Find(index, method);
    std::string cell = "-";
    if (t != nullptr) {
      if (fig == "rni_global")
        cell = RniCell(*t, true);
      else if (fig == "rni_local")
        cell = RniCell(*t, false);
      else
        cell = t->status == "ok" ? Fmt(FigureValue(*t, fig), 2) : "failed";
    }
    md << " " << cell << " |";
  }
  const MethodFigures* mf = nullptr;
  for (const MethodFigures& m : r.per_method) {
    if (m.method == method) mf = &m;
  }
  const stats::Summary& s = mf->summary.at(fig);
  md << " " << Fmt(s.mean, FigureDecimals(fig)) << " | " << Fmt(s.sd, 3) << " |\n";
}

void PerExperimentHeader(const FlattenReport& r, const std::string& corner,
                         std::ostringstream& md) {
  md << "| " << corner << " |";
  for (const auto& c : r.configs) md << " " << MdEscape(c.second) << " |";
  md << " average | SD |\n| --- |";
  for (size_t i = 0; i < r.configs.size(); ++i) md << " ---: |";
  md << " ---: | ---: |\n";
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

void SummaryTable(const FlattenReport& r, const std::vector<std::string>& figs,
                  std::ostringstream& md) {
  const int pct = static_cast<int>(std::lround(100 * r.options.ci_level));
  md << "| method | figure | n | mean | SD | median | " << pct << " % CI of the mean |"
     << " censored |\n| --- | --- | ---: | ---: | ---: | ---: | --- | ---: |\n";
  for (const std::string& fig : figs) {
    for (const MethodFigures& m : r.per_method) {
      const stats::Summary& s = m.summary.at(fig);
      const int d = FigureDecimals(fig);
      std::string censored = "";
      if (fig == "rni_global") censored = std::to_string(m.censored_global);
      if (fig == "rni_local") censored = std::to_string(m.censored_local);
      md << "| " << m.method << " | " << FigureTitle(fig) << " | " << s.n << " | " << Fmt(s.mean, d)
         << " | " << Fmt(s.sd, 3) << " | " << Fmt(s.median, d) << " | [" << Fmt(s.ci_low, d) << ", "
         << Fmt(s.ci_high, d) << "] | " << censored << " |\n";
    }
  }
  md << "\n";
}

void PairedLines(const FlattenReport& r, const std::vector<std::string>& figs,
                 std::ostringstream& md) {
  if (r.paired.empty()) return;
  md << "Paired Wilcoxon signed-rank test, " << r.paired[0].method_a << " vs "
     << r.paired[0].method_b << " (d = " << r.paired[0].method_a << " - " << r.paired[0].method_b
     << ", states where both are ok, zeros dropped, two-sided):\n\n"
     << "| figure | n | zeros | W+ | W- | p | method |\n"
     << "| --- | ---: | ---: | ---: | ---: | ---: | --- |\n";
  for (const PairedComparison& p : r.paired) {
    if (std::find(figs.begin(), figs.end(), p.figure) == figs.end()) continue;
    const stats::WilcoxonResult& w = p.wilcoxon;
    md << "| " << FigureTitle(p.figure) << " | " << w.n << " | " << w.n_zeros << " | "
       << Fmt(w.w_plus, 1) << " | " << Fmt(w.w_minus, 1) << " | " << FmtP(w.p_value) << " | "
       << (w.n == 0  ? "no test"
           : w.exact ? "exact"
                     : "normal approx.")
       << " |\n";
  }
  md << "\n";
}

}  // namespace

std::string FormatTablesMarkdown(const FlattenReport& r, const std::string& png_note) {
  std::ostringstream md;
  HeaderSection(r, png_note, md);
  const std::string thr = Fmt(r.options.rni_threshold, 0);

  md << "## Table 3.1: required number of iterations (RNI) to " << thr << " % flatness\n\n";
  if (r.per_experiment) {
    PerExperimentHeader(r, "RNI", md);
    for (const char* scope : {"global", "local"}) {
      for (const std::string& m : r.methods) {
        PerExperimentRow(r, Capitalised(m) + " (" + scope + ")", m, std::string("rni_") + scope,
                         md);
      }
    }
    md << "\n`>N`: never reached within the cap N (counted as N + 1 in average and SD).\n\n";
  } else {
    SummaryTable(r, {"rni_global", "rni_local"}, md);
  }
  PairedLines(r, {"rni_global", "rni_local"}, md);
  md << "Thesis Table 3.1 (reference):\n\n";
  ThesisTable(ThesisTable31(), "RNI", 0, md);

  md << "## Table 3.2: SD of per-iteration differences of global flatness\n\n";
  if (r.per_experiment) {
    PerExperimentHeader(r, "SD of difference", md);
    for (const std::string& m : r.methods) {
      PerExperimentRow(r, Capitalised(m), m, "sd_differences", md);
    }
    md << "\n";
  } else {
    SummaryTable(r, {"sd_differences"}, md);
  }
  PairedLines(r, {"sd_differences"}, md);
  md << "Thesis Table 3.2 (reference):\n\n";
  ThesisTable(ThesisTable32(), "SD of difference", 2, md);

  md << "## Quality (Fig. 3.12): best flatness reached in each trial [%]\n\n";
  if (r.per_experiment) {
    PerExperimentHeader(r, "best flatness", md);
    for (const char* scope : {"global", "local"}) {
      for (const std::string& m : r.methods) {
        PerExperimentRow(r, Capitalised(m) + " (" + scope + ")", m, std::string("best_") + scope,
                         md);
      }
    }
    md << "\n";
  } else {
    SummaryTable(r, {"best_global", "best_local"}, md);
  }
  PairedLines(r, {"best_global", "best_local"}, md);
  md << "Thesis averages (reference): global " << Fmt(kThesisBestGlobalGeometry, 2)
     << " % geometry vs " << Fmt(kThesisBestGlobalClustering, 2) << " % clustering; local "
     << Fmt(kThesisBestLocalGeometry, 2) << " % geometry vs " << Fmt(kThesisBestLocalClustering, 2)
     << " % clustering.\n\n";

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
  md << "\n## Files\n\n`summary.json` (all figures), `rni.csv`, `sd_differences.csv`, "
        "`quality.csv`, `iterations.csv`, `flatness_curves.svg` (Fig. 3.11), `quality.svg` "
        "(Fig. 3.12), `timings.svg`. Definitions: docs/reports.md.\n";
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

}  // namespace

json SummaryJson(const FlattenReport& r) {
  json j;
  j["run"] = r.run;
  j["suite"] = r.suite;
  int n_failed = 0;
  for (const TrialFigures& t : r.trials) n_failed += t.status != "ok";
  j["source"] = {{"trials_file", r.data.path.filename().string()},
                 {"trials", r.trials.size()},
                 {"ok", static_cast<int>(r.trials.size()) - n_failed},
                 {"failed", n_failed},
                 {"warnings", r.data.warnings}};
  j["definitions"] = {
      {"rni_threshold_percent", r.options.rni_threshold},
      {"rni_censored_value", "max_iterations + 1"},
      {"sd_differences", "sample SD (n - 1) of global_flatness[i+1] - global_flatness[i]"},
      {"failed_trials", "listed, left out of every figure"},
      {"paired_test",
       "two-sided Wilcoxon signed-rank, d = a - b, zeros dropped; exact for "
       "n <= 25 without ties, else normal with tie and continuity correction"}};
  j["methods"] = r.methods;
  json configs = json::array();
  for (const auto& [index, name] : r.configs) configs.push_back({{"index", index}, {"name", name}});
  j["configs"] = configs;
  json trials = json::array();
  for (const TrialFigures& t : r.trials) {
    trials.push_back({{"trial_id", t.trial_id},
                      {"config", t.config},
                      {"config_index", t.config_index},
                      {"method", t.method},
                      {"status", t.status},
                      {"failure", t.failure},
                      {"halt", t.halt},
                      {"max_iterations", t.max_iterations},
                      {"iterations", t.n_iterations},
                      {"rni_global", t.rni_global},
                      {"rni_global_censored", t.rni_global_censored},
                      {"rni_local", t.rni_local},
                      {"rni_local_censored", t.rni_local_censored},
                      {"n_differences", t.n_differences},
                      {"sd_differences", NumOrNull(t.sd_differences)},
                      {"best_global", NumOrNull(t.best_global)},
                      {"best_local", NumOrNull(t.best_local)},
                      {"final_global", NumOrNull(t.final_global)},
                      {"final_local", NumOrNull(t.final_local)},
                      {"wall_time_s", NumOrNull(t.wall_time_s)}});
  }
  j["trials"] = trials;
  json per_method = json::object();
  for (const MethodFigures& m : r.per_method) {
    json mj = {{"ok", m.n_ok},
               {"failed", m.n_failed},
               {"censored_global", m.censored_global},
               {"censored_local", m.censored_local},
               {"halts", m.halts},
               {"median_timings_ms", m.median_timings_ms}};
    for (const auto& [fig, s] : m.summary) mj[fig] = SummaryToJson(s);
    per_method[m.method] = mj;
  }
  j["per_method"] = per_method;
  json paired = json::array();
  for (const PairedComparison& p : r.paired) {
    const stats::WilcoxonResult& w = p.wilcoxon;
    paired.push_back({{"figure", p.figure},
                      {"method_a", p.method_a},
                      {"method_b", p.method_b},
                      {"n_pairs", w.n_pairs},
                      {"n_zeros", w.n_zeros},
                      {"n", w.n},
                      {"ties", w.has_ties},
                      {"w_plus", w.w_plus},
                      {"w_minus", w.w_minus},
                      {"exact", w.exact},
                      {"z", w.z},
                      {"p_value", NumOrNull(w.p_value)}});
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
      "trial_id,config,config_index,method,status,max_iterations,rni_global,"
      "rni_global_censored,rni_local,rni_local_censored\n";
  for (const TrialFigures& t : r.trials) {
    s += CsvStr(t.trial_id) + "," + CsvStr(t.config) + "," + std::to_string(t.config_index) + "," +
         CsvStr(t.method) + "," + t.status + "," + std::to_string(t.max_iterations) + "," +
         std::to_string(t.rni_global) + "," + (t.rni_global_censored ? "1" : "0") + "," +
         std::to_string(t.rni_local) + "," + (t.rni_local_censored ? "1" : "0") + "\n";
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
  std::string s =
      "trial_id,config,config_index,method,status,iterations,best_global,best_local,"
      "final_global,final_local\n";
  for (const TrialFigures& t : r.trials) {
    s += CsvStr(t.trial_id) + "," + CsvStr(t.config) + "," + std::to_string(t.config_index) + "," +
         CsvStr(t.method) + "," + t.status + "," + std::to_string(t.n_iterations) + "," +
         CsvNum(t.best_global) + "," + CsvNum(t.best_local) + "," + CsvNum(t.final_global) + "," +
         CsvNum(t.final_local) + "\n";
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
      "local_flatness_raw,local_flatness,coverage,wrinkle_count";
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
      for (const std::string& n : fixed) cell(timing(it.timings_ms, n));
      for (const std::string& n : extra) cell(timing(it.timings_ms, n));
      for (const std::string& n : stages) cell(timing(it.stage_timings_ms, n));
      s += "\n";
    }
  }
  return s;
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

  const std::vector<std::pair<std::string, std::string>> svgs = {
      {"flatness_curves.svg", FlatnessCurvesSvg(r)},
      {"quality.svg", QualitySvg(r)},
      {"timings.svg", TimingsSvg(r)}};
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
