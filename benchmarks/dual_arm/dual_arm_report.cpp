#include "benchmarks/dual_arm/dual_arm_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <tuple>

#include "benchmarks/report/km_plot.h"
#include "benchmarks/report/svg.h"
#include "benchmarks/stats/stats.h"
#include "benchmarks/stats/survival.h"
#include "cell/error.h"

namespace cb::bench {
namespace fs = std::filesystem;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kLevel = 0.95;  // of every interval in the report

// Thesis Table 4.3 (robot head, 8 single-wrinkle states x 5 repeats).
const std::vector<double> kThesis43Rni = {1, 1, 1, 1, 1, 1, 1, 1};
const std::vector<double> kThesis43Dual = {100, 100, 80, 100, 0, 100, 100, 100};  // avg 85 %
const std::vector<double> kThesis43Grasp = {100, 100, 100, 100, 100, 100, 100, 100};
// Thesis Table 4.4, robot head rows: RNI (dual-planned iterations).
const std::vector<double> kThesis44Dual = {4, 5, 6, 5, 4, 5, 4, 5, 3, 6};  // 4.7, SD 0.95
const std::vector<double> kThesis44DualPlanned = {4, 4, 4, 4, 3, 3, 2, 2, 2, 3};  // 3.1
const std::vector<double> kThesis44Single = {7, 12, 5, 8, 7, 7, 12, 14, 8, 6};  // 8.6, SD 2.99
// Thesis Table 4.5.
const std::map<std::string, std::vector<double>> kThesis45 = {
    {"towel", {4, 5, 6, 5, 4, 5, 4, 5, 3, 6}},      // 4.7, SD 0.95
    {"tshirt", {5, 7, 12, 11, 7, 8, 12, 9, 12, 6}},  // 8.9, SD 2.68
    {"shorts", {11, 10, 5, 14, 4, 3, 4, 3, 2, 7}}};  // 6.3, SD 4.05

std::string Fmt(const char* f, double x) {
  if (!std::isfinite(x)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof(buf), f, x);
  return buf;
}

nlohmann::json Num(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }
double Get(const nlohmann::json& j, const char* k) {
  return j.contains(k) && j[k].is_number() ? j[k].get<double>() : kNaN;
}

double Rate(int num, int den) { return den > 0 ? 100.0 * num / den : kNaN; }

std::string CsvEscape(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

}  // namespace

bool RefereeFlatCriterion::Holds(const RefereeFigures& r) const {
  return std::isfinite(r.coverage) && std::isfinite(r.max_wrinkle_height) &&
         r.coverage >= min_coverage && r.max_wrinkle_height < max_wrinkle_height;
}

DualArmTrialFigures ComputeDualArmFigures(const EpisodeRecord& t,
                                          const RefereeFlatCriterion& criterion) {
  DualArmTrialFigures f;
  f.trial_id = t.trial_id;
  f.config = t.config;
  f.status = t.status;
  f.failure = t.failure;
  f.halt = policies::HaltName(t.halt);
  f.group = t.trial.value("group", "");
  f.policy = t.trial.value("mode", "");
  f.config_index = t.config_index;
  f.repeat = t.trial.value("repeat", 1);
  f.angle_deg = t.trial.value("angle_deg", 0.0);
  f.wall_time_s = t.wall_time_s;
  f.max_iterations = t.max_iterations;
  f.flattened = f.status == "ok" && (f.halt == "flat" || f.halt == "no_wrinkle");
  f.final_global_flatness = kNaN;
  for (const IterationRecord& it : t.iterations) {
    if (it.perception) f.final_global_flatness = it.perception->global_flatness;
    const nlohmann::json& d = it.decision.details;
    if (!d.empty()) {  // the policy planned (it was asked and the task was not done)
      ++f.decisions;
      if (d.value("dual_planned", false)) ++f.dual_planned;
      if (d.value("halt", "") == "no_plan") ++f.no_plan;
    }
    if (it.actions.empty() || it.actions[0].outcome.status != OutcomeStatus::kOk) continue;
    ++f.actions;
    ++f.grasps;
    if (it.judgement.value("grasp_success", false)) ++f.grasp_successes;
    if (it.decision.kind == "single") ++f.single_actions;
    const Timings& tm = it.timings;
    const double ms = tm.capture_ms + tm.parse_ms + tm.decide_ms + tm.act_ms;
    f.iteration_ms.push_back(ms);
    if (it.decision.kind == "dual") f.dual_iteration_ms.push_back(ms);
  }
  // The referee: initial (first iteration) and final (last iteration) state, NaN when absent.
  f.initial_coverage = f.final_coverage = kNaN;
  f.initial_layered_fraction = f.final_layered_fraction = kNaN;
  f.initial_max_wrinkle_height = f.final_max_wrinkle_height = kNaN;
  f.initial_wrinkled_fraction = f.final_wrinkled_fraction = kNaN;
  f.initial_global_percent = f.final_global_percent = kNaN;
  if (t.iterations.empty()) return f;
  f.last_iter = t.iterations.back().iter;
  const std::optional<RefereeFigures>& first = t.iterations.front().referee;
  const std::optional<RefereeFigures>& last = t.iterations.back().referee;
  if (first) {
    f.initial_coverage = first->coverage;
    f.initial_layered_fraction = first->layered_fraction;
    f.initial_max_wrinkle_height = first->max_wrinkle_height;
    f.initial_wrinkled_fraction = first->wrinkled_fraction;
    f.initial_global_percent = first->global_percent;
  }
  if (last) {
    f.final_coverage = last->coverage;
    f.final_layered_fraction = last->layered_fraction;
    f.final_max_wrinkle_height = last->max_wrinkle_height;
    f.final_wrinkled_fraction = last->wrinkled_fraction;
    f.final_global_percent = last->global_percent;
    f.final_max_layers = last->max_layers;
  }
  f.has_referee = first.has_value() && last.has_value();
  f.flattened_by_referee = f.has_referee && f.status == "ok" && criterion.Holds(*last);
  for (const IterationRecord& it : t.iterations) {
    if (!it.referee) continue;
    f.referee_rni = it.iter;  // censoring time unless the criterion holds here
    if (criterion.Holds(*it.referee)) {
      f.referee_event = true;
      break;
    }
  }
  return f;
}

namespace {

using Trials = std::vector<const DualArmTrialFigures*>;
using States = std::map<int, Trials>;  // config_index -> the trials (repeats) of that state
using Field = double DualArmTrialFigures::*;

// Some state has more than one trial (repeats): its trials are not independent, so the state
// is the unit of every interval and test.
bool Repeated(const States& states) {
  for (const auto& [index, ts] : states)
    if (ts.size() > 1) return true;
  return false;
}

nlohmann::json SummaryJson(const stats::Summary& s) {
  return {{"n", s.n},           {"mean", Num(s.mean)},       {"sd", Num(s.sd)},
          {"median", Num(s.median)}, {"ci_low", Num(s.ci_low)}, {"ci_high", Num(s.ci_high)},
          {"level", s.ci_level}};
}

// A rate (policy rule when !referee, else referee over the trials with referee figures) with
// its 95 % interval. Without repeats: Wilson over the trials. With repeats the state is the unit:
// each state's rate is the fraction of its repeats; when every state's repeats agree the state
// outcomes are binary and the interval is Wilson over the states, otherwise Student t over the
// state rates (clipped to [0, 1]).
nlohmann::json RateJson(const States& states, bool referee) {
  int n = 0, k = 0, state_k = 0;
  bool repeated = false, binary = true;
  std::vector<double> state_rates;
  for (const auto& [index, ts] : states) {
    int sn = 0, sk = 0;
    for (const auto* t : ts) {
      if (referee && !t->has_referee) continue;
      ++sn;
      if (referee ? t->flattened_by_referee : t->flattened) ++sk;
    }
    if (sn == 0) continue;
    n += sn;
    k += sk;
    repeated = repeated || sn > 1;
    if (sk != 0 && sk != sn) binary = false;
    if (sk == sn) ++state_k;
    state_rates.push_back(static_cast<double>(sk) / sn);
  }
  const int ns = static_cast<int>(state_rates.size());
  nlohmann::json j = {{"successes", k}, {"n", n}, {"n_states", ns}, {"level", kLevel},
                      {"unit", repeated ? "state" : "trial"}, {"effective_n", repeated ? ns : n}};
  double rate = kNaN, low = kNaN, high = kNaN;
  std::string method = "none";
  if (n > 0 && !repeated) {
    const stats::ProportionInterval w = stats::WilsonInterval(k, n, kLevel);
    rate = w.rate, low = w.low, high = w.high, method = "wilson_trials";
  } else if (n > 0 && binary) {
    const stats::ProportionInterval w = stats::WilsonInterval(state_k, ns, kLevel);
    rate = w.rate, low = w.low, high = w.high, method = "wilson_states";
    j["state_successes"] = state_k;
  } else if (n > 0) {
    const stats::Summary s = stats::Summarize(state_rates, kLevel);
    rate = s.mean, method = "t_state_means";
    low = std::isfinite(s.ci_low) ? std::max(0.0, s.ci_low) : kNaN;
    high = std::isfinite(s.ci_high) ? std::min(1.0, s.ci_high) : kNaN;
  }
  j["rate"] = Num(rate);
  j["ci_low"] = Num(low);
  j["ci_high"] = Num(high);
  j["method"] = method;
  return j;
}

// Mean of a figure with its t interval over the state means (a state's mean over its repeats;
// without repeats the trials' values). NaN values are left out.
nlohmann::json MeanJson(const States& states, Field field, double scale = 1.0) {
  std::vector<double> means;
  int n_trials = 0;
  bool repeated = false;
  for (const auto& [index, ts] : states) {
    std::vector<double> v;
    for (const auto* t : ts)
      if (std::isfinite(t->*field)) v.push_back(scale * (t->*field));
    if (v.empty()) continue;
    n_trials += static_cast<int>(v.size());
    repeated = repeated || v.size() > 1;
    means.push_back(stats::Mean(v));
  }
  nlohmann::json j = SummaryJson(stats::Summarize(means, kLevel));
  j["n_trials"] = n_trials;
  j["unit"] = repeated ? "state" : "trial";
  return j;
}

// The time-to-event observation of a trial: policy rule (event = halted by it, at last_iter)
// or referee (event = first state meeting the criterion); nullopt without referee figures.
std::optional<stats::SurvivalObservation> ObservationOf(const DualArmTrialFigures& t,
                                                        bool referee) {
  if (!referee) return stats::SurvivalObservation{static_cast<double>(t.last_iter), t.flattened};
  if (t.referee_rni < 0) return std::nullopt;
  return stats::SurvivalObservation{static_cast<double>(t.referee_rni), t.referee_event};
}

std::vector<stats::SurvivalObservation> ObservationsOf(const Trials& ts, bool referee) {
  std::vector<stats::SurvivalObservation> o;
  for (const auto* t : ts)
    if (const auto x = ObservationOf(*t, referee)) o.push_back(*x);
  return o;
}

// The horizon of the restricted means: the trials' action cap (the largest, should they
// differ); the last observed iteration when no record has a cap.
double Horizon(const States& states) {
  int cap = 0, last = 1;
  for (const auto& [index, ts] : states)
    for (const auto* t : ts) {
      cap = std::max(cap, t->max_iterations);
      last = std::max(last, t->last_iter);
    }
  return cap > 0 ? cap : last;
}

// RNI as time to event. Without repeats: Kaplan-Meier median with its Brookmeyer-Crowley
// interval and the restricted mean to tau with its interval. With repeats the pooled median is
// given without interval (the repeats are not independent), and the restricted mean is the
// mean over states of each state's own restricted mean (Kaplan-Meier over its repeats) with a t
// interval over the states.
nlohmann::json TimeToEventJson(const States& states, bool referee, double tau) {
  std::vector<stats::SurvivalObservation> all;
  std::vector<std::vector<stats::SurvivalObservation>> per_state;
  std::map<std::string, int> censored_by;
  std::vector<double> event_times;
  bool repeated = false;
  for (const auto& [index, ts] : states) {
    std::vector<stats::SurvivalObservation> o;
    for (const auto* t : ts) {
      const auto x = ObservationOf(*t, referee);
      if (!x) continue;
      o.push_back(*x);
      if (x->event) event_times.push_back(x->time);
      else ++censored_by[t->status == "ok" ? t->halt : "failed"];
    }
    if (o.empty()) continue;
    repeated = repeated || o.size() > 1;
    all.insert(all.end(), o.begin(), o.end());
    per_state.push_back(std::move(o));
  }
  const stats::KaplanMeierCurve km = stats::KaplanMeier(all, kLevel);
  const stats::SurvivalQuantile med = stats::KaplanMeierMedian(km);
  nlohmann::json j = {{"n", km.n},
                      {"events", km.n_events},
                      {"censored", km.n - km.n_events},
                      {"censored_by", censored_by},
                      {"n_states", per_state.size()},
                      {"unit", repeated ? "state" : "trial"},
                      {"tau", tau},
                      {"level", kLevel},
                      {"median", Num(med.time)},
                      {"median_reached", std::isfinite(med.time)},
                      {"median_ci_low", repeated ? nlohmann::json() : Num(med.ci_low)},
                      {"median_ci_high", repeated ? nlohmann::json() : Num(med.ci_high)},
                      {"event_times_mean", Num(stats::Mean(event_times))},
                      {"event_times_n", event_times.size()}};
  if (km.n == 0) {
    j["rmst"] = j["rmst_ci_low"] = j["rmst_ci_high"] = nullptr;
    j["extrapolated"] = false;
    return j;
  }
  if (!repeated) {
    const stats::RestrictedMean r = stats::RestrictedMeanSurvival(km, tau, kLevel);
    j["rmst"] = Num(r.rmst);
    j["rmst_std_err"] = Num(r.std_err);
    j["rmst_ci_low"] = Num(r.ci_low);
    j["rmst_ci_high"] = Num(r.ci_high);
    j["rmst_n"] = km.n;
    j["extrapolated"] = r.extrapolated;
  } else {
    std::vector<double> rs;
    int extrapolated = 0;
    for (const auto& o : per_state) {
      const stats::RestrictedMean r =
          stats::RestrictedMeanSurvival(stats::KaplanMeier(o, kLevel), tau, kLevel);
      rs.push_back(r.rmst);
      if (r.extrapolated) ++extrapolated;
    }
    const stats::Summary s = stats::Summarize(rs, kLevel);  // t over the states, within [0, tau]
    j["rmst"] = Num(s.mean);
    j["rmst_ci_low"] = Num(std::isfinite(s.ci_low) ? std::max(0.0, s.ci_low) : kNaN);
    j["rmst_ci_high"] = Num(std::isfinite(s.ci_high) ? std::min(tau, s.ci_high) : kNaN);
    j["rmst_n"] = s.n;
    j["state_rmst"] = rs;
    j["extrapolated_states"] = extrapolated;
    j["extrapolated"] = extrapolated > 0;
  }
  return j;
}

// Spread of the repeats of a state: pooled within-state SD (sqrt of the df-weighted mean of the
// states' variances) against the SD of the state means. `value` nullopt = not measured (NaN,
// or censored for an RNI); with `drop_state_if_missing` a state with such a repeat is left out.
nlohmann::json SpreadJson(const States& states,
                          const std::function<std::optional<double>(const DualArmTrialFigures&)>& value,
                          bool drop_state_if_missing) {
  double ss = 0;
  int df = 0, left_out = 0, n_trials = 0;
  std::vector<double> means;
  for (const auto& [index, ts] : states) {
    std::vector<double> v;
    int missing = 0;
    for (const auto* t : ts) {
      if (const auto x = value(*t)) v.push_back(*x);
      else ++missing;
    }
    if (v.empty() || (drop_state_if_missing && missing > 0)) {
      if (!ts.empty()) ++left_out;
      continue;
    }
    n_trials += static_cast<int>(v.size());
    means.push_back(stats::Mean(v));
    if (v.size() >= 2) {
      const double sd = stats::SampleSd(v);
      ss += (v.size() - 1.0) * sd * sd;
      df += static_cast<int>(v.size()) - 1;
    }
  }
  return {{"within_state_sd", Num(df > 0 ? std::sqrt(ss / df) : kNaN)},
          {"within_df", df},
          {"between_state_sd", Num(stats::SampleSd(means))},
          {"n_states", means.size()},
          {"n_trials", n_trials},
          {"states_left_out", left_out}};
}

std::optional<double> Finite(double x) {
  return std::isfinite(x) ? std::optional<double>(x) : std::nullopt;
}

nlohmann::json McNemarJson(const stats::McNemarResult& m) {
  return {{"test", "mcnemar_exact"}, {"n_pairs", m.n_pairs},   {"both", m.both},
          {"a_only", m.a_only},      {"b_only", m.b_only},     {"neither", m.neither},
          {"p_value", Num(m.p_value)}, {"describe", m.Describe()}};
}

nlohmann::json WilcoxonJson(const stats::WilcoxonResult& w) {
  return {{"test", "wilcoxon_signed_rank"}, {"n_pairs", w.n_pairs}, {"n_zeros", w.n_zeros},
          {"n", w.n},        {"w_plus", w.w_plus}, {"w_minus", w.w_minus},
          {"exact", w.exact}, {"z", w.z},          {"p_value", Num(w.p_value)},
          {"describe", w.Describe()}};
}

nlohmann::json LogRankJson(const stats::LogRankResult& r) {
  return {{"test", "log_rank"},
          {"n", {r.n[0], r.n[1]}},
          {"observed", {r.observed[0], r.observed[1]}},
          {"expected", {r.expected[0], r.expected[1]}},
          {"chi2", Num(r.chi2)},
          {"p_value", Num(r.p_value)},
          {"describe", r.Describe()}};
}

// Paired comparison of two policies (a = dual, b = single) on the states both ran.
nlohmann::json CompareJson(const States& a, const States& b) {
  std::vector<int> paired;
  for (const auto& [index, ts] : a)
    if (b.count(index)) paired.push_back(index);
  nlohmann::json j = {{"a", "dual"}, {"b", "single"}, {"pairs", paired.size()}};
  // flattened by the referee / by the policy rule: McNemar when each state has one trial per
  // policy, otherwise Wilcoxon on the paired state rates
  for (const bool referee : {true, false}) {
    std::vector<bool> xa, xb;
    std::vector<double> ra, rb;
    bool one_each = true;
    for (int index : paired) {
      int ka = 0, na = 0, kb = 0, nb = 0;
      for (const auto* t : a.at(index))
        if (!referee || t->has_referee) ++na, ka += referee ? t->flattened_by_referee : t->flattened;
      for (const auto* t : b.at(index))
        if (!referee || t->has_referee) ++nb, kb += referee ? t->flattened_by_referee : t->flattened;
      if (na == 0 || nb == 0) continue;
      one_each = one_each && na == 1 && nb == 1;
      xa.push_back(ka == na);
      xb.push_back(kb == nb);
      ra.push_back(static_cast<double>(ka) / na);
      rb.push_back(static_cast<double>(kb) / nb);
    }
    nlohmann::json t;
    if (ra.empty()) t = {{"test", "none"}, {"n_pairs", 0}};
    else if (one_each) t = McNemarJson(stats::McNemarExact(xa, xb));
    else t = WilcoxonJson(stats::WilcoxonSignedRank(ra, rb));
    j[referee ? "flattened_referee" : "flattened_policy_rule"] = t;
  }
  // final referee figures: Wilcoxon on the paired state means (a - b)
  for (const auto& [name, field] :
       std::vector<std::pair<std::string, Field>>{
           {"final_coverage", &DualArmTrialFigures::final_coverage},
           {"final_max_wrinkle_height", &DualArmTrialFigures::final_max_wrinkle_height}}) {
    std::vector<double> ma, mb;
    for (int index : paired) {
      std::vector<double> va, vb;
      for (const auto* t : a.at(index))
        if (std::isfinite(t->*field)) va.push_back(t->*field);
      for (const auto* t : b.at(index))
        if (std::isfinite(t->*field)) vb.push_back(t->*field);
      if (va.empty() || vb.empty()) continue;
      ma.push_back(stats::Mean(va));
      mb.push_back(stats::Mean(vb));
    }
    nlohmann::json w = WilcoxonJson(stats::WilcoxonSignedRank(ma, mb));
    w["mean_a"] = Num(stats::Mean(ma));
    w["mean_b"] = Num(stats::Mean(mb));
    j[name] = w;
  }
  // RNI: two-sample log-rank on the paired states' trials; with repeats not computed (the
  // repeats are not independent observations)
  States pa, pb;
  for (int index : paired) pa[index] = a.at(index), pb[index] = b.at(index);
  for (const bool referee : {false, true}) {
    const char* key = referee ? "rni_referee" : "rni_policy_rule";
    if (Repeated(pa) || Repeated(pb)) {
      j[key] = {{"test", "none"}, {"why", "repeats of a state are not independent"}};
      continue;
    }
    std::vector<stats::SurvivalObservation> oa, ob;
    for (int index : paired) {
      const auto x = ObservationsOf(pa[index], referee), y = ObservationsOf(pb[index], referee);
      oa.insert(oa.end(), x.begin(), x.end());
      ob.insert(ob.end(), y.begin(), y.end());
    }
    j[key] = oa.empty() || ob.empty() ? nlohmann::json{{"test", "none"}, {"n", {oa.size(), ob.size()}}}
                                      : LogRankJson(stats::LogRankTest(oa, ob));
  }
  return j;
}

nlohmann::json TrialJson(const DualArmTrialFigures& t) {
  return {{"trial_id", t.trial_id},
          {"repeat", t.repeat},
          {"halt", t.halt},
          {"status", t.status},
          {"flattened_policy_rule", t.flattened},
          {"flattened_referee", t.flattened_by_referee},
          {"has_referee", t.has_referee},
          {"actions", t.actions},
          {"last_iter", t.last_iter},
          {"max_iterations", t.max_iterations},
          {"referee_rni", t.referee_rni >= 0 ? nlohmann::json(t.referee_rni) : nlohmann::json()},
          {"referee_event", t.referee_event},
          {"dual_actions", t.actions - t.single_actions},
          {"decisions", t.decisions},
          {"dual_planned", t.dual_planned},
          {"grasps", t.grasps},
          {"grasp_successes", t.grasp_successes},
          {"final_global_flatness", Num(t.final_global_flatness)},
          {"initial_coverage", Num(t.initial_coverage)},
          {"final_coverage", Num(t.final_coverage)},
          {"initial_layered_fraction", Num(t.initial_layered_fraction)},
          {"final_layered_fraction", Num(t.final_layered_fraction)},
          {"initial_max_wrinkle_height", Num(t.initial_max_wrinkle_height)},
          {"final_max_wrinkle_height", Num(t.final_max_wrinkle_height)},
          {"initial_wrinkled_fraction", Num(t.initial_wrinkled_fraction)},
          {"final_wrinkled_fraction", Num(t.final_wrinkled_fraction)},
          {"initial_global_percent", Num(t.initial_global_percent)},
          {"final_global_percent", Num(t.final_global_percent)},
          {"final_max_layers", t.final_max_layers},
          {"wall_time_s", t.wall_time_s}};
}

}  // namespace

nlohmann::json DualArmSummary(const std::vector<DualArmTrialFigures>& trials,
                              const nlohmann::json& run, const RefereeFlatCriterion& criterion) {
  nlohmann::json s;
  std::string suite = run.value("suite", "");
  if (suite.empty() && !trials.empty()) suite = trials.front().group == "benchmark8"
                                                    ? "benchmark8"
                                                    : (trials.front().group == "towel"
                                                           ? "towels"
                                                           : "garments");
  s["suite"] = suite;
  s["definitions"] = {
      {"flattened_policy_rule",
       "the trial is ok and the policy halted on its own rule (thesis 4.6.2: every perceived "
       "flattening distance < 0.5 cm; halt flat or no_wrinkle)"},
      {"flattened_referee",
       {{"rule", "the trial is ok and its last iteration's referee figures (ground truth) have "
                 "coverage >= min_coverage and max_wrinkle_height < max_wrinkle_height_m"},
        {"min_coverage", criterion.min_coverage},
        {"max_wrinkle_height_m", criterion.max_wrinkle_height}}},
      {"rni_policy_rule", "iter of the last iteration when flattened by the policy rule; "
                          "otherwise censored there"},
      {"rni_referee", "iter of the first iteration whose referee figures meet the referee rule; "
                      "otherwise censored at the last iteration with referee figures"},
      {"unit", "the state: repeats of a state are summarised per state first and every "
               "interval and test is over states (effective_n)"},
      {"level", kLevel}};
  // groups: (group, policy) -> states -> trials
  std::map<std::pair<std::string, std::string>, States> by;
  for (const auto& t : trials) by[{t.group, t.policy}][t.config_index].push_back(&t);
  nlohmann::json groups = nlohmann::json::array();
  nlohmann::json folded = nlohmann::json::array();
  std::vector<double> all_ms, dual_ms;
  for (const auto& t : trials) {
    all_ms.insert(all_ms.end(), t.iteration_ms.begin(), t.iteration_ms.end());
    dual_ms.insert(dual_ms.end(), t.dual_iteration_ms.begin(), t.dual_iteration_ms.end());
  }
  for (const auto& [key, states] : by) {
    const double tau = Horizon(states);
    nlohmann::json g = {{"group", key.first}, {"policy", key.second}};
    nlohmann::json st = nlohmann::json::array();
    std::vector<double> rni_flat, rni_lower;
    int decisions = 0, planned = 0, grasps = 0, gok = 0, censored = 0, failed = 0, n = 0;
    int with_referee = 0, both = 0, policy_only = 0, referee_only = 0, neither = 0;
    size_t min_rep = states.empty() ? 0 : states.begin()->second.size(), max_rep = 0;
    for (const auto& [index, ts] : states) {
      min_rep = std::min(min_rep, ts.size());
      max_rep = std::max(max_rep, ts.size());
      nlohmann::json e = {{"index", index}, {"config", ts.front()->config},
                          {"angle_deg", ts.front()->angle_deg}};
      std::vector<double> r_flat, r_lower, cov, wh;
      int sd = 0, sp = 0, sg = 0, sgo = 0, sc = 0, dual_actions = 0, sref = 0, sref_flat = 0;
      nlohmann::json tj = nlohmann::json::array();
      for (const auto* t : ts) {
        ++n;
        if (t->status != "ok") ++failed;
        sd += t->decisions;
        sp += t->dual_planned;
        sg += t->grasps;
        sgo += t->grasp_successes;
        dual_actions += t->actions - t->single_actions;
        if (t->flattened) r_flat.push_back(t->actions);
        else ++sc;
        if (t->status == "ok") r_lower.push_back(t->actions);
        if (t->has_referee) {
          ++sref;
          ++with_referee;
          if (t->flattened_by_referee) ++sref_flat;
          if (t->flattened && t->flattened_by_referee) ++both;
          else if (t->flattened) ++policy_only;
          else if (t->flattened_by_referee) ++referee_only;
          else ++neither;
        }
        if (std::isfinite(t->final_coverage)) cov.push_back(t->final_coverage);
        if (std::isfinite(t->final_max_wrinkle_height)) wh.push_back(t->final_max_wrinkle_height);
        tj.push_back(TrialJson(*t));
        if (t->flattened && t->has_referee && !t->flattened_by_referee) {
          nlohmann::json fj = TrialJson(*t);
          fj["group"] = t->group;
          fj["policy"] = t->policy;
          fj["config"] = t->config;
          std::vector<std::string> why;
          if (!(t->final_coverage >= criterion.min_coverage)) why.push_back("coverage");
          if (!(t->final_max_wrinkle_height < criterion.max_wrinkle_height))
            why.push_back("wrinkle_height");
          if (t->status != "ok") why.push_back("failed");
          fj["why_not_flat"] = why;
          folded.push_back(fj);
        }
      }
      e["trials"] = tj;
      e["rni_mean"] = Num(stats::Mean(r_flat));
      e["rni_values"] = r_flat;
      e["censored"] = sc;
      e["flattened_policy_rule"] = static_cast<int>(ts.size()) - sc;
      e["referee_trials"] = sref;
      e["flattened_referee"] = sref_flat;
      e["dual_actions"] = dual_actions;
      e["decisions"] = sd;
      e["dual_planned"] = sp;
      e["grasps"] = sg;
      e["grasp_successes"] = sgo;
      e["dual_success_rate"] = Num(Rate(sp, sd));
      e["grasp_success_rate"] = Num(Rate(sgo, sg));
      e["final_coverage_mean"] = Num(stats::Mean(cov));
      e["final_coverage_sd"] = Num(stats::SampleSd(cov));
      e["final_max_wrinkle_height_mean"] = Num(stats::Mean(wh));
      e["final_max_wrinkle_height_sd"] = Num(stats::SampleSd(wh));
      e["referee_values"] = cov.size();
      for (const bool referee : {false, true}) {
        const auto o = ObservationsOf(ts, referee);
        const stats::RestrictedMean r =
            stats::RestrictedMeanSurvival(stats::KaplanMeier(o, kLevel), tau, kLevel);
        const char* k = referee ? "rni_referee_rmst" : "rni_policy_rule_rmst";
        e[k] = o.empty() ? nlohmann::json() : Num(r.rmst);
        e[std::string(k) + "_extrapolated"] = !o.empty() && r.extrapolated;
      }
      st.push_back(e);
      rni_flat.insert(rni_flat.end(), r_flat.begin(), r_flat.end());
      rni_lower.insert(rni_lower.end(), r_lower.begin(), r_lower.end());
      decisions += sd;
      planned += sp;
      grasps += sg;
      gok += sgo;
      censored += sc;
    }
    const bool repeated = Repeated(states);
    g["states"] = st;
    g["trials"] = n;
    g["n_states"] = states.size();
    g["repeats_per_state"] = {min_rep, max_rep};
    g["unit"] = repeated ? "state" : "trial";
    g["effective_n"] = repeated ? static_cast<int>(states.size()) : n;
    g["failed"] = failed;
    g["censored"] = censored;
    g["rni_mean"] = Num(stats::Mean(rni_flat));
    g["rni_sd"] = Num(stats::SampleSd(rni_flat));
    g["rni_n"] = rni_flat.size();
    g["rni_mean_incl_censored"] = Num(stats::Mean(rni_lower));
    g["dual_success_rate"] = key.second == "dual" ? Num(Rate(planned, decisions)) : nlohmann::json();
    g["grasp_success_rate"] = Num(Rate(gok, grasps));
    g["decisions"] = decisions;
    g["dual_planned"] = planned;
    g["grasps"] = grasps;
    g["grasp_successes"] = gok;
    g["referee_trials"] = with_referee;
    g["flattened_policy_rule"] = RateJson(states, false);
    g["flattened_referee"] = RateJson(states, true);
    g["agreement"] = {{"n", with_referee},       {"both", both},
                      {"policy_rule_only", policy_only}, {"referee_only", referee_only},
                      {"neither", neither}};
    g["rni_policy_rule"] = TimeToEventJson(states, false, tau);
    g["rni_referee"] = TimeToEventJson(states, true, tau);
    nlohmann::json initial, final_;
    initial["coverage"] = MeanJson(states, &DualArmTrialFigures::initial_coverage);
    initial["layered_fraction"] = MeanJson(states, &DualArmTrialFigures::initial_layered_fraction);
    initial["max_wrinkle_height"] =
        MeanJson(states, &DualArmTrialFigures::initial_max_wrinkle_height);
    initial["wrinkled_fraction"] = MeanJson(states, &DualArmTrialFigures::initial_wrinkled_fraction);
    initial["global_percent"] = MeanJson(states, &DualArmTrialFigures::initial_global_percent);
    final_["coverage"] = MeanJson(states, &DualArmTrialFigures::final_coverage);
    final_["layered_fraction"] = MeanJson(states, &DualArmTrialFigures::final_layered_fraction);
    final_["max_wrinkle_height"] = MeanJson(states, &DualArmTrialFigures::final_max_wrinkle_height);
    final_["wrinkled_fraction"] = MeanJson(states, &DualArmTrialFigures::final_wrinkled_fraction);
    final_["global_percent"] = MeanJson(states, &DualArmTrialFigures::final_global_percent);
    g["initial_referee"] = initial;
    g["final_referee"] = final_;
    if (repeated) {
      g["within_state_spread"] = {
          {"final_coverage",
           SpreadJson(states, [](const DualArmTrialFigures& t) { return Finite(t.final_coverage); },
                      false)},
          {"final_max_wrinkle_height",
           SpreadJson(states,
                      [](const DualArmTrialFigures& t) { return Finite(t.final_max_wrinkle_height); },
                      false)},
          {"rni_policy_rule",
           SpreadJson(states,
                      [](const DualArmTrialFigures& t) {
                        return t.flattened ? std::optional<double>(t.last_iter) : std::nullopt;
                      },
                      true)},
          {"rni_referee",
           SpreadJson(states,
                      [](const DualArmTrialFigures& t) {
                        return t.referee_event ? std::optional<double>(t.referee_rni)
                                               : std::nullopt;
                      },
                      true)}};
    }
    groups.push_back(g);
  }
  s["groups"] = groups;
  nlohmann::json comparisons = nlohmann::json::array();
  for (const auto& [key, states] : by) {
    if (key.second != "dual" || !by.count({key.first, "single"})) continue;
    nlohmann::json c = CompareJson(states, by.at({key.first, "single"}));
    c["group"] = key.first;
    comparisons.push_back(c);
  }
  s["comparisons"] = comparisons;
  s["policy_flat_referee_not"] = folded;
  s["timings"] = {{"iterations", all_ms.size()},
                  {"median_iteration_ms", Num(stats::Median(all_ms))},
                  {"dual_iterations", dual_ms.size()},
                  {"median_dual_iteration_ms", Num(stats::Median(dual_ms))}};
  s["thesis"] = {{"table_4_3", {{"rni", kThesis43Rni}, {"dual_success", kThesis43Dual},
                                {"grasp_success", kThesis43Grasp}, {"dual_success_avg", 85.0}}},
                 {"table_4_4", {{"dual_rni", kThesis44Dual}, {"dual_planned", kThesis44DualPlanned},
                                {"dual_mean", 4.7}, {"dual_sd", 0.95}, {"dual_success", 65.9},
                                {"single_rni", kThesis44Single}, {"single_mean", 8.6},
                                {"single_sd", 2.99}}},
                 {"table_4_5", {{"towel", kThesis45.at("towel")}, {"tshirt", kThesis45.at("tshirt")},
                                {"shorts", kThesis45.at("shorts")}, {"means", {4.7, 8.9, 6.3}},
                                {"sds", {0.95, 2.68, 4.05}}}}};
  return s;
}

namespace {

const nlohmann::json* FindGroup(const nlohmann::json& s, const std::string& group,
                                const std::string& policy) {
  for (const auto& g : s["groups"])
    if (g["group"] == group && g["policy"] == policy) return &g;
  return nullptr;
}

double D(const nlohmann::json& j) { return j.is_number() ? j.get<double>() : kNaN; }
int I(const nlohmann::json& j) { return j.is_number() ? j.get<int>() : 0; }
std::string S(int x) { return std::to_string(x); }
std::string Pct(double x) { return Fmt("%.0f", 100.0 * x); }

// A trial's policy-rule RNI cell: "2" (with dual-arm actions: "2(1)") when the rule halted it,
// "3 (c: no_plan)" when censored: the value is where it was censored, not an RNI.
std::string TrialCell(const nlohmann::json& t, bool with_dual) {
  std::string c = S(I(t["actions"]));
  if (with_dual) c += "(" + S(I(t["dual_actions"])) + ")";
  if (!t["flattened_policy_rule"].get<bool>()) c += " (c: " + t["halt"].get<std::string>() + ")";
  return c;
}

// A trial's referee RNI cell: "3", "5 (c)" when never flat by the referee, "-" without referee.
std::string RefereeRniCell(const nlohmann::json& t) {
  if (!t["referee_rni"].is_number()) return "-";
  return S(I(t["referee_rni"])) + (t["referee_event"].get<bool>() ? "" : " (c)");
}

// "2/2 = 100 % [34, 100]" (trials) or "100 % [68, 100] over 8 states (40/40 trials)".
std::string RateText(const nlohmann::json& r) {
  const int n = I(r["n"]), k = I(r["successes"]);
  if (n == 0) return "- (n = 0)";
  const std::string ci = " [" + Pct(D(r["ci_low"])) + ", " + Pct(D(r["ci_high"])) + "]";
  if (r["unit"] == "trial") return S(k) + "/" + S(n) + " = " + Pct(D(r["rate"])) + " %" + ci;
  return Pct(D(r["rate"])) + " %" + ci + " over n = " + S(I(r["n_states"])) + " states (" + S(k) +
         "/" + S(n) + " trials)";
}

std::string NText(const nlohmann::json& m) {
  if (m["unit"] == "state")
    return "n = " + S(I(m["n"])) + " states (" + S(I(m["n_trials"])) + " trials)";
  return "n = " + S(I(m["n"]));
}

// "0.988 [0.950, 1.026], n = 2" (mean, t interval over the states).
std::string MeanText(const nlohmann::json& m, const char* f) {
  const int n = I(m["n"]);
  if (n == 0) return "- (n = 0)";
  std::string c = Fmt(f, D(m["mean"]));
  if (n >= 2) c += " [" + Fmt(f, D(m["ci_low"])) + ", " + Fmt(f, D(m["ci_high"])) + "]";
  return c + ", " + NText(m) + (n < 2 ? ", no interval" : "");
}

std::string MedianText(const nlohmann::json& e) {
  if (I(e["n"]) == 0) return "-";
  if (!e["median_reached"].get<bool>()) return "NR (not reached)";
  std::string c = Fmt("%g", D(e["median"]));
  if (e["unit"] == "state") return c + " (no CI: repeats)";
  auto lim = [](const nlohmann::json& x) { return x.is_number() ? Fmt("%g", D(x)) : "NR"; };
  return c + " [" + lim(e["median_ci_low"]) + ", " + lim(e["median_ci_high"]) + "]";
}

std::string RmstText(const nlohmann::json& e) {
  if (I(e["n"]) == 0 || !e["rmst"].is_number()) return "-";
  std::string c = Fmt("%.2f", D(e["rmst"]));
  if (e["rmst_ci_low"].is_number())
    c += " [" + Fmt("%.2f", D(e["rmst_ci_low"])) + ", " + Fmt("%.2f", D(e["rmst_ci_high"])) + "]";
  if (e["unit"] == "state") c += ", n = " + S(I(e["rmst_n"])) + " states";
  if (e["extrapolated"].get<bool>()) c += " †";
  return c;
}

std::string CensoredText(const nlohmann::json& e) {
  std::string c = S(I(e["censored"]));
  std::string by;
  for (const auto& [halt, k] : e["censored_by"].items())
    by += (by.empty() ? "" : ", ") + halt + " " + S(k.get<int>());
  return by.empty() ? c : c + " (" + by + ")";
}

// The thesis's RNI (mean, SD, n) of a group, or "-".
std::string ThesisRni(const std::string& suite, const std::string& group,
                      const std::string& policy) {
  if (suite == "benchmark8") return "1 (SD 0), n = 40 (8 states x 5)";
  if (suite == "towels")
    return policy == "single" ? "8.6 (SD 2.99), n = 10" : "4.7 (SD 0.95), n = 10";
  if (group == "towel") return "4.7 (SD 0.95), n = 10";
  if (group == "tshirt") return "8.9 (SD 2.68), n = 10";
  if (group == "shorts") return "6.3 (SD 4.05), n = 10";
  return "-";
}

std::string TestText(const nlohmann::json& t) {
  if (!t.contains("test") || t["test"] == "none")
    return t.contains("why") ? "not computed: " + t["why"].get<std::string>() : "no pairs";
  std::string name = t["test"] == "mcnemar_exact"           ? "McNemar exact"
                     : t["test"] == "wilcoxon_signed_rank" ? "Wilcoxon signed-rank"
                                                           : "log-rank (two-sample)";
  if (t["test"] == "mcnemar_exact")
    return name + ": both " + S(I(t["both"])) + ", dual only " + S(I(t["a_only"])) +
           ", single only " + S(I(t["b_only"])) + ", neither " + S(I(t["neither"])) +
           " (n = " + S(I(t["n_pairs"])) + " pairs), p = " + Fmt("%.4g", D(t["p_value"]));
  if (t["test"] == "log_rank" && !t["p_value"].is_number())
    return name + ": not computable (n = " + S(I(t["n"][0])) + " + " + S(I(t["n"][1])) +
           ", events " + Fmt("%g", D(t["observed"][0])) + " + " + Fmt("%g", D(t["observed"][1])) +
           ")";
  return name + ": " + t["describe"].get<std::string>();
}

}  // namespace

std::string DualArmTablesMarkdown(const nlohmann::json& s, const nlohmann::json& run) {
  std::ostringstream md;
  const std::string suite = s.value("suite", "");
  const auto& defs = s["definitions"]["flattened_referee"];
  const double min_cov = D(defs["min_coverage"]), max_h = D(defs["max_wrinkle_height_m"]);
  md << "# Dual-arm flattening: " << suite << "\n\n";
  md << "Produced by `clothbench report` from `trials.jsonl` alone (run.json for provenance). "
     << "Suite `" << suite << "`, git revision `" << run.value("git_revision", "unknown")
     << "`, run date " << run.value("date", "unknown") << ", machine: "
     << run.value("machine", "unknown") << ".\n";
  md << "Command: `" << run.value("command", "") << "`.\n";
  if (run.contains("options")) md << "Options: `" << run["options"].dump() << "`.\n";
  md << "\nSimulation: Bullet cloth on the table, the URDF dual-arm cell (kinematic arms, "
        "grippers holding the nodes between the fingers), the virtual depth camera; the "
        "thesis's numbers are from the real CloPeMa robot with its stereo head. Repeats of a "
        "state differ by a seeded rigid perturbation (rotation within +-3 deg, shift within "
        "+-1 cm; seed = state index x 1000 + repeat).\n\n"
     << "- **Flattened (policy rule)**: the policy halted on its own rule, thesis 4.6.2: every "
        "flattening distance (Eq. 4.7) of the wrinkles its perception detects is below 0.5 cm. "
        "It judges the cloth by what the camera sees, so a folded cloth with a smooth top counts "
        "as flat.\n"
     << "- **Flattened (referee)**: the final state's referee figures (simulator ground truth, no "
        "perception) have coverage (projected / flat area) >= "
     << Fmt("%g", min_cov) << " and max wrinkle height (top layer above its resting height) < "
     << Fmt("%g", 1000 * max_h) << " mm (the thesis's 0.5 cm scale on the true cloth).\n"
     << "- **RNI**: iterations (actions) until the policy rule halted the trial, or until the "
        "first state the referee calls flat. A trial that did not get there is censored at its "
        "last iteration: its value is marked `(c)` (with the halt that ended it) and is never "
        "averaged as if measured; the figures are Kaplan-Meier medians (NR = not reached) and "
        "restricted means to the action cap (the area under the Kaplan-Meier curve; † = the "
        "curve was held at its last value up to the cap, as every trial had ended before it).\n"
     << "- **n**: every figure gives its n. Intervals are 95 %: Wilson for rates, Student t for "
        "means, Brookmeyer-Crowley for medians, Greenwood for restricted means. The unit is the "
        "state: when a state was run more than once its repeats are summarised per state first "
        "and the interval is over the state means (effective n = number of distinct states).\n"
     << "- Dual-arm success: decisions where Alg. 7 found a planable pair / all decisions of "
        "dual-mode trials. Grasp success: executed actions where every arm used felt cloth "
        "after closing. Both are per decision or action (not independent), so they get counts, "
        "not intervals.\n\n";

  int referee_trials = 0;
  for (const auto& g : s["groups"]) referee_trials += I(g["referee_trials"]);
  if (referee_trials == 0)
    md << "**These records carry no referee figures** (schema 2, or a cell without ground "
          "truth): every referee column below is empty (n = 0) and only the policy rule "
          "judges the trials.\n\n";
  // --- outcomes by policy rule and by referee
  md << "## Flattened: policy rule vs referee\n\n"
        "| group | policy | trials | flattened, policy rule | flattened, referee | policy rule "
        "flat, referee not | final referee coverage | final max wrinkle height [mm] |\n"
        "|---|---|---|---|---|---|---|---|\n";
  for (const auto& g : s["groups"]) {
    const auto& a = g["agreement"];
    md << "| " << g["group"].get<std::string>() << " | " << g["policy"].get<std::string>()
       << " | " << I(g["trials"]) << " (" << I(g["n_states"]) << " states) | "
       << RateText(g["flattened_policy_rule"]) << " | " << RateText(g["flattened_referee"])
       << " | "
       << (I(a["n"]) > 0 ? S(I(a["policy_rule_only"])) + " of " +
                               S(I(a["both"]) + I(a["policy_rule_only"])) + " policy-rule flat"
                         : "- (n = 0)")
       << " | " << MeanText(g["final_referee"]["coverage"], "%.3f") << " | ";
    nlohmann::json h = g["final_referee"]["max_wrinkle_height"];
    for (const char* k : {"mean", "ci_low", "ci_high"})
      if (h[k].is_number()) h[k] = 1000.0 * h[k].get<double>();
    md << MeanText(h, "%.1f") << " |\n";
  }
  md << "\nRates: successes/n = rate [95 % interval]; with repeats the interval is over the "
        "states (Wilson when every state's repeats agree, else t over the state rates). Trials "
        "without referee figures (schema 2 records) are left out of the referee columns.\n\n";

  md << "## Referee figures, initial and final state (mean [95 % t interval], n)\n\n"
        "| group | policy | state | coverage | layered fraction | max wrinkle height [mm] | "
        "wrinkled fraction (> 5 mm) | global flatness, ideal render [%] |\n"
        "|---|---|---|---|---|---|---|---|\n";
  for (const auto& g : s["groups"])
    for (const char* which : {"initial_referee", "final_referee"}) {
      const auto& r = g[which];
      nlohmann::json h = r["max_wrinkle_height"];
      for (const char* k : {"mean", "ci_low", "ci_high"})
        if (h[k].is_number()) h[k] = 1000.0 * h[k].get<double>();
      md << "| " << g["group"].get<std::string>() << " | " << g["policy"].get<std::string>()
         << " | " << (std::string(which) == "initial_referee" ? "initial" : "final") << " | "
         << MeanText(r["coverage"], "%.3f") << " | " << MeanText(r["layered_fraction"], "%.3f")
         << " | " << MeanText(h, "%.1f") << " | " << MeanText(r["wrinkled_fraction"], "%.3f")
         << " | " << MeanText(r["global_percent"], "%.1f") << " |\n";
    }
  md << "\n";

  // --- RNI as time to event
  const double tau = s["groups"].empty() ? kNaN : D(s["groups"][0]["rni_policy_rule"]["tau"]);
  md << "## RNI as time to event\n\n"
        "| group | policy | until | n | reached | censored (c), by halt | Kaplan-Meier median "
        "[95 % CI] | restricted mean to "
     << Fmt("%g", tau)
     << " [95 % CI] | mean of those that reached it only (n) | thesis mean (SD), n |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& g : s["groups"])
    for (const char* which : {"rni_policy_rule", "rni_referee"}) {
      const auto& e = g[which];
      const bool policy = std::string(which) == "rni_policy_rule";
      md << "| " << g["group"].get<std::string>() << " | " << g["policy"].get<std::string>()
         << " | " << (policy ? "policy rule" : "referee flat") << " | " << I(e["n"]) << " | "
         << I(e["events"]) << " | " << CensoredText(e) << " | " << MedianText(e) << " | "
         << RmstText(e) << " | "
         << (I(e["event_times_n"]) > 0 ? Fmt("%.2f", D(e["event_times_mean"])) + " (n = " +
                                             S(I(e["event_times_n"])) + ")"
                                       : std::string("- (n = 0)"))
         << " | "
         << (policy ? ThesisRni(suite, g["group"], g["policy"]) : "- (no referee)") << " |\n";
    }
  md << "\nThe thesis's trials all ended flat by its rule (no censoring), so its means compare "
        "with our policy-rule rows. A halt such as no_plan ends a trial for good: censoring it "
        "presumes it would have gone on like the trials still running, so the Kaplan-Meier "
        "figures of the policy rule are optimistic where such halts are counted; the rates "
        "above show them. Curves: `rni_km_policy.svg`"
     << (referee_trials > 0 ? ", `rni_km_referee.svg`" : "") << ".\n\n";

  // --- paired comparison
  if (!s["comparisons"].empty()) {
    md << "## Dual vs single arm on the same states\n\n| group | figure | pairs | test and "
          "result (a = dual, b = single) |\n|---|---|---|---|\n";
    for (const auto& c : s["comparisons"]) {
      const std::string grp = c["group"];
      auto row = [&](const std::string& label, const nlohmann::json& t, const std::string& extra) {
        md << "| " << grp << " | " << label << " | " << I(c["pairs"]) << " | " << TestText(t)
           << extra << " |\n";
      };
      row("flattened, referee", c["flattened_referee"], "");
      row("flattened, policy rule", c["flattened_policy_rule"], "");
      row("final referee coverage", c["final_coverage"],
          "; means dual " + Fmt("%.3f", D(c["final_coverage"]["mean_a"])) + ", single " +
              Fmt("%.3f", D(c["final_coverage"]["mean_b"])));
      row("final max wrinkle height", c["final_max_wrinkle_height"],
          "; means dual " + Fmt("%.1f", 1000 * D(c["final_max_wrinkle_height"]["mean_a"])) +
              " mm, single " + Fmt("%.1f", 1000 * D(c["final_max_wrinkle_height"]["mean_b"])) +
              " mm");
      row("RNI, policy rule", c["rni_policy_rule"], " (ignores the pairing)");
      row("RNI, referee flat", c["rni_referee"], " (ignores the pairing)");
    }
    md << "\nMcNemar: only discordant states inform; p = 1 when there are none. Wilcoxon: "
          "differences dual - single of the state means, zeros dropped. Log-rank: censored "
          "trials at risk until their censoring.\n\n";
  }

  // --- the folded-cloth cases
  int policy_flat_with_referee = 0;
  for (const auto& g : s["groups"])
    policy_flat_with_referee += I(g["agreement"]["both"]) + I(g["agreement"]["policy_rule_only"]);
  md << "## Policy rule said flat, referee did not\n\n"
     << s["policy_flat_referee_not"].size() << " of the " << policy_flat_with_referee
     << " trials with referee figures that the policy rule called flat are not flat by the "
        "referee (coverage >= "
     << Fmt("%g", min_cov) << " and max wrinkle height < " << Fmt("%g", 1000 * max_h)
     << " mm).\n\n";
  if (!s["policy_flat_referee_not"].empty()) {
    md << "| trial | group | policy | RNI, policy rule | final coverage | layered fraction | "
          "max layers | max wrinkle height [mm] | wrinkled fraction | global flatness [%] | "
          "fails on |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& t : s["policy_flat_referee_not"]) {
      std::string why;
      for (const auto& w : t["why_not_flat"]) why += (why.empty() ? "" : ", ") + w.get<std::string>();
      md << "| " << t["trial_id"].get<std::string>() << " | " << t["group"].get<std::string>()
         << " | " << t["policy"].get<std::string>() << " | " << I(t["last_iter"]) << " | "
         << Fmt("%.3f", D(t["final_coverage"])) << " | "
         << Fmt("%.3f", D(t["final_layered_fraction"])) << " | " << I(t["final_max_layers"])
         << " | " << Fmt("%.1f", 1000 * D(t["final_max_wrinkle_height"])) << " | "
         << Fmt("%.3f", D(t["final_wrinkled_fraction"])) << " | "
         << Fmt("%.1f", D(t["final_global_percent"])) << " | " << why << " |\n";
    }
    md << "\n";
  }

  // --- repeats: per state first, effective n, spread
  for (const auto& g : s["groups"]) {
    if (g["unit"] != "state") continue;
    const auto& rp = g["repeats_per_state"];
    md << "## Repeats of a state: " << g["group"].get<std::string>() << ", "
       << g["policy"].get<std::string>() << "\n\n"
       << I(g["trials"]) << " trials of " << I(g["n_states"]) << " states ("
       << (I(rp[0]) == I(rp[1]) ? S(I(rp[0])) : S(I(rp[0])) + "-" + S(I(rp[1])))
       << " repeats each). The repeats of a state differ only by a rigid perturbation (+-3 deg, "
          "+-1 cm), so they are not independent trials: each state is summarised over its "
          "repeats first, and every interval and test above is over the "
       << I(g["n_states"]) << " state means (effective n = " << I(g["effective_n"])
       << " states, not " << I(g["trials"]) << " trials).\n\n"
       << "| state | angle [deg] | repeats | flat, policy rule | flat, referee | RNI per repeat, "
          "policy rule | RNI per repeat, referee | restricted mean RNI to "
       << Fmt("%g", tau)
       << ", policy rule | final coverage, mean (SD) | final max wrinkle height [mm], mean (SD) "
          "|\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& e : g["states"]) {
      std::string rp_policy, rp_ref;
      for (const auto& t : e["trials"]) {
        rp_policy += (rp_policy.empty() ? "" : "; ") + TrialCell(t, false);
        rp_ref += (rp_ref.empty() ? "" : "; ") + RefereeRniCell(t);
      }
      const int nt = static_cast<int>(e["trials"].size());
      md << "| " << e["config"].get<std::string>() << " | " << Fmt("%.1f", D(e["angle_deg"]))
         << " | " << nt << " | " << I(e["flattened_policy_rule"]) << "/" << nt << " | "
         << (I(e["referee_trials"]) > 0
                 ? S(I(e["flattened_referee"])) + "/" + S(I(e["referee_trials"]))
                 : "- (n = 0)")
         << " | " << rp_policy << " | " << rp_ref << " | "
         << Fmt("%.2f", D(e["rni_policy_rule_rmst"]))
         << (e["rni_policy_rule_rmst_extrapolated"].get<bool>() ? " †" : "")
         << (I(e["censored"]) > 0 ? " (" + S(I(e["censored"])) + " c)" : "") << " | "
         << Fmt("%.3f", D(e["final_coverage_mean"])) << " ("
         << Fmt("%.3f", D(e["final_coverage_sd"])) << "), n = " << I(e["referee_values"]) << " | "
         << Fmt("%.1f", 1000 * D(e["final_max_wrinkle_height_mean"])) << " ("
         << Fmt("%.1f", 1000 * D(e["final_max_wrinkle_height_sd"])) << "), n = "
         << I(e["referee_values"]) << " |\n";
    }
    md << "\nSpread of the repeats: pooled within-state SD (df = sum of repeats - 1 over the "
          "states) against the SD of the state means (n = states). RNI spreads use only states "
          "none of whose repeats is censored.\n\n| figure | within-state SD (df) | between-state "
          "SD (n states) | states left out |\n|---|---|---|---|\n";
    const auto& sp = g["within_state_spread"];
    const std::vector<std::tuple<std::string, std::string, double, const char*>> rows = {
        {"final_coverage", "final referee coverage", 1.0, "%.4f"},
        {"final_max_wrinkle_height", "final max wrinkle height [mm]", 1000.0, "%.2f"},
        {"rni_policy_rule", "RNI, policy rule", 1.0, "%.2f"},
        {"rni_referee", "RNI, referee flat", 1.0, "%.2f"}};
    for (const auto& [k, label, scale, f] : rows) {
      const auto& x = sp[k];
      md << "| " << label << " | " << Fmt(f, scale * D(x["within_state_sd"])) << " ("
         << I(x["within_df"]) << ") | " << Fmt(f, scale * D(x["between_state_sd"])) << " ("
         << I(x["n_states"]) << ") | " << I(x["states_left_out"]) << " |\n";
    }
    md << "\n";
  }

  // --- the thesis's tables with ours beside
  auto ref_cell = [](const nlohmann::json& t) -> std::string {
    if (!t["has_referee"].get<bool>()) return "no referee";
    return std::string(t["flattened_referee"].get<bool>() ? "flat" : "not flat") + ": " +
           Fmt("%.3f", D(t["final_coverage"])) + ", " +
           Fmt("%.1f", 1000 * D(t["final_max_wrinkle_height"])) + " mm";
  };
  auto mean_of_flat = [](const nlohmann::json& g) {
    return Fmt("%.2f", D(g["rni_mean"])) + " (n = " + S(I(g["rni_n"])) + " of " +
           S(I(g["trials"])) + ")";
  };
  if (suite == "benchmark8") {
    const nlohmann::json* g = FindGroup(s, "benchmark8", "dual");
    if (g) {
      md << "## Table 4.3: single-wrinkle benchmark (dual-arm policy)\n\n| |";
      for (const auto& e : (*g)["states"]) md << " " << e["config"].get<std::string>() << " |";
      md << " all states |\n|---|";
      for (size_t k = 0; k <= (*g)["states"].size(); ++k) md << "---|";
      md << "\n| wrinkle angle [deg] |";
      for (const auto& e : (*g)["states"]) md << " " << Fmt("%.1f", D(e["angle_deg"])) << " |";
      md << " |\n| RNI, ours (restricted mean to " << Fmt("%g", tau) << " over the repeats) |";
      for (const auto& e : (*g)["states"])
        md << " " << Fmt("%.2f", D(e["rni_policy_rule_rmst"]))
           << (e["rni_policy_rule_rmst_extrapolated"].get<bool>() ? " †" : "") << " (n = "
           << e["trials"].size()
           << (I(e["censored"]) > 0 ? ", " + S(I(e["censored"])) + " c" : "") << ") |";
      md << " " << RmstText((*g)["rni_policy_rule"]) << " |\n| RNI, thesis |";
      for (size_t k = 0; k < (*g)["states"].size(); ++k) md << " 1 |";
      md << " 1 (n = 40) |\n| flattened, policy rule, ours |";
      for (const auto& e : (*g)["states"])
        md << " " << I(e["flattened_policy_rule"]) << "/" << e["trials"].size() << " |";
      md << " " << RateText((*g)["flattened_policy_rule"]) << " |\n| flattened, referee, ours |";
      for (const auto& e : (*g)["states"])
        md << " "
           << (I(e["referee_trials"]) > 0
                   ? S(I(e["flattened_referee"])) + "/" + S(I(e["referee_trials"]))
                   : "-")
           << " |";
      md << " " << RateText((*g)["flattened_referee"]) << " |\n| dual-arm success, ours |";
      for (const auto& e : (*g)["states"])
        md << " " << Fmt("%.0f %%", D(e["dual_success_rate"])) << " (" << I(e["dual_planned"])
           << "/" << I(e["decisions"]) << ") |";
      md << " " << Fmt("%.1f %%", D((*g)["dual_success_rate"])) << " (" << I((*g)["dual_planned"])
         << "/" << I((*g)["decisions"]) << " decisions) |\n| dual-arm success, thesis |";
      for (size_t k = 0; k < (*g)["states"].size() && k < 8; ++k)
        md << " " << Fmt("%.0f %%", kThesis43Dual[k]) << " |";
      md << " 85 % |\n| grasp success, ours |";
      for (const auto& e : (*g)["states"])
        md << " " << Fmt("%.0f %%", D(e["grasp_success_rate"])) << " (" << I(e["grasp_successes"])
           << "/" << I(e["grasps"]) << ") |";
      md << " " << Fmt("%.1f %%", D((*g)["grasp_success_rate"])) << " ("
         << I((*g)["grasp_successes"]) << "/" << I((*g)["grasps"])
         << " actions) |\n| grasp success, thesis |";
      for (size_t k = 0; k < (*g)["states"].size(); ++k) md << " 100 % |";
      md << " 100 % |\n\n";
      md << "Per trial: actions(dual-arm actions); `(c: reason)` = censored there, not flattened "
            "by the policy rule; then the referee's verdict on the final state (coverage, max "
            "wrinkle height):\n\n";
      for (const auto& e : (*g)["states"]) {
        md << "- " << e["config"].get<std::string>() << ":";
        for (const auto& t : e["trials"]) md << " " << TrialCell(t, true) << " [" << ref_cell(t) << "];";
        md << "\n";
      }
      md << "\n";
    }
  } else if (suite == "towels") {
    md << "## Table 4.4 (simulated part): highly wrinkled towels\n\n| |";
    const nlohmann::json* gd = FindGroup(s, "towel", "dual");
    const nlohmann::json* gs = FindGroup(s, "towel", "single");
    const nlohmann::json* any = gd ? gd : gs;
    if (any) {
      for (const auto& e : (*any)["states"]) md << " " << e["config"].get<std::string>() << " |";
      md << " AVE | STD | dual-arm success |\n|---|";
      for (size_t k = 0; k < (*any)["states"].size() + 3; ++k) md << "---|";
      md << "\n";
      const size_t cols = (*any)["states"].size();
      // one cell per state: its trials' cells, comma-separated
      auto state_cells = [&](const nlohmann::json& g, const auto& cell_of) {
        for (const auto& e : g["states"]) {
          std::string cell;
          for (const auto& t : e["trials"]) cell += (cell.empty() ? "" : ", ") + cell_of(t);
          md << " " << cell << " |";
        }
      };
      auto row = [&](const nlohmann::json* g, const std::string& label, bool dual) {
        if (!g) return;
        md << "| " << label << " |";
        state_cells(*g, [&](const nlohmann::json& t) { return TrialCell(t, dual); });
        md << " " << mean_of_flat(*g) << " | " << Fmt("%.2f", D((*g)["rni_sd"])) << " | "
           << (dual ? Fmt("%.1f %%", D((*g)["dual_success_rate"])) + " (" +
                          S(I((*g)["dual_planned"])) + "/" + S(I((*g)["decisions"])) + ")"
                    : "-")
           << " |\n";
        md << "| " << label << ": referee, final state |";
        state_cells(*g, ref_cell);
        md << " flat " << RateText((*g)["flattened_referee"]) << " | | |\n";
        md << "| " << label << ": RNI to referee flat |";
        state_cells(*g, [](const nlohmann::json& t) { return RefereeRniCell(t); });
        md << " median " << MedianText((*g)["rni_referee"]) << " | | |\n";
      };
      // the thesis's ten experiments: one per column when there are as many columns, else
      // all in the first (the table keeps its shape)
      auto thesis_cells = [&](const std::vector<std::string>& v) {
        if (cols >= v.size()) {
          for (const auto& x : v) md << " " << x << " |";
          for (size_t k = v.size(); k < cols; ++k) md << " |";
          return;
        }
        std::string all;
        for (const auto& x : v) all += (all.empty() ? "" : " ") + x;
        md << " " << all << " |";
        for (size_t k = 1; k < cols; ++k) md << " |";
      };
      std::vector<std::string> td, ts;
      for (size_t k = 0; k < 10; ++k) {
        td.push_back(Fmt("%g", kThesis44Dual[k]) + "(" + Fmt("%g", kThesis44DualPlanned[k]) + ")");
        ts.push_back(Fmt("%g", kThesis44Single[k]));
      }
      row(gd, "Dual-arm, ours", true);
      md << "| Dual-arm (RH), thesis |";
      thesis_cells(td);
      md << " 4.7(3.1) (n = 10) | 0.95 | 65.9 % |\n";
      row(gs, "Single-arm, ours", false);
      md << "| Single-arm (RH), thesis |";
      thesis_cells(ts);
      md << " 8.6 (n = 10) | 2.99 | - |\n\n";
      md << "Our columns are our towels (" << cols
         << "); the thesis's ten experiments are listed in its order, not paired with ours. "
            "Values in parentheses: actions where dual-arm planning succeeded. AVE and STD of "
            "ours are over the trials the policy rule flattened only (n given; censored trials "
            "`(c)` are not in them); the censoring-aware figures are in \"RNI as time to "
            "event\". Referee cells: the final state's coverage and max wrinkle height. The "
            "thesis's Xtion rows (9.5 and 13.1) have no simulated counterpart here.\n\n";
    }
  } else {
    md << "## Table 4.5: different garments (dual-arm policy)\n\n| | exp1..exp10, policy-rule "
          "RNI | AVE (n) | STD | flattened, referee | thesis AVE | thesis STD |\n"
          "|---|---|---|---|---|---|---|\n";
    const std::vector<std::pair<std::string, std::pair<double, double>>> th = {
        {"towel", {4.7, 0.95}}, {"tshirt", {8.9, 2.68}}, {"shorts", {6.3, 4.05}}};
    for (const auto& [group, ms] : th) {
      const nlohmann::json* g = FindGroup(s, group, "dual");
      md << "| " << group << " |";
      if (g) {
        std::string cell;
        for (const auto& e : (*g)["states"])
          for (const auto& t : e["trials"]) cell += (cell.empty() ? "" : ", ") + TrialCell(t, false);
        md << " " << cell << " | " << mean_of_flat(*g) << " | " << Fmt("%.2f", D((*g)["rni_sd"]))
           << " | " << RateText((*g)["flattened_referee"]);
      } else {
        md << " (not run) | - | - | -";
      }
      md << " | " << ms.first << " (n = 10) | " << ms.second << " |\n";
    }
    md << "\nAVE and STD of ours are over the trials the policy rule flattened only (n given); "
          "censored trials `(c)` are not in them (see \"RNI as time to event\"). Thesis "
          "per-experiment RNIs: towel 4 5 6 5 4 5 4 5 3 6; t-shirt 5 7 12 11 7 8 12 9 12 6; "
          "shorts 11 10 5 14 4 3 4 3 2 7.\n\n";
  }
  const auto& tm = s["timings"];
  md << "## Timings\n\nMedian wall time of one iteration with an action (capture + parse + "
        "decide/plan + execute in simulation): "
     << Fmt("%.0f ms", D(tm["median_iteration_ms"])) << " over n = "
     << tm["iterations"].get<size_t>()
     << " iterations; of a dual-arm iteration: " << Fmt("%.0f ms", D(tm["median_dual_iteration_ms"]))
     << " over n = " << tm["dual_iterations"].get<size_t>() << ".\n";
  if (s.contains("warnings") && !s["warnings"].empty()) {
    md << "\n## Reader warnings\n\n";
    for (const auto& w : s["warnings"]) md << "- " << w.get<std::string>() << "\n";
  }
  return md.str();
}

std::string DualArmTrialsCsv(const std::vector<DualArmTrialFigures>& trials) {
  std::ostringstream c;
  c << "trial_id,config,config_index,group,policy,repeat,angle_deg,status,halt,"
       "flattened_policy_rule,actions,single_actions,decisions,dual_planned,no_plan,grasps,"
       "grasp_successes,final_global_flatness,wall_time_s,failure,last_iter,max_iterations,"
       "has_referee,flattened_referee,referee_rni,referee_event,initial_coverage,final_coverage,"
       "initial_layered_fraction,final_layered_fraction,initial_max_wrinkle_height,"
       "final_max_wrinkle_height,initial_wrinkled_fraction,final_wrinkled_fraction,"
       "initial_global_percent,final_global_percent,final_max_layers\n";
  auto x = [](double v) { return std::isfinite(v) ? Fmt("%.5g", v) : std::string(); };
  for (const auto& t : trials)
    c << CsvEscape(t.trial_id) << "," << t.config << "," << t.config_index << "," << t.group
      << "," << t.policy << "," << t.repeat << "," << t.angle_deg << "," << t.status << ","
      << t.halt << "," << (t.flattened ? 1 : 0) << "," << t.actions << "," << t.single_actions
      << "," << t.decisions << "," << t.dual_planned << "," << t.no_plan << "," << t.grasps << ","
      << t.grasp_successes << "," << Fmt("%.3f", t.final_global_flatness) << ","
      << Fmt("%.2f", t.wall_time_s) << "," << CsvEscape(t.failure) << "," << t.last_iter << ","
      << t.max_iterations << "," << (t.has_referee ? 1 : 0) << ","
      << (t.flattened_by_referee ? 1 : 0) << ","
      << (t.referee_rni >= 0 ? std::to_string(t.referee_rni) : std::string()) << ","
      << (t.referee_event ? 1 : 0) << "," << x(t.initial_coverage) << "," << x(t.final_coverage)
      << "," << x(t.initial_layered_fraction) << "," << x(t.final_layered_fraction) << ","
      << x(t.initial_max_wrinkle_height) << "," << x(t.final_max_wrinkle_height) << ","
      << x(t.initial_wrinkled_fraction) << "," << x(t.final_wrinkled_fraction) << ","
      << x(t.initial_global_percent) << "," << x(t.final_global_percent) << ","
      << (t.has_referee ? std::to_string(t.final_max_layers) : std::string()) << "\n";
  return c.str();
}

std::string DualArmIterationsCsv(const std::vector<EpisodeRecord>& trials) {
  std::ostringstream c;
  c << "trial_id,iter,wrinkle_count,max_flattening_distance,global_flatness,kind,halt,arms,"
       "offsets_deg,wrinkle_volume,wrinkle_distance,wrinkle_angle_deg,dual_planned,"
       "refusals,grasp_success,capture_ms,parse_ms,decide_ms,act_ms\n";
  for (const auto& t : trials) {
    for (const auto& it : t.iterations) {
      const nlohmann::json& d = it.decision.details;
      const nlohmann::json w = d.contains("wrinkle") ? d["wrinkle"] : nlohmann::json::object();
      std::string arms, offs;
      if (d.contains("arms"))
        for (const auto& a : d["arms"]) {
          if (!arms.empty()) arms.push_back(' ');
          arms.append(std::to_string(a.get<int>()));
        }
      if (d.contains("offsets_deg"))
        for (const auto& o : d["offsets_deg"]) {
          if (!offs.empty()) offs.push_back(' ');
          offs.append(Fmt("%.0f", o.get<double>()));
        }
      const bool last = &it == &t.iterations.back();
      std::string halt = policies::HaltName(it.decision.halt);
      if (halt.empty() && last) halt = policies::HaltName(t.halt);
      const PerceptionRecord p = it.perception.value_or(PerceptionRecord{});
      c << CsvEscape(t.trial_id) << "," << it.iter << "," << p.wrinkle_count << ","
        << Fmt("%.5f", p.max_flattening_distance) << "," << Fmt("%.3f", p.global_flatness) << ","
        << it.decision.kind << "," << halt << "," << arms << "," << offs << ","
        << Fmt("%.3g", Get(w, "volume")) << "," << Fmt("%.5f", Get(w, "flattening_distance"))
        << "," << Fmt("%.1f", Get(w, "angle_deg")) << "," << (d.value("dual_planned", false) ? 1 : 0)
        << "," << (d.contains("refusals") ? d["refusals"].size() : 0) << ","
        << (it.judgement.value("grasp_success", false) ? 1 : 0) << ","
        << Fmt("%.1f", it.timings.capture_ms) << "," << Fmt("%.1f", it.timings.parse_ms) << ","
        << Fmt("%.1f", it.timings.decide_ms) << "," << Fmt("%.1f", it.timings.act_ms) << "\n";
    }
  }
  return c.str();
}

std::string DualArmRniSvg(const nlohmann::json& s) {
  const std::string suite = s.value("suite", "");
  report::SvgDocument doc(720, 380);
  struct Row {
    std::string label, colour;
    std::vector<double> ours_mean;
    std::vector<std::vector<double>> ours_trials;
    std::vector<double> thesis;
  };
  std::vector<Row> rows;
  for (const auto& g : s["groups"]) {
    Row r;
    r.label = g["group"].get<std::string>() + " " + g["policy"].get<std::string>();
    r.colour = g["policy"] == "single" ? "#d62728" : (g["group"] == "tshirt" ? "#2ca02c"
                                                      : g["group"] == "shorts" ? "#9467bd"
                                                                               : "#1f77b4");
    for (const auto& e : g["states"]) {
      r.ours_mean.push_back(D(e["rni_mean"]));
      std::vector<double> v;
      for (const auto& t : e["trials"]) v.push_back(t["actions"].get<int>());
      r.ours_trials.push_back(v);
    }
    if (suite == "benchmark8") r.thesis = kThesis43Rni;
    else if (suite == "towels") r.thesis = g["policy"] == "single" ? kThesis44Single : kThesis44Dual;
    else if (kThesis45.count(g["group"])) r.thesis = kThesis45.at(g["group"]);
    rows.push_back(r);
  }
  size_t n = 1;
  double ymax = 2;
  for (const auto& r : rows) {
    n = std::max({n, r.ours_mean.size(), r.thesis.size()});
    for (const auto& v : r.ours_trials)
      for (double x : v) ymax = std::max(ymax, x);
    for (double x : r.thesis) ymax = std::max(ymax, x);
  }
  report::PlotFrame plot(&doc, 60, 40, 480, 290, 0.5, n + 0.5, 0, ymax + 1);
  plot.SetMinXTickStep(1);
  plot.DrawAxes("experiment", "RNI (actions)",
                "RNI per experiment: ours (filled: mean of flattened trials; dots: every trial) "
                "and thesis (open)");
  double ly = 60;
  for (const auto& r : rows) {
    std::vector<double> xs;
    for (size_t k = 0; k < r.ours_mean.size(); ++k) xs.push_back(k + 1.0);
    plot.Series(xs, r.ours_mean, {r.colour, 2.0, ""}, report::Marker::kCircle, 7, true);
    for (size_t k = 0; k < r.ours_trials.size(); ++k)
      for (double v : r.ours_trials[k])
        doc.Circle(plot.X(k + 1.0 + 0.12), plot.Y(v), 2.0, r.colour, {r.colour, 0.5, ""});
    std::vector<double> tx;
    for (size_t k = 0; k < r.thesis.size(); ++k) tx.push_back(k + 1.0);
    plot.Series(tx, r.thesis, {r.colour, 1.0, "5,3"}, report::Marker::kTriangle, 7, false);
    doc.Line(555, ly, 580, ly, {r.colour, 2.0, ""});
    doc.Text(585, ly + 4, r.label + " (ours)", 11);
    doc.Line(555, ly + 16, 580, ly + 16, {r.colour, 1.0, "5,3"});
    doc.Text(585, ly + 20, r.label + " (thesis)", 11);
    ly += 44;
  }
  return doc.str();
}

std::string DualArmKaplanMeierSvg(const std::vector<DualArmTrialFigures>& trials, bool referee) {
  std::map<std::pair<std::string, std::string>, Trials> by;
  int cap = 0;
  for (const auto& t : trials) {
    by[{t.group, t.policy}].push_back(&t);
    cap = std::max(cap, t.max_iterations);
  }
  std::vector<report::KaplanMeierGroup> groups;
  for (const auto& [key, ts] : by)
    groups.push_back({key.first + " " + key.second,
                      stats::KaplanMeier(ObservationsOf(ts, referee), kLevel)});
  report::KaplanMeierPlotOptions o;
  o.title = referee ? "Trials not yet flat by the referee (coverage and max wrinkle height)"
                    : "Trials not yet halted flat by the policy rule (0.5 cm)";
  o.x_label = "iteration (actions)";
  o.y_label = "fraction not yet flat";
  o.x_max = cap;
  o.ci_band = true;
  return report::KaplanMeierSvg(groups, o);
}

bool IsDualArmRun(const fs::path& run_dir) {
  const fs::path rj = run_dir / "run.json";
  if (fs::exists(rj)) {
    std::ifstream in(rj);
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_object() && j.value("kind", "") == "dual_arm") return true;
    if (j.is_object() && j.contains("suite")) {
      const std::string s = j.value("suite", "");
      return s == "benchmark8" || s == "towels" || s == "towels-tuning" || s == "garments";
    }
  }
  const fs::path tj = run_dir / "trials.jsonl";
  std::ifstream in(tj);
  std::string line;
  if (in && std::getline(in, line)) {
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_object()) {
      const std::string s = j.value("suite", "");
      return s == "benchmark8" || s == "towels" || s == "towels-tuning" || s == "garments";
    }
  }
  return false;
}

std::vector<fs::path> WriteDualArmReport(const fs::path& run_dir) {
  const EpisodesFile file = ReadEpisodesJsonl(run_dir / "trials.jsonl");
  const std::vector<EpisodeRecord>& records = file.trials;
  const std::vector<std::string>& warnings = file.warnings;
  if (records.empty()) throw Error((run_dir / "trials.jsonl").string() + ": no trial");
  nlohmann::json run = nlohmann::json::object();
  if (fs::exists(run_dir / "run.json")) {
    std::ifstream in(run_dir / "run.json");
    run = nlohmann::json::parse(in, nullptr, false);
    if (!run.is_object()) throw Error((run_dir / "run.json").string() + ": not a JSON object");
  }
  const RefereeFlatCriterion criterion;
  std::vector<DualArmTrialFigures> figures;
  for (const auto& r : records) figures.push_back(ComputeDualArmFigures(r, criterion));
  std::stable_sort(figures.begin(), figures.end(), [](const auto& a, const auto& b) {
    return std::tie(a.group, a.policy, a.config_index, a.repeat) <
           std::tie(b.group, b.policy, b.config_index, b.repeat);
  });
  nlohmann::json summary = DualArmSummary(figures, run, criterion);
  summary["warnings"] = warnings;
  std::vector<fs::path> files;
  auto write = [&](const std::string& name, const std::string& text) {
    const fs::path p = run_dir / name;
    std::ofstream out(p);
    out << text;
    if (!out) throw Error(p.string() + ": cannot write");
    files.push_back(p);
  };
  bool any_referee = false;
  for (const auto& f : figures) any_referee = any_referee || f.referee_rni >= 0;
  write("summary.json", summary.dump(2) + "\n");
  write("tables.md", DualArmTablesMarkdown(summary, run));
  write("trials.csv", DualArmTrialsCsv(figures));
  write("iterations.csv", DualArmIterationsCsv(records));
  write("rni.svg", DualArmRniSvg(summary));
  write("rni_km_policy.svg", DualArmKaplanMeierSvg(figures, false));
  if (any_referee) write("rni_km_referee.svg", DualArmKaplanMeierSvg(figures, true));
  const fs::path rsvg = report::FindOnPath("rsvg-convert");
  std::string why;
  if (!rsvg.empty()) {
    for (const char* name : {"rni", "rni_km_policy", "rni_km_referee"}) {
      const fs::path svg = run_dir / (std::string(name) + ".svg");
      const fs::path png = run_dir / (std::string(name) + ".png");
      if (fs::exists(svg) && report::RasteriseSvg(rsvg, svg, png, &why)) files.push_back(png);
    }
  }
  return files;
}

}  // namespace cb::bench
