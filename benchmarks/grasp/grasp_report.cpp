#include "benchmarks/grasp/grasp_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "benchmarks/grasp/grasp_items.h"
#include "benchmarks/grasp/grasp_record.h"
#include "benchmarks/report/svg.h"
#include "benchmarks/stats/stats.h"
#include "cell/error.h"

namespace cb::report {
namespace {

using nlohmann::json;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

std::string Fmt(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}
std::string Pct(double rate01, int digits = 1) {
  return std::isfinite(rate01) ? Fmt(100.0 * rate01, digits) + "%" : "n/a";
}

std::string CsvQuote(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string MdEscape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '|')
      o += "\\|";
    else if (c == '\n')
      o += ' ';
    else
      o += c;
  }
  return o;
}

void Accumulate(GraspGroupFigures* g, const GraspTrialRecord& t, int max_attempts) {
  if (t.status != "ok") {
    ++g->n_failed;
    return;
  }
  ++g->n;
  ++g->halts[t.halt];
  g->first_attempt.k += t.first_attempt_success;
  g->success_within_cap.k += t.success;
  if (static_cast<int>(g->attempts_histogram.size()) < max_attempts)
    g->attempts_histogram.resize(max_attempts, 0);
  if (t.success && t.attempts_to_success >= 1) {
    if (t.attempts_to_success > static_cast<int>(g->attempts_histogram.size()))
      g->attempts_histogram.resize(t.attempts_to_success, 0);
    ++g->attempts_histogram[t.attempts_to_success - 1];
  } else {
    ++g->no_success;
  }
}

void Finish(GraspGroupFigures* g, const std::vector<double>& attempts) {
  g->first_attempt = WilsonProportion(g->first_attempt.k, g->n);
  g->success_within_cap = WilsonProportion(g->success_within_cap.k, g->n);
  g->mean_attempts = stats::Mean(attempts);
  g->sd_attempts = stats::SampleSd(attempts);
}

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

std::string RunField(const json& run, const char* key) {
  if (!run.is_object() || !run.contains(key)) return "unknown";
  const json& v = run[key];
  return v.is_string() ? v.get<std::string>() : v.dump();
}

const bench::ThesisGraspFigures* ThesisFor(const std::string& category) {
  for (const auto& t : bench::ThesisGraspTables())
    if (t.category == category) return &t;
  return nullptr;
}

}  // namespace

GraspTrialRecord GraspTrialFromEpisode(const bench::EpisodeRecord& r) {
  GraspTrialRecord t;
  t.trial_id = r.trial_id;
  t.status = r.status;
  t.failure = r.failure;
  t.item = r.trial.value("item", r.config);
  t.category = r.trial.value("category", "");
  t.item_index = r.config_index;
  t.trial = r.trial.value("trial", 0);
  t.seed = r.seed;
  t.wall_time_s = r.wall_time_s;
  t.max_attempts = r.trial.value("max_attempts", 0);
  t.halt = policies::HaltName(r.halt);
  if (t.status != "ok") return t;
  const std::string where = "trial '" + r.trial_id + "'";
  if (!r.result.contains("success") || !r.result["success"].is_boolean())
    throw Error(where + ": field 'result.success': missing");
  t.success = r.result["success"].get<bool>();
  t.first_attempt_success = r.result.value("first_attempt_success", false);
  t.attempts_to_success =
      r.result["attempts_to_success"].is_number() ? r.result["attempts_to_success"].get<int>() : 0;
  t.n_attempts = r.result.value("n_attempts", 0);
  if (t.success && t.attempts_to_success < 1)
    throw Error(where + ": field 'result.attempts_to_success': must be >= 1 for a success");
  for (const bench::GraspAttempt& a :
       bench::GraspAttempts(r, r.trial.value("success_height", 0.10))) {
    GraspAttemptRecord g;
    g.attempt = a.attempt;
    g.strategy = a.strategy;
    g.executed = a.executed;
    g.success = a.success;
    g.touch_after_close = a.touch_after_close;
    g.n_candidates = a.n_candidates;
    g.skip_reasons = a.skip_reasons;
    for (const auto& [k, v] : a.timings_ms) g.timings_ms[k + "_ms"] = v;
    t.attempts.push_back(std::move(g));
  }
  return t;
}

GraspTrials ReadGraspTrials(const std::filesystem::path& file) {
  const bench::EpisodesFile f = bench::ReadEpisodesJsonl(file);
  GraspTrials out;
  out.path = file;
  out.warnings = f.warnings;
  for (const auto& r : f.trials) {
    GraspTrialRecord t = GraspTrialFromEpisode(r);
    t.line = r.line;
    out.trials.push_back(std::move(t));
  }
  std::stable_sort(out.trials.begin(), out.trials.end(), [](const auto& a, const auto& b) {
    return a.item_index != b.item_index ? a.item_index < b.item_index : a.trial < b.trial;
  });
  return out;
}

Proportion WilsonProportion(int k, int n, double z) {
  Proportion p;
  p.k = k;
  p.n = n;
  if (n <= 0) {
    p.rate = p.low = p.high = kNan;
    return p;
  }
  const double ph = static_cast<double>(k) / n, z2 = z * z;
  const double denom = 1 + z2 / n;
  const double centre = (ph + z2 / (2.0 * n)) / denom;
  const double half = z * std::sqrt(ph * (1 - ph) / n + z2 / (4.0 * n * n)) / denom;
  p.rate = ph;
  p.low = std::max(0.0, centre - half);
  p.high = std::min(1.0, centre + half);
  // exact ends (rounding would leave 1 - 1e-16): the interval of k = 0 starts at 0, k = n ends at 1
  if (k == 0) p.low = 0.0;
  if (k == n) p.high = 1.0;
  return p;
}

std::string RefusalClass(const std::string& reason) {
  size_t first = reason.find(": ");
  size_t cut = first == std::string::npos ? std::string::npos : reason.find(": ", first + 2);
  std::string c = reason.substr(0, cut);
  for (char& ch : c)
    if (ch >= '0' && ch <= '9') ch = '#';
  // runs of # to one
  std::string o;
  for (char ch : c)
    if (!(ch == '#' && !o.empty() && o.back() == '#')) o += ch;
  return o;
}

GraspReport BuildGraspReport(GraspTrials data, json run) {
  if (data.trials.empty()) throw Error(data.path.string() + ": no trial records");
  GraspReport r;
  r.run = std::move(run);
  r.data = std::move(data);
  for (const auto& t : r.data.trials) r.max_attempts = std::max(r.max_attempts, t.max_attempts);
  // categories in the thesis's order first, then any others in record order
  std::set<std::string> present;
  for (const auto& t : r.data.trials) present.insert(t.category);
  for (const auto& th : bench::ThesisGraspTables())
    if (present.count(th.category)) r.categories.push_back(th.category);
  for (const auto& t : r.data.trials)
    if (std::find(r.categories.begin(), r.categories.end(), t.category) == r.categories.end())
      r.categories.push_back(t.category);
  std::map<std::string, std::vector<double>> att_item, att_cat;
  std::vector<double> att_all, walls;
  std::map<std::string, std::vector<double>> timing_values;
  for (const auto& t : r.data.trials) {
    auto& items = r.items_by_category[t.category];
    if (std::find(items.begin(), items.end(), t.item) == items.end()) items.push_back(t.item);
    GraspGroupFigures& gi = r.per_item[t.item];
    gi.name = t.item;
    GraspGroupFigures& gc = r.per_category[t.category];
    gc.name = t.category;
    r.overall.name = "all";
    Accumulate(&gi, t, r.max_attempts);
    Accumulate(&gc, t, r.max_attempts);
    Accumulate(&r.overall, t, r.max_attempts);
    if (std::isfinite(t.wall_time_s) && t.status == "ok") {
      walls.push_back(t.wall_time_s);
      r.sum_trial_wall_s += t.wall_time_s;
    }
    if (t.status != "ok") continue;
    if (t.success) {
      att_item[t.item].push_back(t.attempts_to_success);
      att_cat[t.category].push_back(t.attempts_to_success);
      att_all.push_back(t.attempts_to_success);
    }
    for (const auto& a : t.attempts) {
      if (a.executed) {
        auto& s = r.per_strategy[a.strategy];
        ++s.first;
        s.second += a.success;
      }
      for (const auto& why : a.skip_reasons) ++r.refusal_classes[RefusalClass(why)];
      for (const auto& [k, v] : a.timings_ms) timing_values[k].push_back(v);
    }
  }
  for (auto& [name, g] : r.per_item) Finish(&g, att_item[name]);
  for (auto& [name, g] : r.per_category) Finish(&g, att_cat[name]);
  Finish(&r.overall, att_all);
  std::vector<double> cat_rates, cat_means;
  for (const auto& c : r.categories) {
    const auto& g = r.per_category[c];
    if (g.n > 0) cat_rates.push_back(g.first_attempt.rate);
    if (std::isfinite(g.mean_attempts)) cat_means.push_back(g.mean_attempts);
  }
  r.category_mean_first_attempt = stats::Mean(cat_rates);
  r.category_mean_attempts = stats::Mean(cat_means);
  for (const auto& [k, v] : timing_values) r.median_timings_ms[k] = stats::Median(v);
  r.median_trial_wall_s = stats::Median(walls);
  return r;
}

std::string GraspTablesMarkdown(const GraspReport& r, const std::string& png_note) {
  std::ostringstream md;
  const json opts = r.run.is_object() && r.run.contains("options") ? r.run["options"] : json();
  md << "# Grasping benchmark report (thesis 4.6.1, Tables 4.1 and 4.2)\n\n"
     << "## How this was produced\n\n"
     << "| field | value |\n| --- | --- |\n"
     << "| suite | `" << RunField(r.run, "suite") << "` |\n"
     << "| git revision | `" << RunField(r.run, "git_revision") << "` |\n"
     << "| run date | " << RunField(r.run, "date") << " |\n"
     << "| machine | " << MdEscape(RunField(r.run, "machine")) << " |\n"
     << "| command | `" << MdEscape(RunField(r.run, "command")) << "` |\n"
     << "| base seed | " << (opts.is_object() ? opts.value("seed", json()).dump() : "unknown")
     << " (per-trial drop seeds: `trials.csv`) |\n"
     << "| options | `" << (opts.is_object() ? MdEscape(opts.dump()) : "unknown") << "` |\n"
     << "| report generated | " << UtcNow() << " by `clothbench report` from `"
     << r.data.path.filename().string() << "` alone |\n\n";
  md << "Records: " << r.data.trials.size() << " trials (" << r.overall.n << " ok, "
     << r.overall.n_failed << " failed and left out of every figure), " << r.per_item.size()
     << " items, at most " << r.max_attempts << " grasp attempts per trial. " << png_note << "\n\n";
  for (const auto& w : r.data.warnings) md << "- reader warning: " << MdEscape(w) << "\n";
  if (!r.data.warnings.empty()) md << "\n";

  // Table 4.1
  md << "## Table 4.1: first-attempt grasping success rate\n\n"
     << "A trial succeeds at an attempt when, after closing, the touch signal is on, and after "
        "lifting 10 cm and holding 1 s it is still on with the held cloth at least 10 cm above "
        "the table. Ours: first attempt succeeded / trials; 95 % Wilson interval in brackets. "
        "The average is the mean of the category rates, as the thesis's 84.7 %.\n\n";
  md << "| Success rate |";
  for (const auto& c : r.categories) md << " " << bench::CategoryDisplayName(c) << " |";
  md << " average |\n|---|";
  for (size_t i = 0; i <= r.categories.size(); ++i) md << "---|";
  md << "\n| categories (ours) |";
  for (const auto& c : r.categories)
    md << " " << Pct(r.per_category.at(c).first_attempt.rate) << " |";
  md << " " << Pct(r.category_mean_first_attempt) << " |\n| 95 % interval (ours) |";
  for (const auto& c : r.categories) {
    const auto& p = r.per_category.at(c).first_attempt;
    md << " " << Pct(p.low, 0) << "-" << Pct(p.high, 0) << " |";
  }
  md << " |\n| categories (thesis) |";
  for (const auto& c : r.categories) {
    const auto* th = ThesisFor(c);
    md << " " << (th ? Fmt(th->success_percent, 1) + "%" : "-") << " |";
  }
  md << " " << Fmt(bench::kThesisAverageSuccess, 1) << "% |\n| items (ours) |";
  for (const auto& c : r.categories) {
    md << " ";
    for (const auto& it : r.items_by_category.at(c))
      md << Pct(r.per_item.at(it).first_attempt.rate, 0) << " ";
    md << "|";
  }
  md << " |\n| items (thesis) |";
  for (const auto& c : r.categories) {
    const auto* th = ThesisFor(c);
    md << " ";
    if (th)
      for (double v : th->item_success) md << Fmt(v, 0) << "% ";
    md << "|";
  }
  md << " |\n| trials per item (ours) |";
  for (const auto& c : r.categories) {
    md << " ";
    for (const auto& it : r.items_by_category.at(c)) md << r.per_item.at(it).n << " ";
    md << "|";
  }
  md << " |\n\nItems in column order: ";
  for (size_t i = 0; i < r.categories.size(); ++i) {
    md << (i ? "; " : "");
    const auto& its = r.items_by_category.at(r.categories[i]);
    for (size_t k = 0; k < its.size(); ++k) md << (k ? ", " : "") << its[k];
  }
  md << ". Thesis: 20 trials per item.\n\n";

  // Table 4.2
  md << "## Table 4.2: grasp attempts per successful grasp\n\n"
     << "Mean number of attempts to the first success over the trials that succeeded within "
     << r.max_attempts
     << " attempts (attempts alternate flatness- and height-priority, "
        "flatness first). The average is the mean of the category means, as the thesis's "
        "1.17. Thesis: 10 experiments per item, all of which succeeded eventually.\n\n";
  md << "| Number of trials |";
  for (const auto& c : r.categories) md << " " << bench::CategoryDisplayName(c) << " |";
  md << " average |\n|---|";
  for (size_t i = 0; i <= r.categories.size(); ++i) md << "---|";
  md << "\n| categories (ours) |";
  for (const auto& c : r.categories)
    md << " " << Fmt(r.per_category.at(c).mean_attempts, 2) << " |";
  md << " " << Fmt(r.category_mean_attempts, 2) << " |\n| categories (thesis) |";
  for (const auto& c : r.categories) {
    const auto* th = ThesisFor(c);
    md << " " << (th ? Fmt(th->mean_trials, 2) : "-") << " |";
  }
  md << " " << Fmt(bench::kThesisAverageTrials, 2) << " |\n| items (ours) |";
  for (const auto& c : r.categories) {
    md << " ";
    for (const auto& it : r.items_by_category.at(c))
      md << Fmt(r.per_item.at(it).mean_attempts, 1) << " ";
    md << "|";
  }
  md << " |\n| items (thesis) |";
  for (const auto& c : r.categories) {
    const auto* th = ThesisFor(c);
    md << " ";
    if (th)
      for (double v : th->item_mean_trials) md << Fmt(v, 1) << " ";
    md << "|";
  }
  md << " |\n| successes / trials (ours) |";
  for (const auto& c : r.categories) {
    const auto& g = r.per_category.at(c);
    md << " " << g.success_within_cap.k << "/" << g.n << " |";
  }
  md << " " << r.overall.success_within_cap.k << "/" << r.overall.n << " |\n\n";

  // histogram
  md << "## Attempts to the first success\n\n| attempts |";
  const int nh = std::max<int>(r.max_attempts, 4);
  for (int k = 1; k <= nh; ++k) md << " " << k << " |";
  md << " no success |\n|---|";
  for (int k = 0; k <= nh; ++k) md << "---|";
  md << "\n| ours (trials) |";
  for (int k = 1; k <= nh; ++k)
    md << " "
       << (k <= static_cast<int>(r.overall.attempts_histogram.size())
               ? r.overall.attempts_histogram[k - 1]
               : 0)
       << " |";
  md << " " << r.overall.no_success << " |\n| thesis (of 150 successes) |";
  for (int k = 1; k <= nh; ++k) {
    const auto& h = bench::ThesisAttemptHistogram();
    md << " " << (k <= static_cast<int>(h.size()) ? h[k - 1] : 0) << " |";
  }
  md << " - |\n\n";

  // per item
  md << "## Per item\n\n| item | category | trials | failed | first attempt | 95 % interval | "
        "success within cap | mean attempts (SD) | halts "
        "|\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& c : r.categories)
    for (const auto& it : r.items_by_category.at(c)) {
      const auto& g = r.per_item.at(it);
      md << "| " << it << " | " << c << " | " << g.n << " | " << g.n_failed << " | "
         << g.first_attempt.k << "/" << g.n << " (" << Pct(g.first_attempt.rate) << ") | "
         << Pct(g.first_attempt.low, 0) << "-" << Pct(g.first_attempt.high, 0) << " | "
         << g.success_within_cap.k << "/" << g.n << " | " << Fmt(g.mean_attempts, 2) << " ("
         << Fmt(g.sd_attempts, 2) << ") | ";
      bool first = true;
      for (const auto& [h, n] : g.halts) {
        md << (first ? "" : ", ") << h << " " << n;
        first = false;
      }
      md << " |\n";
    }
  md << "\n## Strategies\n\n| strategy | grasps executed | succeeded | rate |\n|---|---|---|---|\n";
  for (const auto& [s, v] : r.per_strategy)
    md << "| " << s << " | " << v.first << " | " << v.second << " | "
       << Pct(v.first ? static_cast<double>(v.second) / v.first : kNan) << " |\n";
  md << "\n## Planner refusals (candidates skipped, by reason)\n\n";
  if (r.refusal_classes.empty()) {
    md << "None.\n";
  } else {
    md << "| reason | count |\n|---|---|\n";
    std::vector<std::pair<int, std::string>> sorted;
    for (const auto& [k, v] : r.refusal_classes) sorted.push_back({-v, k});
    std::sort(sorted.begin(), sorted.end());
    for (const auto& [v, k] : sorted) md << "| " << MdEscape(k) << " | " << -v << " |\n";
  }
  md << "\n## Timing\n\n| figure | value |\n|---|---|\n"
     << "| median wall time of one trial | " << Fmt(r.median_trial_wall_s, 2) << " s |\n"
     << "| sum of trial wall times | " << Fmt(r.sum_trial_wall_s, 1) << " s |\n";
  if (r.run.is_object() && r.run.contains("wall_time_s") && r.run["wall_time_s"].is_number()) {
    const double wall = r.run["wall_time_s"].get<double>();
    const int ran = r.run.value("trials_run", 0);
    md << "| wall time of the last invocation (run.json) | " << Fmt(wall, 1) << " s for " << ran
       << " trials |\n| trials per minute (that invocation) | "
       << Fmt(wall > 0 ? 60.0 * ran / wall : kNan, 1) << " |\n";
  }
  for (const auto& [k, v] : r.median_timings_ms)
    md << "| median " << k << " per attempt | " << Fmt(v, 1) << " ms |\n";
  bool any_failed = false;
  for (const auto& t : r.data.trials) any_failed = any_failed || t.status != "ok";
  if (any_failed) {
    md << "\n## Failed trials\n\n| trial | seed | message |\n|---|---|---|\n";
    for (const auto& t : r.data.trials)
      if (t.status != "ok")
        md << "| " << t.trial_id << " | " << t.seed << " | " << MdEscape(t.failure) << " |\n";
  }
  return md.str();
}

namespace {
json GroupJson(const GraspGroupFigures& g) {
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  return {{"trials", g.n},
          {"failed", g.n_failed},
          {"first_attempt_successes", g.first_attempt.k},
          {"first_attempt_rate", num(g.first_attempt.rate)},
          {"first_attempt_ci95", {num(g.first_attempt.low), num(g.first_attempt.high)}},
          {"successes_within_cap", g.success_within_cap.k},
          {"success_within_cap_rate", num(g.success_within_cap.rate)},
          {"mean_attempts_to_success", num(g.mean_attempts)},
          {"sd_attempts_to_success", num(g.sd_attempts)},
          {"attempts_histogram", g.attempts_histogram},
          {"no_success", g.no_success},
          {"halts", g.halts}};
}
}  // namespace

json GraspSummaryJson(const GraspReport& r) {
  json items = json::object(), cats = json::object();
  for (const auto& [k, g] : r.per_item) items[k] = GroupJson(g);
  for (const auto& [k, g] : r.per_category) {
    cats[k] = GroupJson(g);
    if (const auto* th = ThesisFor(k))
      cats[k]["thesis"] = {{"first_attempt_percent", th->success_percent},
                           {"item_first_attempt_percent", th->item_success},
                           {"mean_trials", th->mean_trials},
                           {"item_mean_trials", th->item_mean_trials}};
  }
  json strat = json::object();
  for (const auto& [k, v] : r.per_strategy)
    strat[k] = {{"executed", v.first}, {"succeeded", v.second}};
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  return {{"suite", "grasp"},
          {"run", r.run},
          {"records", r.data.path.filename().string()},
          {"warnings", r.data.warnings},
          {"max_attempts", r.max_attempts},
          {"overall", GroupJson(r.overall)},
          {"category_mean_first_attempt_rate", num(r.category_mean_first_attempt)},
          {"category_mean_attempts", num(r.category_mean_attempts)},
          {"thesis",
           {{"average_first_attempt_percent", bench::kThesisAverageSuccess},
            {"average_trials", bench::kThesisAverageTrials},
            {"attempts_histogram_of_150", bench::ThesisAttemptHistogram()}}},
          {"categories", cats},
          {"items", items},
          {"strategies", strat},
          {"refusal_classes", r.refusal_classes},
          {"median_timings_ms", r.median_timings_ms},
          {"median_trial_wall_s", num(r.median_trial_wall_s)},
          {"sum_trial_wall_s", r.sum_trial_wall_s}};
}

std::string GraspTrialsCsv(const GraspReport& r) {
  std::ostringstream s;
  s << "trial_id,item,category,trial,seed,status,success,first_attempt_success,"
       "attempts_to_success,n_attempts,halt,wall_time_s,failure\n";
  for (const auto& t : r.data.trials)
    s << CsvQuote(t.trial_id) << "," << t.item << "," << t.category << "," << t.trial << ","
      << t.seed << "," << t.status << "," << t.success << "," << t.first_attempt_success << ","
      << (t.success ? std::to_string(t.attempts_to_success) : "") << "," << t.n_attempts << ","
      << t.halt << "," << (std::isfinite(t.wall_time_s) ? Fmt(t.wall_time_s, 3) : "") << ","
      << CsvQuote(t.failure) << "\n";
  return s.str();
}

std::string GraspAttemptsCsv(const GraspReport& r) {
  std::ostringstream s;
  s << "trial_id,item,category,attempt,strategy,executed,n_candidates,refusals,"
       "touch_after_close,success,capture_ms,parse_ms,plan_ms\n";
  auto ms = [](const GraspAttemptRecord& a, const char* k) {
    auto it = a.timings_ms.find(k);
    return it == a.timings_ms.end() ? std::string() : Fmt(it->second, 2);
  };
  for (const auto& t : r.data.trials)
    for (const auto& a : t.attempts)
      s << CsvQuote(t.trial_id) << "," << t.item << "," << t.category << "," << a.attempt << ","
        << a.strategy << "," << a.executed << "," << a.n_candidates << "," << a.skip_reasons.size()
        << "," << a.touch_after_close << "," << a.success << "," << ms(a, "capture_ms") << ","
        << ms(a, "parse_ms") << "," << ms(a, "plan_ms") << "\n";
  return s.str();
}

std::string GraspItemsCsv(const GraspReport& r) {
  std::ostringstream s;
  s << "level,name,category,trials,failed,first_attempt_successes,first_attempt_rate,ci_low,"
       "ci_high,successes_within_cap,mean_attempts,sd_attempts,thesis_first_attempt_percent,"
       "thesis_mean_trials\n";
  auto row = [&](const std::string& level, const std::string& name, const std::string& cat,
                 const GraspGroupFigures& g, double th_rate, double th_trials) {
    s << level << "," << name << "," << cat << "," << g.n << "," << g.n_failed << ","
      << g.first_attempt.k << "," << Fmt(g.first_attempt.rate, 4) << ","
      << Fmt(g.first_attempt.low, 4) << "," << Fmt(g.first_attempt.high, 4) << ","
      << g.success_within_cap.k << "," << Fmt(g.mean_attempts, 4) << "," << Fmt(g.sd_attempts, 4)
      << "," << Fmt(th_rate, 1) << "," << Fmt(th_trials, 2) << "\n";
  };
  for (const auto& c : r.categories) {
    const auto* th = ThesisFor(c);
    const auto& its = r.items_by_category.at(c);
    for (size_t k = 0; k < its.size(); ++k) {
      // thesis items by position within the category (item 1..3)
      double tr = kNan, tt = kNan;
      if (th && k < th->item_success.size()) {
        tr = th->item_success[k];
        tt = th->item_mean_trials[k];
      }
      row("item", its[k], c, r.per_item.at(its[k]), tr, tt);
    }
    row("category", c, c, r.per_category.at(c), th ? th->success_percent : kNan,
        th ? th->mean_trials : kNan);
  }
  row("all", "all", "", r.overall, bench::kThesisAverageSuccess, bench::kThesisAverageTrials);
  return s.str();
}

std::string SuccessPerCategorySvg(const GraspReport& r) {
  const double w = 640, h = 380;
  SvgDocument doc(w, h);
  const int n = static_cast<int>(r.categories.size()) + 1;
  PlotFrame f(&doc, 60, 40, w - 90, h - 100, 0, n, 0, 100);
  f.DrawAxes("", "first-attempt success [%]", "Grasping success per category (thesis Table 4.1)", n,
             5);
  const double bw = (f.X(1) - f.X(0)) * 0.35;
  for (int i = 0; i < n; ++i) {
    const bool avg = i == n - 1;
    const std::string cat = avg ? "" : r.categories[i];
    const double ours =
        100.0 * (avg ? r.category_mean_first_attempt : r.per_category.at(cat).first_attempt.rate);
    const auto* th = avg ? nullptr : ThesisFor(cat);
    const double thesis = avg ? bench::kThesisAverageSuccess : (th ? th->success_percent : kNan);
    const double xc = f.X(i + 0.5);
    if (std::isfinite(ours)) {
      doc.Rect(xc - bw, f.Y(ours), bw, f.Y(0) - f.Y(ours), "#1f77b4");
      if (!avg) {  // Wilson interval
        const auto& p = r.per_category.at(cat).first_attempt;
        doc.Line(xc - bw / 2, f.Y(100 * p.low), xc - bw / 2, f.Y(100 * p.high),
                 Stroke{"#000000", 1.2, ""});
      }
    }
    if (std::isfinite(thesis)) doc.Rect(xc, f.Y(thesis), bw, f.Y(0) - f.Y(thesis), "#ff7f0e");
    doc.Text(xc, h - 40, avg ? "average" : bench::CategoryDisplayName(cat), 11, "middle");
  }
  doc.Rect(w - 200, 48, 10, 10, "#1f77b4");
  doc.Text(w - 185, 57, "ours (95 % Wilson interval)", 10);
  doc.Rect(w - 200, 64, 10, 10, "#ff7f0e");
  doc.Text(w - 185, 73, "thesis", 10);
  return doc.str();
}

std::string AttemptsHistogramSvg(const GraspReport& r) {
  const double w = 640, h = 360;
  SvgDocument doc(w, h);
  const int nh = std::max<int>(r.max_attempts, 4);
  const int nb = nh + 1;  // + "none"
  const int ours_total = r.overall.n;
  const auto& th = bench::ThesisAttemptHistogram();
  PlotFrame f(&doc, 60, 40, w - 90, h - 100, 0, nb, 0, 100);
  f.DrawAxes("", "trials [%]",
             "Attempts to the first success (ours: % of trials; thesis: % of 150)", nb, 5);
  const double bw = (f.X(1) - f.X(0)) * 0.35;
  for (int k = 0; k < nb; ++k) {
    const bool none = k == nh;
    const int count = none ? r.overall.no_success
                           : (k < static_cast<int>(r.overall.attempts_histogram.size())
                                  ? r.overall.attempts_histogram[k]
                                  : 0);
    const double ours = ours_total ? 100.0 * count / ours_total : kNan;
    const double thesis =
        none ? 0.0 : 100.0 * (k < static_cast<int>(th.size()) ? th[k] : 0) / 150.0;
    const double xc = f.X(k + 0.5);
    if (std::isfinite(ours)) doc.Rect(xc - bw, f.Y(ours), bw, f.Y(0) - f.Y(ours), "#1f77b4");
    doc.Rect(xc, f.Y(thesis), bw, f.Y(0) - f.Y(thesis), "#ff7f0e");
    doc.Text(xc, h - 40, none ? "none" : std::to_string(k + 1), 11, "middle");
  }
  doc.Text(w / 2, h - 20, "grasp attempts to the first success", 11, "middle");
  doc.Rect(w - 160, 48, 10, 10, "#1f77b4");
  doc.Text(w - 145, 57, "ours", 10);
  doc.Rect(w - 160, 64, 10, 10, "#ff7f0e");
  doc.Text(w - 145, 73, "thesis", 10);
  return doc.str();
}

namespace {
void WriteText(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
  if (!out) throw Error(p.string() + ": cannot write");
}
}  // namespace

WrittenGraspReport WriteGraspReport(const std::filesystem::path& run_dir, bool write_png) {
  const auto trials_path = run_dir / "trials.jsonl";
  json run = json::object();
  if (std::filesystem::exists(run_dir / "run.json")) {
    std::ifstream in(run_dir / "run.json");
    try {
      run = json::parse(in);
    } catch (const json::exception& e) {
      throw Error((run_dir / "run.json").string() + ": not valid JSON: " + e.what());
    }
    if (!run.is_object()) throw Error((run_dir / "run.json").string() + ": not a JSON object");
  }
  GraspReport r = BuildGraspReport(ReadGraspTrials(trials_path), run);
  WrittenGraspReport w;
  w.warnings = r.data.warnings;
  w.n_trials = static_cast<int>(r.data.trials.size());
  w.n_failed = r.overall.n_failed;
  const std::vector<std::pair<std::string, std::string>> svgs = {
      {"success_per_category.svg", SuccessPerCategorySvg(r)},
      {"attempts_histogram.svg", AttemptsHistogramSvg(r)}};
  std::vector<std::filesystem::path> files;
  for (const auto& [name, text] : svgs) {
    WriteText(run_dir / name, text);
    files.push_back(run_dir / name);
  }
  std::string png_note = "PNG copies of the plots: not requested.";
  if (write_png) {
    const std::filesystem::path rsvg = FindOnPath("rsvg-convert");
    if (rsvg.empty()) {
      png_note =
          "PNG copies of the plots: not written (rsvg-convert, Debian package "
          "librsvg2-bin, is not installed); the SVGs are complete.";
    } else {
      bool ok = true;
      std::string why;
      for (const auto& [name, text] : svgs) {
        std::filesystem::path png = run_dir / name;
        png.replace_extension(".png");
        if (!RasteriseSvg(rsvg, run_dir / name, png, &why)) {
          ok = false;
          break;
        }
        files.push_back(png);
      }
      w.png_written = ok;
      png_note = ok ? "PNG copies of the plots written with rsvg-convert."
                    : "PNG copies of the plots: not written (" + why + ").";
    }
  }
  WriteText(run_dir / "tables.md", GraspTablesMarkdown(r, png_note));
  w.files.push_back(run_dir / "tables.md");
  WriteText(run_dir / "summary.json", GraspSummaryJson(r).dump(2) + "\n");
  w.files.push_back(run_dir / "summary.json");
  for (const auto& [name, text] :
       std::vector<std::pair<std::string, std::string>>{{"trials.csv", GraspTrialsCsv(r)},
                                                        {"attempts.csv", GraspAttemptsCsv(r)},
                                                        {"items.csv", GraspItemsCsv(r)}}) {
    WriteText(run_dir / name, text);
    w.files.push_back(run_dir / name);
  }
  for (const auto& f : files) w.files.push_back(f);
  return w;
}

bool IsGraspRun(const std::filesystem::path& run_dir) {
  const auto rj = run_dir / "run.json";
  if (std::filesystem::exists(rj)) {
    std::ifstream in(rj);
    const json run = json::parse(in, nullptr, false);
    if (run.is_object() && run.contains("suite") && run["suite"].is_string())
      return run["suite"] == "grasp";
  }
  std::ifstream in(run_dir / "trials.jsonl");
  std::string line;
  while (std::getline(in, line)) {
    const json j = json::parse(line, nullptr, false);
    if (j.is_object()) return j.value("suite", "") == "grasp";
  }
  return false;
}

}  // namespace cb::report
