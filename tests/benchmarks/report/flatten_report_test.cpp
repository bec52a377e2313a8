// Tests of the flattening report on hand-made records whose figures are worked out by hand in
// the comments: times to events with right-censoring (never imputed), Kaplan-Meier medians,
// restricted means, log-rank / Wilcoxon / McNemar comparisons, referee figures beside the
// methods' own, SD of differences, quality, and records without referee figures (schema 2).

#include "benchmarks/report/flatten_report.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>

#include "cell/error.h"

namespace cb::report {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::Not;

// The referee figures the hand-made records carry, derived from the own global flatness g of
// the same iteration (so that hand values follow): global_percent = g - 5, coverage =
// 0.5 + 0.005 g, layered_fraction = 0.3 - 0.003 g, max wrinkle height = 20 - 0.2 g [mm].
bench::RefereeFigures RefereeOf(double g) {
  bench::RefereeFigures f;
  f.projected_area = 0.1;
  f.coverage = 0.5 + 0.005 * g;
  f.layered_fraction = 0.3 - 0.003 * g;
  f.max_layers = 3;
  f.max_wrinkle_height = 0.020 - 0.0002 * g;
  f.wrinkled_fraction = 0.1;
  f.global_instability = 1.0;
  f.global_percent = g - 5.0;
  return f;
}

// Referee figures of iteration i (whose own global flatness is g); nullopt = none recorded.
using RefereeFn = std::function<std::optional<bench::RefereeFigures>(size_t i, double g)>;
const RefereeFn kDerivedReferee = [](size_t, double g) { return RefereeOf(g); };

// One trial as the flatten suite writes it (the one writer, docs/trials_format.md); flatness
// lists give iter 0, 1, ...
bench::EpisodeRecord TrialRecordOf(const std::string& config, int index,
                                   const std::string& method, const std::vector<double>& global,
                                   const std::vector<double>& local, const std::string& halt,
                                   int max_iterations = 5, const std::string& failure = "",
                                   const RefereeFn& referee = kDerivedReferee) {
  bench::EpisodeRecord t;
  t.suite = "flatten8";
  t.trial_id = config + "/" + method;
  t.config = config;
  t.config_index = index;
  t.seed = 1000 + index;
  t.method = method;
  t.policy = "single-arm-pull";
  t.cell = "sim";
  t.status = failure.empty() ? "ok" : "failed";
  t.failure = failure;
  t.halt = policies::HaltFromName(halt);
  t.max_iterations = max_iterations;
  t.trial = {{"flatness_target", 100.0}};
  t.wall_time_s = 12.5;
  for (size_t i = 0; i < global.size(); ++i) {
    const bool last = i + 1 == global.size();
    bench::IterationRecord it;
    it.iter = static_cast<int>(i);
    bench::PerceptionRecord p;
    p.global_flatness_raw = 3.0 - 0.02 * global[i];
    p.global_flatness = global[i];
    p.local_flatness_raw = 10.0 - 0.05 * local[i];
    p.local_flatness = local[i];
    p.coverage = 0.5 + 0.004 * global[i];
    p.wrinkle_count = last ? 0 : 3;
    p.camera_position = Eigen::Vector3d(0, 0, 1);
    it.perception = p;
    it.referee = referee(i, global[i]);
    it.timings.capture_ms = 4.0 + i;
    it.timings.parse_ms = 22.0;  // 20 ms without the 2 ms flatness stage
    it.timings.stages_ms = {{"fit", 8.0}, {"ridges", 5.0}, {"flatness", 2.0}};
    // as the loop: act = 0 where it halted without acting
    it.timings.decide_ms = last ? 0.0 : 0.5 + 0.1 * i;
    it.timings.act_ms = last ? 0.0 : 3000.0 + 100.0 * i;
    if (!last) {
      it.decision.kind = "pull";
      bench::ActionRecord a;
      a.kind = "pull";
      a.label = "pull";
      it.actions.push_back(a);
    } else {
      it.decision.halt = t.halt;
    }
    t.iterations.push_back(it);
  }
  return t;
}

std::string TrialLine(const std::string& config, int index, const std::string& method,
                      const std::vector<double>& global, const std::vector<double>& local,
                      const std::string& halt, int max_iterations = 5,
                      const std::string& failure = "",
                      const RefereeFn& referee = kDerivedReferee) {
  return bench::ToJson(TrialRecordOf(config, index, method, global, local, halt, max_iterations,
                                     failure, referee))
      .dump();
}

// The same trial as a schema-2 record (before the referee and the camera position existed).
std::string Schema2Line(const std::string& config, int index, const std::string& method,
                        const std::vector<double>& global, const std::vector<double>& local,
                        const std::string& halt, int max_iterations = 5) {
  json j = json::parse(TrialLine(config, index, method, global, local, halt, max_iterations));
  j["schema"] = 2;
  for (json& it : j["iterations"]) {
    it.erase("referee");
    it["perception"].erase("camera_position");
  }
  return j.dump();
}

// A trial of the report's own view, built by hand (no file): own global = own local = `own`,
// referee from RefereeOf (or none).
TrialRecord HandTrial(const std::string& config, int index, const std::string& method,
                      const std::vector<double>& own, int max_iterations, bool referee = true,
                      const std::string& status = "ok") {
  TrialRecord t;
  t.suite = "flatten8";
  t.trial_id = config + "/" + method;
  t.config = config;
  t.config_index = index;
  t.config_seed = static_cast<std::uint64_t>(index);
  t.method = method;
  t.status = status;
  t.halt = static_cast<int>(own.size()) - 1 == max_iterations ? "max_iterations" : "no_wrinkle";
  t.max_iterations = max_iterations;
  for (size_t i = 0; i < own.size(); ++i) {
    IterationRecord it;
    it.iter = static_cast<int>(i);
    it.global_flatness = it.local_flatness = own[i];
    it.coverage = 0.5;
    if (referee) it.referee = RefereeOf(own[i]);
    t.iterations.push_back(it);
  }
  return t;
}

// A fresh folder per test under the system temp dir.
fs::path TestDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::temp_directory_path() / "cb_report_test" /
                       (std::string(info->test_suite_name()) + "." + info->name());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void Write(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
}

std::string Read(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

// The line of `text` that starts with `prefix` ("" when none).
std::string LineStartingWith(const std::string& text, const std::string& prefix) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(prefix, 0) == 0) return line;
  }
  return "";
}

// The small hand-made run (max_iterations 5), own measure (referee = RefereeOf(own global)):
//   exp1/geometry   global 20 45 55 70        local 10 30 60 100      halt no_wrinkle
//     own_global 2 (55 >= 50 at iter 2, not 3: the first reach), own_local 2; referee global
//     15 40 50 65 -> referee_global 2; max wrinkle 16 11 9 6 mm -> referee_flat censored at 3;
//     differences 25 10 15: mean 16.667, squared deviations 69.444 + 44.444 + 2.778 =
//     116.667, / 2 -> SD 7.6376; best 70, 100; referee best 65, final 65 %, coverage 0.85,
//     layered 0.09, wrinkle 6 mm
//   exp1/clustering global 20 30 25 40 45 48  local 10 20 40 45 50 30  halt max_iterations
//     own_global censored at 5 (never 50; the old report counted it as 6), own_local 4;
//     referee global 15 25 20 35 40 43 -> censored at 5; differences 10 -5 15 5 3: SD
//     sqrt(227.2 / 4) = 7.5366; best 48, 50; referee final 43 %, 0.74, 0.156, 10.4 mm
//   exp2/geometry   global 30 50  local 40 100  halt no_wrinkle: own_global 1, own_local 1,
//     referee global 25 45 -> censored at 1 (the method's own view says 50 %, the referee 45);
//     one difference (SD n/a); best 50, 100; referee final 45 %, 0.75, 0.15, 10 mm
//   exp2/clustering failed (simulation exploded), global 30 35, local 40 45: left out.
std::string SmallRun() {
  return TrialLine("exp1", 1, "geometry", {20, 45, 55, 70}, {10, 30, 60, 100}, "no_wrinkle") +
         "\n" +
         TrialLine("exp2", 2, "clustering", {30, 35}, {40, 45}, "error", 5,
                   "simulation exploded: max node speed 1000 m/s") +
         "\n" +
         TrialLine("exp1", 1, "clustering", {20, 30, 25, 40, 45, 48}, {10, 20, 40, 45, 50, 30},
                   "max_iterations") +
         "\n" + TrialLine("exp2", 2, "geometry", {30, 50}, {40, 100}, "no_wrinkle") + "\n";
}

const char* kRunJson =
    R"json({"suite": "flatten8", "git_revision": "abc1234", "seeds": [1001, 1002],
  "date": "2026-12-13T23:00:00Z", "machine": "test-host (2 cores)",
  "options": {"max_iterations": 5, "methods": ["geometry", "clustering"]}})json";

TEST(TrialFiguresTest, EventTimesAreFirstReachOrCensoredAtTheLastIteration) {
  const fs::path dir = TestDir();
  Write(dir / "trials.jsonl", SmallRun());
  const TrialsFile file = ReadTrialsJsonl(dir / "trials.jsonl");
  ASSERT_EQ(file.trials.size(), 4u);
  EXPECT_TRUE(file.warnings.empty());
  // sorted by trial_id
  EXPECT_EQ(file.trials[0].trial_id, "exp1/clustering");
  EXPECT_EQ(file.trials[3].trial_id, "exp2/geometry");
  EXPECT_EQ(file.trials[0].line, 3);

  const FlattenReportOptions options;
  const TrialFigures geo = ComputeTrialFigures(file.trials[1], options);
  EXPECT_EQ(geo.trial_id, "exp1/geometry");
  EXPECT_EQ(geo.last_iter, 3);
  const EventTime& g = geo.Event("own_global");
  EXPECT_TRUE(g.available);
  EXPECT_TRUE(g.reached);
  EXPECT_EQ(g.iter, 2);  // the first iteration at >= 50 %, not the last (3)
  EXPECT_EQ(geo.Event("own_local").iter, 2);
  EXPECT_EQ(geo.Event("referee_global").iter, 2);
  EXPECT_TRUE(geo.Event("referee_flat").censored());
  EXPECT_EQ(geo.Event("referee_flat").iter, 3);
  EXPECT_EQ(geo.n_differences, 3);
  EXPECT_NEAR(geo.sd_differences, std::sqrt(116.6666666667 / 2), 1e-9);
  EXPECT_DOUBLE_EQ(geo.best_global, 70);
  EXPECT_DOUBLE_EQ(geo.best_local, 100);
  EXPECT_DOUBLE_EQ(geo.referee_best_global, 65);
  EXPECT_DOUBLE_EQ(geo.referee_final_coverage, 0.85);
  EXPECT_NEAR(FigureValue(geo, "referee_final_max_wrinkle_mm"), 6.0, 1e-12);
  ASSERT_TRUE(geo.referee_initial.has_value());
  EXPECT_DOUBLE_EQ(geo.referee_initial->global_percent, 15);

  const TrialFigures clu = ComputeTrialFigures(file.trials[0], options);
  const EventTime& c = clu.Event("own_global");
  EXPECT_TRUE(c.censored());
  EXPECT_FALSE(c.reached);
  EXPECT_EQ(c.iter, 5);  // censored at its last iteration: no max_iterations + 1
  EXPECT_FALSE(clu.Event("own_local").censored());
  EXPECT_EQ(clu.Event("own_local").iter, 4);
  EXPECT_EQ(clu.n_differences, 5);
  EXPECT_NEAR(clu.sd_differences, std::sqrt(227.2 / 4), 1e-9);
  EXPECT_DOUBLE_EQ(clu.best_global, 48);
  EXPECT_DOUBLE_EQ(clu.best_local, 50);
  EXPECT_DOUBLE_EQ(clu.final_local, 30);

  const TrialFigures short_trial = ComputeTrialFigures(file.trials[3], options);
  EXPECT_EQ(short_trial.n_differences, 1);
  EXPECT_TRUE(std::isnan(short_trial.sd_differences));
  EXPECT_EQ(short_trial.Event("own_global").iter, 1);
  EXPECT_TRUE(short_trial.Event("referee_global").censored());  // referee 45 % < 50 %
  EXPECT_EQ(short_trial.Event("referee_global").iter, 1);
  // a lower threshold moves the events: 45 >= 40 at iter 1; referee 40 at iter 1 as well
  FlattenReportOptions low;
  low.rni_threshold = 40;
  EXPECT_EQ(ComputeTrialFigures(file.trials[1], low).Event("own_global").iter, 1);
  EXPECT_EQ(ComputeTrialFigures(file.trials[1], low).Event("referee_global").iter, 1);
  EXPECT_THROW(geo.Event("rni_global"), cb::Error);
}

TEST(TrialFiguresTest, RefereeFlatNeedsBothThresholdsWhichAreOptions) {
  // own 20 60 70 80 90: max wrinkle 16 8 6 4 2 mm, coverage 0.6 0.8 0.85 0.9 0.95
  const TrialRecord t = HandTrial("s", 1, "geometry", {20, 60, 70, 80, 90}, 30);
  const FlattenReportOptions o;
  // wrinkle < 5 mm from iter 3 (4 mm) and coverage >= 0.9 from iter 3: event at 3
  EXPECT_EQ(ComputeTrialFigures(t, o).Event("referee_flat").iter, 3);
  EXPECT_TRUE(ComputeTrialFigures(t, o).Event("referee_flat").reached);
  FlattenReportOptions loose = o;
  loose.flat_min_coverage = 0.8;  // coverage from iter 1, wrinkle still only from iter 3
  EXPECT_EQ(ComputeTrialFigures(t, loose).Event("referee_flat").iter, 3);
  loose.flat_max_wrinkle_height = 0.0065;  // 6 mm < 6.5 mm at iter 2, coverage 0.85 >= 0.8
  EXPECT_EQ(ComputeTrialFigures(t, loose).Event("referee_flat").iter, 2);
  FlattenReportOptions strict = o;
  strict.flat_min_coverage = 0.99;  // never: censored at the last iteration 4
  const EventTime e = ComputeTrialFigures(t, strict).Event("referee_flat");
  EXPECT_TRUE(e.censored());
  EXPECT_EQ(e.iter, 4);
  // the event may be the initial state
  EXPECT_EQ(ComputeTrialFigures(HandTrial("s", 1, "geometry", {95}, 30), o).Event("referee_flat").iter, 0);
  std::string why;
  strict.flat_min_coverage = 1.5;
  EXPECT_FALSE(strict.IsValid(&why));
  EXPECT_EQ(why, "flat_min_coverage must be in [0, 1]");
}

// Four states, cap 6, built by hand as the report's own view (no file):
//   geometry   own_global reached at 2 and 4, censored at 3 (halted) and 6 (the cap)
//   clustering reached at 1, 1, 2, 3
// Kaplan-Meier, geometry: t = 2: 4 at risk, 1 event, S = 0.75 (Greenwood sum 1/12); the trial
// censored at 3 leaves; t = 4: 2 at risk, 1 event, S = 0.375 (sum 1/12 + 1/2). Median: first
// S <= 0.5 -> 4. Its CI: the log(-log) lower band at t = 2 is 0.75^exp(1.96 sqrt(1/12) /
// 0.28768) = 0.128 <= 0.5 -> 2; the upper band at t = 4 is 0.375^exp(-1.96 sqrt(7/12) /
// 0.98083) = 0.808 > 0.5 and never drops further -> NR. RMST to 6: 2 * 1 + 2 * 0.75 + 2 *
// 0.375 = 4.25 (the old report's mean of 2, 4, 7, 7 would be 5); variance: A(4) = 0.75 ->
// 0.5625 / 2; A(2) = 2.25 -> 5.0625 / 12; sum 0.703125, SE 0.83853, CI 4.25 -+ 1.64348.
// Clustering: S = 0.5 on [1, 2) exactly -> median midpoint 1.5; RMST = mean(1, 1, 2, 3) = 1.75
// with variance sum (x - 1.75)^2 / 16 = 2.75 / 16.
// Log-rank: t = 1: 4 + 4 at risk, 2 events, E_geo = 1, V = 2 .5 .5 6/7; t = 2: 4 + 2, 2
// events, E = 4/3, V = 2 (2/3)(1/3) 4/5; t = 3: 3 + 1, 1 event, E = 3/4, V = 3/16; t = 4:
// 2 + 0, E = 1, V = 0. O = 2, E = 4.08333, V = 0.971627, chi2 = 4.46702, p = 0.034555.
// Paired: both reached on states 1 and 2: d = 2 - 1, 4 - 1 = 1, 3: W+ = 3, W- = 0, exact p =
// 2 * 1/4 = 0.5. McNemar: clustering only on states 3, 4: p = 2 * 0.5^2 = 0.5.
// Reach: geometry 2/4, Wilson [0.150039, 0.849961].
FlattenReport FourStates(bool write_referee = true) {
  TrialsFile f;
  f.path = "hand.jsonl";
  const std::vector<std::vector<double>> geo = {
      {10, 20, 60}, {10, 10, 10, 10, 60}, {10, 10, 10, 10}, {10, 10, 10, 10, 10, 10, 10}};
  const std::vector<std::vector<double>> clu = {
      {10, 60}, {10, 60}, {10, 10, 60}, {10, 10, 10, 60}};
  for (int s = 0; s < 4; ++s) {
    std::string name = "s";  // appended: GCC 12 warns falsely (-Wrestrict) on "s" + temporary
    name += std::to_string(s + 1);
    f.trials.push_back(HandTrial(name, s + 1, "geometry", geo[s], 6, write_referee));
    f.trials.push_back(HandTrial(name, s + 1, "clustering", clu[s], 6, write_referee));
  }
  FlattenReportOptions o;
  o.write_png = false;
  return BuildFlattenReport(std::move(f), json::object(), o);
}

TEST(FlattenReportTest, KaplanMeierMedianAndRestrictedMeanMatchHandValues) {
  const FlattenReport r = FourStates();
  EXPECT_DOUBLE_EQ(r.tau, 6);
  EXPECT_TRUE(r.tau_uniform);
  const EventSummary& g = r.FindMethod("geometry")->events.at("own_global");
  EXPECT_EQ(g.n, 4);
  EXPECT_EQ(g.events, 2);
  EXPECT_EQ(g.censored, 2);
  EXPECT_DOUBLE_EQ(g.median.time, 4);
  EXPECT_DOUBLE_EQ(g.median.ci_low, 2);
  EXPECT_TRUE(std::isnan(g.median.ci_high));
  EXPECT_NEAR(g.rmst.rmst, 4.25, 1e-12);
  EXPECT_NEAR(g.rmst.std_err, std::sqrt(0.703125), 1e-12);
  EXPECT_FALSE(g.rmst.extrapolated);
  EXPECT_DOUBLE_EQ(g.reach.rate, 0.5);
  EXPECT_NEAR(g.reach.low, 0.150039, 1e-6);
  EXPECT_NEAR(g.reach.high, 0.849961, 1e-6);
  const EventSummary& c = r.FindMethod("clustering")->events.at("own_global");
  EXPECT_DOUBLE_EQ(c.median.time, 1.5);
  EXPECT_NEAR(c.rmst.rmst, 1.75, 1e-12);
  EXPECT_NEAR(c.rmst.std_err, std::sqrt(2.75 / 16), 1e-12);
  EXPECT_EQ(c.censored, 0);

  ASSERT_EQ(r.event_comparisons.size(), EventNames().size());
  const EventComparison& cmp = r.event_comparisons[2];
  EXPECT_EQ(cmp.event, "own_global");
  EXPECT_NEAR(cmp.log_rank.chi2, 4.46702062, 1e-7);
  EXPECT_NEAR(cmp.log_rank.p_value, 0.0345552, 1e-6);
  EXPECT_EQ(cmp.both_reached.n_pairs, 2);
  EXPECT_DOUBLE_EQ(cmp.both_reached.w_plus, 3);
  EXPECT_NEAR(cmp.both_reached.p_value, 0.5, 1e-12);
  EXPECT_EQ(cmp.mcnemar.n_pairs, 4);
  EXPECT_EQ(cmp.mcnemar.a_only, 0);
  EXPECT_EQ(cmp.mcnemar.b_only, 2);
  EXPECT_NEAR(cmp.mcnemar.p_value, 0.5, 1e-12);

  // the tables: censored cells marked, summaries from the curve, no imputed 7 anywhere
  const std::string md = FormatTablesMarkdown(r, "");
  const std::string row = LineStartingWith(md, "| `own_global` (own) | geometry |");
  EXPECT_EQ(row,
            "| `own_global` (own) | geometry | 2 | 4 | >3 (c) | >6 (c) | 4 | 2 | 4 [2, NR] | "
            "4.25 [2.61, 5.89] |");
  EXPECT_THAT(md, HasSubstr("| `own_global` (own) | clustering | 1 | 1 | 2 | 3 | 4 | 4 | "
                            "1.5 [1, 3] | 1.75 [0.94, 2.56] |"));
  EXPECT_THAT(md, HasSubstr("`>N (c)`: **censored**"));
  EXPECT_THAT(md, HasSubstr("| `own_global` (own) | geometry | 4 | 2 | 2 | 0 | 0 | 4 [2, NR] | "
                            "4.25 [2.61, 5.89] | 2/4 = 50 % [15, 85] % |"));
  EXPECT_THAT(md, HasSubstr("| `own_global` (own) | 4.467 | 0.0346 | 2/4.08 | 4/1.92 | 2 | 0 | "
                            "3.0 | 0.0 | 0.5000 (exact) | 4 | 0 | 2 | 0.5000 |"));
  EXPECT_THAT(md, Not(HasSubstr("5.000")));  // the old imputed mean of 2, 4, 7, 7

  const json j = SummaryJson(r);
  const json& ev = j["per_method"]["geometry"]["events"]["own_global"];
  EXPECT_EQ(ev["censored"], 2);
  EXPECT_DOUBLE_EQ(ev["km_median"]["time"].get<double>(), 4);
  EXPECT_TRUE(ev["km_median"]["ci_high"].is_null());
  EXPECT_DOUBLE_EQ(ev["rmst"]["rmst"].get<double>(), 4.25);
  EXPECT_DOUBLE_EQ(ev["rmst"]["tau"].get<double>(), 6);
  EXPECT_EQ(j["event_comparisons"][2]["mcnemar"]["b_only"], 2);

  // a method that never reaches: "not reached", RMST = tau
  TrialsFile never;
  never.path = "never.jsonl";
  never.trials.push_back(HandTrial("s1", 1, "geometry", {10, 20}, 6));
  never.trials.push_back(HandTrial("s2", 2, "geometry", {10, 10, 10, 10, 10, 10, 10}, 6));
  const FlattenReport n = BuildFlattenReport(never, json::object(), {});
  const EventSummary& ns = n.FindMethod("geometry")->events.at("own_global");
  EXPECT_TRUE(std::isnan(ns.median.time));
  EXPECT_DOUBLE_EQ(ns.rmst.rmst, 6);
  EXPECT_THAT(FormatTablesMarkdown(n, ""),
              HasSubstr("| `own_global` (own) | geometry | >1 (c) | >6 (c) | 2 | 0 | not reached "
                        "[NR, NR] | 6.00 [6.00, 6.00] |"));
}

TEST(FlattenReportTest, KaplanMeierPlotsOneCurvePerMethod) {
  const FlattenReport r = FourStates();
  const std::string svg = KaplanMeierEventSvg(r, "own_global");
  EXPECT_THAT(svg, HasSubstr("Time to own_global (own): global flatness &gt;= 50 %"));
  EXPECT_THAT(svg, HasSubstr("geometry (n = 4, 2 reached, median 4)"));
  EXPECT_THAT(svg, HasSubstr("clustering (n = 4, 4 reached, median 1.5)"));
  EXPECT_EQ(Count(svg, "<polyline"), 2);
  EXPECT_THAT(KaplanMeierEventSvg(r, "referee_flat"),
              HasSubstr("Time to referee_flat (referee): max wrinkle height &lt; 5.0 mm and "
                        "coverage &gt;= 0.90</text>"));
  EXPECT_THROW(KaplanMeierEventSvg(r, "rni_global"), cb::Error);
}

TEST(TrialsReaderTest, TruncatedLastLineIsSkippedWithAWarning) {
  const fs::path dir = TestDir();
  const std::string a = TrialLine("exp1", 1, "geometry", {20, 60}, {10, 100}, "no_wrinkle");
  const std::string b = TrialLine("exp1", 1, "clustering", {20, 40}, {10, 55}, "no_wrinkle");
  // a crash in the middle of writing the third record
  Write(dir / "trials.jsonl", a + "\n" + b + "\n" + b.substr(0, b.size() / 2));
  const TrialsFile file = ReadTrialsJsonl(dir / "trials.jsonl");
  ASSERT_EQ(file.trials.size(), 2u);
  ASSERT_EQ(file.warnings.size(), 1u);
  EXPECT_THAT(file.warnings[0], HasSubstr((dir / "trials.jsonl").string() + ":3: last line"));
  EXPECT_THAT(file.warnings[0], HasSubstr("cut short"));
  // the warning reaches tables.md
  FlattenReportOptions options;
  options.write_png = false;
  WriteFlattenReport(dir, options);
  EXPECT_THAT(Read(dir / "tables.md"), HasSubstr("trials.jsonl:3: last line is not valid JSON"));
}

TEST(TrialsReaderTest, MalformedLineNamesFileAndLine) {
  const fs::path dir = TestDir();
  const fs::path file = dir / "trials.jsonl";
  const std::string ok = TrialLine("exp1", 1, "geometry", {20, 60}, {10, 100}, "no_wrinkle");
  // not JSON, and not the last line: an error, not a warning
  Write(file, ok + "\n{\"trial_id\": oops}\n" + ok + "\n");
  try {
    ReadTrialsJsonl(file);
    FAIL() << "expected cb::Error";
  } catch (const cb::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(file.string() + ":2: malformed trial record (not valid JSON)"));
  }
  // valid JSON missing a field
  json missing = json::parse(ok);
  missing.erase("method");
  Write(file, ok + "\n" + missing.dump() + "\n");
  try {
    ReadTrialsJsonl(file);
    FAIL() << "expected cb::Error";
  } catch (const cb::Error& e) {
    EXPECT_EQ(std::string(e.what()),
              file.string() + ":2: field 'method': missing");
  }
  // a wrong type deep inside; being the last line does not excuse a complete, wrong record
  json wrong = json::parse(ok);
  wrong["iterations"][1]["perception"]["global_flatness"] = "high";
  Write(file, wrong.dump() + "\n");
  try {
    ReadTrialsJsonl(file);
    FAIL() << "expected cb::Error";
  } catch (const cb::Error& e) {
    EXPECT_EQ(std::string(e.what()), file.string() +
                                         ":1: iteration 1: perception: field 'global_flatness': "
                                         "expected a number or null, got \"high\"");
  }
  // a repeated iteration number
  json twice = json::parse(ok);
  twice["iterations"][1]["iter"] = 0;
  Write(file, twice.dump() + "\n");
  EXPECT_THROW(ReadTrialsJsonl(file), cb::Error);
  // unknown status value
  json status = json::parse(ok);
  status["status"] = "maybe";
  Write(file, status.dump() + "\n");
  EXPECT_THROW(ReadTrialsJsonl(file), cb::Error);
  // seeds are unsigned 64-bit: the largest one survives, a negative one is refused
  json seed = json::parse(ok);
  seed["seed"] = 18446744073709551615ull;
  Write(file, seed.dump() + "\n");
  EXPECT_EQ(ReadTrialsJsonl(file).trials[0].config_seed, 18446744073709551615ull);
  seed["seed"] = -3;
  Write(file, seed.dump() + "\n");
  try {
    ReadTrialsJsonl(file);
    FAIL() << "expected cb::Error";
  } catch (const cb::Error& e) {
    EXPECT_EQ(std::string(e.what()),
              file.string() + ":1: field 'seed': expected a non-negative integer, got -3");
  }
  // no file at all
  try {
    ReadTrialsJsonl(dir / "absent.jsonl");
    FAIL() << "expected cb::Error";
  } catch (const cb::Error& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "absent.jsonl").string() + ": cannot open trials file");
  }
  // empty file: no trials, and the report refuses with a clear message
  Write(file, "\n\n");
  EXPECT_TRUE(ReadTrialsJsonl(file).trials.empty());
  try {
    WriteFlattenReport(dir);
    FAIL() << "expected cb::Error";
  } catch (const cb::Error& e) {
    EXPECT_EQ(std::string(e.what()), file.string() + ": no trial records");
  }
}

TEST(TrialsReaderTest, RepeatedTrialKeepsTheLaterRecordWithAWarning) {
  const fs::path dir = TestDir();
  const std::string failed =
      TrialLine("exp1", 1, "geometry", {20}, {10}, "error", 5, "renderer lost its context");
  const std::string rerun = TrialLine("exp1", 1, "geometry", {20, 60}, {10, 100}, "no_wrinkle");
  Write(dir / "trials.jsonl", failed + "\n" + rerun + "\n");
  const TrialsFile file = ReadTrialsJsonl(dir / "trials.jsonl");
  ASSERT_EQ(file.trials.size(), 1u);
  EXPECT_EQ(file.trials[0].status, "ok");
  EXPECT_EQ(file.trials[0].line, 2);
  ASSERT_EQ(file.warnings.size(), 1u);
  EXPECT_THAT(file.warnings[0], HasSubstr("trial 'exp1/geometry' on lines 1 and 2: the later one is used"));
}

// Inputs of fuzz/trials_reader_fuzz.cpp (docs/fuzzing.md): a float integer beyond long long was
// converted anyway (undefined behaviour), a number beyond double escaped as nlohmann's
// out_of_range instead of cb::Error, and an integer beyond int wrapped around silently.
TEST(TrialsReaderTest, OutOfRangeNumbersAreErrors) {
  const fs::path dir = TestDir();
  const fs::path file = dir / "trials.jsonl";
  const std::string ok = TrialLine("exp1", 1, "geometry", {20, 60}, {10, 100}, "no_wrinkle");
  auto error_of = [&](const std::string& text) {
    Write(file, text);
    try {
      ReadTrialsJsonl(file);
    } catch (const cb::Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  json j = json::parse(ok);
  j["config_index"] = 1e300;
  EXPECT_EQ(error_of(j.dump() + "\n"),
            file.string() + ":1: field 'config_index': expected an integer, got 1e+300");
  j = json::parse(ok);
  j["iterations"][0]["iter"] = 3000000000ull;
  EXPECT_EQ(error_of(j.dump() + "\n"),
            file.string() + ":1: iteration 0: field 'iter': integer 3000000000 is out of range");
  j = json::parse(ok);
  j["max_iterations"] = -2147483649ll;
  EXPECT_EQ(error_of(j.dump() + "\n"),
            file.string() + ":1: field 'max_iterations': integer -2147483649 is out of range");
  // valid JSON syntax but no double (the number as the fuzzer wrote it): an error even on the
  // last line, where a parse error would be taken for a write cut short
  const std::string number = "0.001500e104904174805";
  std::string big = ok;
  big.replace(big.find("\"config_index\":1"), 16, "\"config_index\":" + number);
  EXPECT_EQ(error_of(ok + "\n" + big + "\n"),
            file.string() +
                ":2: malformed trial record: [json.exception.out_of_range.406] number overflow "
                "parsing '" + number + "'");
  // the largest int still reads
  j = json::parse(ok);
  j["config_index"] = 2147483647;
  Write(file, j.dump() + "\n");
  const TrialsFile back = ReadTrialsJsonl(file);
  ASSERT_EQ(back.trials.size(), 1u);
  EXPECT_EQ(back.trials[0].config_index, 2147483647);
}

TEST(FlattenReportTest, WritesEveryFileWithTheExpectedNumbers) {
  const fs::path dir = TestDir();
  Write(dir / "trials.jsonl", SmallRun());
  Write(dir / "run.json", kRunJson);
  FlattenReportOptions options;
  options.write_png = false;  // keeps the test independent of rsvg-convert being installed
  const WrittenReport w = WriteFlattenReport(dir, options);
  EXPECT_EQ(w.n_trials, 4);
  EXPECT_EQ(w.n_failed, 1);
  for (const char* name :
       {"tables.md", "summary.json", "rni.csv", "sd_differences.csv", "quality.csv",
        "iterations.csv", "flatness_curves.svg", "quality.svg", "timings.svg",
        "km_referee_global.svg", "km_referee_flat.svg", "km_own_global.svg",
        "km_own_local.svg"}) {
    EXPECT_TRUE(fs::exists(dir / name)) << name;
    EXPECT_GT(fs::file_size(dir / name), 100u) << name;
  }
  EXPECT_EQ(w.files.size(), 13u);

  const std::string md = Read(dir / "tables.md");
  // provenance from run.json
  EXPECT_THAT(md, HasSubstr("| git_revision | `abc1234` |"));
  EXPECT_THAT(md, HasSubstr("| machine | `test-host (2 cores)` |"));
  EXPECT_THAT(md, HasSubstr("| seeds | `[1001,1002]` |"));
  EXPECT_THAT(md, HasSubstr("| date | `2026-12-13T23:00:00Z` |"));
  EXPECT_THAT(md, HasSubstr("| options.max_iterations | `5` |"));
  EXPECT_THAT(md, HasSubstr("| options.methods | `[\"geometry\",\"clustering\"]` |"));
  EXPECT_THAT(md, HasSubstr("4 trials (3 ok, 1 failed), 2 cloth states"));
  EXPECT_THAT(md, HasSubstr("4 of 4 trials carry referee figures"));
  // initial states from the referee of iteration 0: exp1 15 %, coverage 0.6, layered 0.24,
  // wrinkle 16 mm; exp2 (the ok geometry trial, the failed one agrees) 25 %, 0.65, 0.21, 14 mm
  EXPECT_THAT(md, HasSubstr("| exp1 | 1001 | 15.00 | 0.600 | 0.240 | 3 | 16.00 | no |"));
  EXPECT_THAT(md, HasSubstr("| exp2 | 1002 | 25.00 | 0.650 | 0.210 | 3 | 14.00 | no |"));
  EXPECT_THAT(md, HasSubstr("referee global flatness mean 20.00 %, range 15.00 to 25.00 % (n = 2)"));
  EXPECT_THAT(md, HasSubstr("**0 of 2** start at >= 50 % referee global flatness"));
  // Table 3.1 as times to events: censored cells say so, failed cells too; no averages
  EXPECT_THAT(md, HasSubstr("| event (measure) | method | exp1 | exp2 | n | reached | KM median "
                            "[95 % CI] | RMST to 5 [95 % CI] |"));
  // geometry own_global 2 and 1: S = 0.5 on [1, 2) -> median 1.5, CI [1, 2]; RMST to 5 =
  // mean(2, 1) = 1.5, SE sqrt(0.5 / 4), CI 1.5 -+ 0.69296
  EXPECT_THAT(md, HasSubstr("| `own_global` (own) | geometry | 2 | 1 | 2 | 2 | 1.5 [1, 2] | "
                            "1.50 [0.81, 2.19] |"));
  // clustering: censored at 5 (not 6 = max_iterations + 1), the failed trial left out
  EXPECT_THAT(md, HasSubstr("| `own_global` (own) | clustering | >5 (c) | failed | 1 | 0 | "
                            "not reached [NR, NR] | 5.00 [5.00, 5.00] |"));
  EXPECT_THAT(md, HasSubstr("| `own_local` (own) | clustering | 4 | failed | 1 | 1 |"));
  // referee: exp2/geometry reached 50 % by its own measure but 45 % by the referee's
  EXPECT_THAT(md, HasSubstr("| `referee_global` (referee) | geometry | 2 | >1 (c) | 2 | 1 |"));
  EXPECT_THAT(md, HasSubstr("| `referee_flat` (referee) | geometry | >3 (c) | >1 (c) | 2 | 0 | "
                            "not reached [NR, NR] |"));
  EXPECT_THAT(md, HasSubstr("- `referee_flat` (referee): referee max wrinkle height < 5.0 mm and "
                            "referee coverage >= 0.90"));
  // summary per method: n, events, censored, no data, failed
  EXPECT_THAT(md, HasSubstr("| `own_global` (own) | clustering | 1 | 0 | 1 | 0 | 1 | not reached "
                            "[NR, NR] | 5.00 [5.00, 5.00] | 0/1 = 0 % [0, 79] % |"));
  // comparisons: own_global log-rank chi2 = 25/17 = 1.471 (geometry events at 1 and 2, the
  // clustering trial censored at 5), p = 0.2253; no state where both reached; McNemar: one
  // state (exp1), geometry only -> p = 1
  EXPECT_THAT(md, HasSubstr("| `own_global` (own) | 1.471 | 0.2253 | 2/1.17 | 0/0.83 | 0 | 0 | "
                            "0.0 | 0.0 | n/a | 1 | 1 | 0 | 1.0000 |"));
  // own_local on exp1: 2 vs 4, d = -2: n = 1, W- = 1, p = 1
  EXPECT_THAT(md, HasSubstr("| 1 | 0 | 0.0 | 1.0 | 1.0000 (exact) | 1 | 0 | 0 | 1.0000 |"));
  // Table 3.2: 7.6376 and n/a (one difference) for geometry, 7.5366 for clustering
  EXPECT_THAT(md, HasSubstr("| Geometry | 7.64 | n/a | 1 | 7.64 | n/a |"));
  EXPECT_THAT(md, HasSubstr("| Clustering | 7.54 | failed | 1 | 7.54 | n/a |"));
  // referee quality: geometry final global 65 and 45 -> mean 55, SD sqrt(200) = 14.142,
  // t CI 55 -+ 12.706 * 10 = [-72.06, 182.06]; bootstrap of two values: [45, 65]
  EXPECT_THAT(md, HasSubstr("| Geometry: final global flatness [%] (referee) | 65.00 | 45.00 | 2 | "
                            "55.00 | 14.142 | [-72.06, 182.06] | [45.00, 65.00] |"));
  EXPECT_THAT(md, HasSubstr("| Clustering: final max wrinkle height [mm] (referee) | 10.40 | "
                            "failed | 1 | 10.40 | n/a | [n/a, n/a] | [n/a, n/a] |"));
  EXPECT_THAT(md, HasSubstr("| Geometry: final coverage (referee) | 0.850 | 0.750 | 2 | 0.800 |"));
  // own quality: geometry best global 70 and 50 -> 60, SD sqrt(200) = 14.142
  EXPECT_THAT(md, HasSubstr("| Geometry: best global flatness [%] (own) | 70.00 | 50.00 | 2 | "
                            "60.00 | 14.142 |"));
  EXPECT_THAT(md, HasSubstr("| Geometry: best local flatness [%] (own) | 100.00 | 100.00 | 2 | "
                            "100.00 | 0.000 |"));
  // paired tests label their measure: referee final global 65 vs 43 on exp1: d = 22 > 0
  EXPECT_THAT(md, HasSubstr("| final global flatness [%] (referee) | 1 | 0 | 1 | 1.0 | 0.0 | "
                            "1.0000 | exact |"));
  // thesis references beside ours
  EXPECT_THAT(md, HasSubstr("| Clustering (global) | 27 | 8 | 7 | 13 | 10 | 13 | 7 | 8 | 11.625 "
                            "| 6.675 |"));
  EXPECT_THAT(md, HasSubstr("| Geometry | 4.26 | 4.97 | 5.67 | 4.18 | 5.71 | 3.87 | 6.07 | 7.10 "
                            "| 5.230 | 1.108 |"));
  EXPECT_THAT(md, HasSubstr("global 64.03 % geometry vs 62.72 % clustering; local 94.92 % "
                            "geometry vs 62.69 % clustering"));
  // halting reasons (columns sorted: error, max_iterations, no_wrinkle) and the failed trial
  EXPECT_THAT(md, HasSubstr("| method | error | max_iterations | no_wrinkle | total |"));
  EXPECT_THAT(md, HasSubstr("| geometry | 0 | 0 | 2 | 2 |"));
  EXPECT_THAT(md, HasSubstr("| clustering | 1 | 1 | 0 | 2 |"));
  EXPECT_THAT(md, HasSubstr("- `exp2/clustering` (halt: error, after 2 iteration records): "
                            "simulation exploded: max node speed 1000 m/s"));
  // median timings: capture 4 + i over 4 + 2 iterations of geometry (4 5 6 7 4 5) -> 5;
  // act only where an action was taken: geometry 3000 3100 3200 | 3000 -> 3050 (the zeros
  // of the halting iterations would make it 3000); clustering 3000..3400 | 3000 -> 3150
  EXPECT_THAT(md, HasSubstr("| capture | 5.00 |"));
  EXPECT_THAT(md, HasSubstr("| act | 3050.00 | 3150.00 |"));
  // decide likewise: geometry 0.5 0.6 0.7 | 0.5 -> 0.55 (with the zeros it would be 0.5)
  EXPECT_THAT(md, HasSubstr("| decide | 0.55 |"));
  EXPECT_THAT(md, HasSubstr("| stage:fit | 8.00 | 8.00 |"));
  EXPECT_THAT(md, HasSubstr("PNG copies of the plots: not requested."));

  const json summary = json::parse(Read(dir / "summary.json"));
  EXPECT_EQ(summary["run"]["git_revision"], "abc1234");
  EXPECT_EQ(summary["source"]["failed"], 1);
  EXPECT_EQ(summary["source"]["with_referee"], 4);
  const json& geo_global = summary["per_method"]["geometry"]["events"]["own_global"];
  EXPECT_DOUBLE_EQ(geo_global["km_median"]["time"].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(geo_global["rmst"]["rmst"].get<double>(), 1.5);
  const json& clu_global = summary["per_method"]["clustering"]["events"]["own_global"];
  EXPECT_EQ(clu_global["censored"], 1);
  EXPECT_EQ(clu_global["failed"], 1);
  EXPECT_FALSE(clu_global["km_median"]["reached"].get<bool>());
  EXPECT_TRUE(clu_global["km_median"]["time"].is_null());
  // trials in report order: exp1/geometry, exp1/clustering, exp2/geometry, exp2/clustering
  const json& censored = summary["trials"][1]["events"]["own_global"];
  EXPECT_EQ(summary["trials"][1]["trial_id"], "exp1/clustering");
  EXPECT_EQ(censored["iter"], 5);
  EXPECT_TRUE(censored["censored"].get<bool>());
  EXPECT_TRUE(summary["trials"][0]["figures"]["own_sd_differences"].is_number());
  EXPECT_TRUE(summary["trials"][2]["figures"]["own_sd_differences"].is_null());  // n/a
  EXPECT_DOUBLE_EQ(summary["trials"][0]["figures"]["referee_final_global"].get<double>(), 65);
  EXPECT_DOUBLE_EQ(
      summary["per_method"]["geometry"]["figures"]["referee_final_global"]["mean"].get<double>(),
      55);
  EXPECT_EQ(summary["per_method"]["geometry"]["figures"]["referee_final_global"]["measure"],
            "referee");
  EXPECT_DOUBLE_EQ(
      summary["initial_states"]["summary"]["referee_global_percent"]["mean"].get<double>(), 20);
  EXPECT_EQ(summary["event_comparisons"][2]["event"], "own_global");
  EXPECT_NEAR(summary["event_comparisons"][2]["log_rank"]["chi2"].get<double>(), 25.0 / 17, 1e-12);
  EXPECT_EQ(summary["definitions"]["events"]["referee_flat"]["measure"], "referee");
  EXPECT_EQ(summary["failed"][0]["trial_id"], "exp2/clustering");

  const std::string rni = Read(dir / "rni.csv");
  EXPECT_THAT(rni, HasSubstr("exp1/clustering,exp1,1,clustering,ok,5,own_global,own,1,5,0,1\n"));
  EXPECT_THAT(rni, HasSubstr("exp1/clustering,exp1,1,clustering,ok,5,own_local,own,1,4,1,0\n"));
  EXPECT_THAT(rni, HasSubstr("exp1/geometry,exp1,1,geometry,ok,5,own_global,own,1,2,1,0\n"));
  EXPECT_THAT(rni, HasSubstr("exp2/geometry,exp2,2,geometry,ok,5,referee_global,referee,1,1,0,1\n"));
  EXPECT_THAT(rni, Not(HasSubstr(",6,")));  // never max_iterations + 1
  EXPECT_THAT(Read(dir / "sd_differences.csv"), HasSubstr("exp2/geometry,exp2,2,geometry,ok,1,\n"));
  EXPECT_THAT(Read(dir / "quality.csv"),
              HasSubstr("exp1/clustering,exp1,1,clustering,ok,6,48,50,48,30,43,43,0.74,0.156,"
                        "10.4\n"));
  const std::string its = Read(dir / "iterations.csv");
  EXPECT_EQ(Count(its, "\n"), 1 + 4 + 6 + 2 + 2);  // header + one row per iteration
  EXPECT_THAT(its, HasSubstr(",referee_global_percent,referee_global_instability,"
                             "referee_coverage,referee_layered_fraction,referee_max_layers,"
                             "referee_max_wrinkle_height,referee_wrinkled_fraction,capture_ms,"
                             "parse_ms,flatness_ms,decide_ms,act_ms,stage_fit_ms,stage_ridges_ms\n"));
  // exp1/geometry iter 2: raw 3 - 0.02 * 55 = 1.9, local raw 10 - 0.05 * 60 = 7, coverage 0.72;
  // referee 50 %, coverage 0.775, layered 0.135, wrinkle 0.009 m
  EXPECT_THAT(its, HasSubstr("exp1/geometry,exp1,1,geometry,ok,2,1.9,55,7,60,0.72,3,50,1,0.775,"
                             "0.135,3,0.009,0.1,6,20,2,0.7,3200,8,5\n"));

  // plots: one panel per state, 4 curves per state (the failed trial's partial curves too),
  // clustering dashed
  const std::string curves = Read(dir / "flatness_curves.svg");
  EXPECT_THAT(curves, HasSubstr(">exp1</text>"));
  EXPECT_THAT(curves, HasSubstr(">exp2 (clustering failed)</text>"));
  EXPECT_EQ(Count(curves, "<polyline"), 8);
  EXPECT_EQ(Count(curves, "<polyline fill=\"none\" points=") -
                Count(curves, "stroke-dasharray=\"6,4\" stroke-linejoin"),
            4);
  const std::string quality = Read(dir / "quality.svg");
  // 3 ok trials as markers + 2 hollow mean markers + 4 legend markers; geometry = circles
  EXPECT_EQ(Count(quality, "<circle"), 2 + 1 + 2);
  EXPECT_THAT(Read(dir / "timings.svg"), HasSubstr(">stage fit</text>"));
  // Kaplan-Meier: the failed trial is not on the curve
  const std::string km = Read(dir / "km_own_global.svg");
  EXPECT_THAT(km, HasSubstr("clustering (n = 1, 0 reached, median NR)"));
  EXPECT_THAT(km, HasSubstr("geometry (n = 2, 2 reached, median 1.5)"));

  // regenerating gives the same bytes
  const std::string md_before = md;
  const std::string curves_before = curves;
  const std::string summary_before = Read(dir / "summary.json");
  WriteFlattenReport(dir, options);
  EXPECT_EQ(Read(dir / "tables.md"), md_before);
  EXPECT_EQ(Read(dir / "flatness_curves.svg"), curves_before);
  EXPECT_EQ(Read(dir / "summary.json"), summary_before);
}

TEST(FlattenReportTest, RefereeColumnsAreReadFromTheRecords) {
  const fs::path dir = TestDir();
  // referee figures unrelated to the own measure: the reader must carry them as written
  bench::RefereeFigures f;
  f.projected_area = 0.123;
  f.coverage = 0.91;
  f.layered_fraction = 0.07;
  f.max_layers = 2;
  f.max_wrinkle_height = 0.0042;
  f.wrinkled_fraction = 0.01;
  f.global_instability = 0.3;
  f.global_percent = 77.5;
  const RefereeFn fixed = [&](size_t i, double) {
    std::optional<bench::RefereeFigures> r;
    if (i == 1) r = f;  // only iteration 1 has them (a cell may lose its ground truth)
    return r;
  };
  Write(dir / "trials.jsonl",
        TrialLine("exp1", 1, "geometry", {20, 30, 40}, {10, 20, 30}, "no_wrinkle", 5, "", fixed) +
            "\n");
  const TrialsFile file = ReadTrialsJsonl(dir / "trials.jsonl");
  ASSERT_EQ(file.trials.size(), 1u);
  const TrialRecord& t = file.trials[0];
  ASSERT_EQ(t.iterations.size(), 3u);
  EXPECT_FALSE(t.iterations[0].referee.has_value());
  ASSERT_TRUE(t.iterations[1].referee.has_value());
  EXPECT_DOUBLE_EQ(t.iterations[1].referee->coverage, 0.91);
  EXPECT_DOUBLE_EQ(t.iterations[1].referee->global_percent, 77.5);
  EXPECT_DOUBLE_EQ(t.iterations[1].referee->max_wrinkle_height, 0.0042);
  EXPECT_EQ(t.iterations[1].referee->max_layers, 2);
  EXPECT_FALSE(t.iterations[2].referee.has_value());
  // the events use the iterations that have the measure: referee_global and referee_flat at 1
  // (77.5 % >= 50; 4.2 mm < 5 mm and 0.91 >= 0.9); no initial referee state
  const TrialFigures fig = ComputeTrialFigures(t, {});
  EXPECT_EQ(fig.Event("referee_global").iter, 1);
  EXPECT_TRUE(fig.Event("referee_flat").reached);
  EXPECT_FALSE(fig.referee_initial.has_value());
  EXPECT_DOUBLE_EQ(fig.referee_final_global, 77.5);  // the last record with referee figures
  EXPECT_TRUE(fig.Event("own_global").censored());
  EXPECT_EQ(fig.Event("own_global").iter, 2);
  FlattenReportOptions options;
  options.write_png = false;
  WriteFlattenReport(dir, options);
  const std::string its = Read(dir / "iterations.csv");
  EXPECT_THAT(its, HasSubstr("exp1/geometry,exp1,1,geometry,ok,0,2.6,20,9.5,10,0.58,3,,,,,,,,"));
  EXPECT_THAT(its, HasSubstr("exp1/geometry,exp1,1,geometry,ok,1,2.4,30,9,20,0.62,3,77.5,0.3,"
                             "0.91,0.07,2,0.0042,0.01,"));
  EXPECT_THAT(Read(dir / "tables.md"), HasSubstr("| exp1 | 1001 | n/a | n/a | n/a | n/a | n/a | n/a |"));
}

TEST(FlattenReportTest, Schema2RecordsWithoutRefereeGiveNa) {
  const fs::path dir = TestDir();
  Write(dir / "trials.jsonl",
        Schema2Line("exp1", 1, "geometry", {20, 60}, {10, 100}, "no_wrinkle") + "\n" +
            Schema2Line("exp1", 1, "clustering", {20, 40, 45}, {10, 55, 30}, "max_iterations",
                        2) +
            "\n");
  const TrialsFile file = ReadTrialsJsonl(dir / "trials.jsonl");
  ASSERT_EQ(file.trials.size(), 2u);
  for (const TrialRecord& t : file.trials) {
    for (const IterationRecord& it : t.iterations) EXPECT_FALSE(it.referee.has_value());
  }
  FlattenReportOptions options;
  options.write_png = false;
  WrittenReport w;
  ASSERT_NO_THROW(w = WriteFlattenReport(dir, options));
  EXPECT_EQ(w.files.size(), 13u);
  const std::string md = Read(dir / "tables.md");
  EXPECT_THAT(md, HasSubstr("0 of 2 trials carry referee figures"));
  EXPECT_THAT(md, HasSubstr("| `referee_global` (referee) | geometry | n/a | 0 | 0 | n/a | n/a |"));
  EXPECT_THAT(md, HasSubstr("| `referee_flat` (referee) | clustering | 0 | 0 | 0 | 1 | 0 | n/a | "
                            "n/a | n/a |"));
  EXPECT_THAT(md, HasSubstr("| exp1 | 1001 | n/a | n/a | n/a | n/a | n/a | n/a |"));
  EXPECT_THAT(md, HasSubstr("No trial has referee figures at iteration 0"));
  EXPECT_THAT(md, HasSubstr("| Geometry: final global flatness [%] (referee) | n/a | 0 | n/a |"));
  // the own measure still works: geometry 1, clustering censored at 2
  EXPECT_THAT(md, HasSubstr("| `own_global` (own) | geometry | 1 | 1 | 1 |"));
  EXPECT_THAT(md, HasSubstr("| `own_global` (own) | clustering | >2 (c) | 1 | 0 |"));
  const json s = json::parse(Read(dir / "summary.json"));
  EXPECT_FALSE(s["trials"][0]["events"]["referee_global"]["available"].get<bool>());
  EXPECT_TRUE(s["trials"][0]["figures"]["referee_final_global"].is_null());
  EXPECT_EQ(s["per_method"]["geometry"]["events"]["referee_global"]["no_data"], 1);
  EXPECT_TRUE(s["event_comparisons"][0]["log_rank"]["p_value"].is_null());
  EXPECT_THAT(Read(dir / "rni.csv"),
              HasSubstr("exp1/geometry,exp1,1,geometry,ok,5,referee_flat,referee,0,,,\n"));
  EXPECT_THAT(Read(dir / "km_referee_global.svg"), Not(HasSubstr("<polyline")));
}

TEST(FlattenReportTest, ManyStatesGetSummaryColumnsAndPairedTests) {
  // 10 states: geometry reaches 50 % global at iter k (k = 1..10), clustering at k + 2; the cap
  // is 15. No censoring: the KM median is the sample median, geometry 5.5 (S = 0.5 exactly on
  // [5, 6) -> midpoint), clustering 7.5; RMST = mean(min(T, 15)) = 5.5 and 7.5.
  // Paired event times: d = -2 for all ten states: one tie group of 10, W+ = 0, W- = 55,
  // normal approx: sigma^2 = 10 * 11 * 21 / 24 - (1000 - 10) / 48 = 75.625, z = (0 - 27.5 +
  // 0.5) / 8.69626 = -3.10478, p = 2 Phi(-3.10478) = 0.001904.
  const fs::path dir = TestDir();
  std::string lines;
  for (int k = 1; k <= 10; ++k) {
    char name[32];
    std::snprintf(name, sizeof(name), "random-%04d", k);
    for (int method = 0; method < 2; ++method) {
      const int reach = k + 2 * method;
      std::vector<double> g;
      for (int i = 0; i <= reach; ++i) g.push_back(i < reach ? 40 : 60);
      lines += TrialLine(name, k, method == 0 ? "geometry" : "clustering", g, g, "no_wrinkle", 15) +
               "\n";
    }
  }
  Write(dir / "trials.jsonl", lines);
  FlattenReportOptions options;
  options.write_png = false;
  WriteFlattenReport(dir, options);
  const std::string md = Read(dir / "tables.md");
  // no per-state columns (the initial states still get one row each)
  EXPECT_THAT(md, Not(HasSubstr("| random-0001 | random-0002 |")));
  EXPECT_THAT(md, HasSubstr("| random-0001 | 1001 | 35.00 | 0.700 | 0.180 | 3 | 12.00 | no |"));
  EXPECT_THAT(md, HasSubstr("| `own_global` (own) | geometry | 10 | 10 | 0 | 0 | 0 | 5.5 ["));
  EXPECT_THAT(md, HasSubstr("| `own_global` (own) | clustering | 10 | 10 | 0 | 0 | 0 | 7.5 ["));
  EXPECT_THAT(md, HasSubstr("| `own_global` (own) | geometry | 10 | 10 | 0 | 0 | 0 | 5.5 [1, 8] | "
                            "5.50 ["));
  EXPECT_THAT(md, HasSubstr("| 10 | 0 | 0.0 | 55.0 | 0.0019 (normal approx.) | 10 | 0 | 0 | "
                            "1.0000 |"));
  EXPECT_THAT(md, HasSubstr("No `run.json` beside the records"));
  // figures in summary rows: n, mean, SD, median, t and bootstrap intervals
  EXPECT_THAT(md, HasSubstr("| best global flatness [%] (own) | geometry | 10 | 60.00 | 0.000 | "
                            "60.00 |"));
  const json summary = json::parse(Read(dir / "summary.json"));
  const json& p = summary["event_comparisons"][2]["wilcoxon_both_reached"];
  EXPECT_TRUE(p["ties"].get<bool>());
  EXPECT_NEAR(p["z"].get<double>(), -27.0 / std::sqrt(75.625), 1e-12);
  EXPECT_NEAR(p["p_value"].get<double>(), 0.001904, 2e-6);
  EXPECT_DOUBLE_EQ(
      summary["per_method"]["geometry"]["events"]["own_global"]["rmst"]["rmst"].get<double>(), 5.5);
  // 8 single panels and a mean panel
  const std::string curves = Read(dir / "flatness_curves.svg");
  EXPECT_THAT(curves, HasSubstr(">random-0008</text>"));
  EXPECT_THAT(curves, Not(HasSubstr(">random-0009</text>")));
  EXPECT_THAT(curves, HasSubstr(">mean of 10 states (ok trials)</text>"));
}

// Runs `body` with $PATH set to `path`, restoring it afterwards.
template <typename F>
void WithPath(const std::string& path, F body) {
  const char* old = std::getenv("PATH");
  const std::string saved = old ? old : "";
  setenv("PATH", path.c_str(), 1);
  body();
  setenv("PATH", saved.c_str(), 1);
}

TEST(FlattenReportTest, PngCopiesOnlyWhenRsvgConvertIsOnPath) {
  const fs::path dir = TestDir();
  Write(dir / "trials.jsonl", SmallRun());
  // no converter: SVGs only, and tables.md says so
  const fs::path empty_bin = dir / "empty_bin";
  fs::create_directories(empty_bin);
  WithPath(empty_bin.string(), [&] {
    const WrittenReport w = WriteFlattenReport(dir);
    EXPECT_FALSE(w.png_written);
    EXPECT_EQ(w.files.size(), 13u);
  });
  EXPECT_FALSE(fs::exists(dir / "quality.png"));
  EXPECT_THAT(Read(dir / "tables.md"),
              HasSubstr("PNG copies of the plots: not written (rsvg-convert, Debian package "
                        "librsvg2-bin, is not installed)"));
  // a stand-in converter called as `rsvg-convert -o OUT IN` (copies IN to OUT)
  const fs::path fake_bin = dir / "fake_bin";
  fs::create_directories(fake_bin);
  Write(fake_bin / "rsvg-convert", "#!/bin/sh\n[ \"$1\" = -o ] && cp \"$3\" \"$2\"\n");
  fs::permissions(fake_bin / "rsvg-convert", fs::perms::owner_all);
  WithPath(fake_bin.string() + ":/bin:/usr/bin", [&] {
    const WrittenReport w = WriteFlattenReport(dir);
    EXPECT_TRUE(w.png_written);
    EXPECT_EQ(w.files.size(), 20u);
  });
  EXPECT_EQ(Read(dir / "quality.png"), Read(dir / "quality.svg"));
  EXPECT_THAT(Read(dir / "tables.md"),
              HasSubstr("PNG copies of the plots written with rsvg-convert."));
  // a converter that fails: the report still completes and says why
  Write(fake_bin / "rsvg-convert", "#!/bin/sh\nexit 3\n");
  WithPath(fake_bin.string() + ":/bin:/usr/bin",
           [&] { EXPECT_FALSE(WriteFlattenReport(dir).png_written); });
  EXPECT_THAT(Read(dir / "tables.md"), HasSubstr("rsvg-convert failed on "));
}

TEST(FlattenReportTest, OneMethodAndInconsistentStateNames) {
  const fs::path dir = TestDir();
  // one method only: tables without comparisons
  Write(dir / "trials.jsonl",
        TrialLine("exp1", 1, "geometry", {20, 60}, {10, 100}, "no_wrinkle") + "\n" +
            TrialLine("exp2", 2, "geometry", {20, 40, 70}, {10, 30, 100}, "no_wrinkle") + "\n");
  FlattenReportOptions options;
  options.write_png = false;
  WriteFlattenReport(dir, options);
  const std::string md = Read(dir / "tables.md");
  EXPECT_THAT(md, HasSubstr("| `own_global` (own) | geometry | 1 | 2 | 2 | 2 | 1.5 [1, 2] |"));
  EXPECT_THAT(md, Not(HasSubstr("Paired Wilcoxon")));
  EXPECT_THAT(md, Not(HasSubstr("log-rank chi2")));
  // two different names for state 1
  Write(dir / "trials.jsonl",
        TrialLine("exp1", 1, "geometry", {20, 60}, {10, 100}, "no_wrinkle") + "\n" +
            TrialLine("expX", 1, "clustering", {20, 60}, {10, 100}, "no_wrinkle") + "\n");
  try {
    WriteFlattenReport(dir, options);
    FAIL() << "expected cb::Error";
  } catch (const cb::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("trials.jsonl:2: config_index 1 names both 'exp1' and 'expX'"));
  }
}

TEST(FlattenReportTest, OptionsAreValidated) {
  FlattenReportOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.ci_level = 1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "ci_level must be in (0, 1)");
  o = {};
  o.rni_threshold = 150;
  EXPECT_FALSE(o.IsValid(&why));
  o = {};
  o.flat_max_wrinkle_height = 0;
  EXPECT_FALSE(o.IsValid(&why));
  o = {};
  o.bootstrap_resamples = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THROW(WriteFlattenReport(fs::temp_directory_path() / "cb_no_such_run_dir_xyz"), cb::Error);
}

}  // namespace
}  // namespace cb::report
