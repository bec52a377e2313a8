#include "benchmarks/dual_arm/dual_arm_report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>

namespace cb::bench {
namespace {
namespace fs = std::filesystem;

// Two benchmark8 trials of exp1: r1 flattened by one dual-arm action whose grasps both held;
// r2 refused by the planner in the first decision (censored, no_plan). Built as the episode loop
// builds them and written by the one writer.
using policies::HaltReason;

EpisodeRecord Trial(const std::string& id, int repeat, HaltReason halt) {
  EpisodeRecord r;
  r.suite = "benchmark8";
  r.trial_id = id;
  r.config = "exp1";
  r.config_index = 1;
  r.policy = "dual-arm";
  r.halt = halt;
  r.trial = {{"group", "benchmark8"}, {"mode", "dual"}, {"repeat", repeat}, {"angle_deg", -45.0}};
  r.wall_time_s = 2.0;
  return r;
}

IterationRecord Seen(int iter, int wrinkles, double global) {
  IterationRecord it;
  it.iter = iter;
  PerceptionRecord p;
  p.wrinkle_count = wrinkles;
  p.global_flatness = global;
  it.perception = p;
  return it;
}

EpisodeRecord Trial1() {
  EpisodeRecord r = Trial("exp1/dual/r1", 1, HaltReason::kNoWrinkle);
  IterationRecord it0 = Seen(0, 1, 40.0);
  it0.decision = {"dual", HaltReason::kNone, "",
                  {{"kind", "dual"}, {"dual_planned", true}, {"arms", {0, 1}},
                   {"offsets_deg", {0.0, 10.0}}}};
  for (const char* label : {"dual_grasp", "dual_pull_release"}) {
    ActionRecord a;
    a.kind = "robot_motion";
    a.label = label;
    it0.actions.push_back(a);
  }
  it0.judgement = {{"grasp_success", true}};
  it0.timings.capture_ms = 10;
  it0.timings.parse_ms = 40;
  it0.timings.decide_ms = 50;
  it0.timings.act_ms = 900;
  IterationRecord it1 = Seen(1, 0, 90.0);
  it1.decision.halt = HaltReason::kNoWrinkle;
  r.iterations = {it0, it1};
  r.actions = 1;
  return r;
}

EpisodeRecord Trial2() {
  EpisodeRecord r = Trial("exp1/dual/r2", 2, HaltReason::kNoPlan);
  IterationRecord it0 = Seen(0, 1, 40.0);
  it0.decision = {"halt", HaltReason::kNoPlan, "nothing planable",
                  {{"kind", "halt"}, {"halt", "no_plan"}, {"dual_planned", false}}};
  r.iterations = {it0};
  return r;
}

TEST(DualArmReport, FiguresOfATrial) {
  const DualArmTrialFigures f = ComputeDualArmFigures(Trial1());
  EXPECT_TRUE(f.flattened);
  EXPECT_EQ(f.actions, 1);
  EXPECT_EQ(f.decisions, 1);
  EXPECT_EQ(f.dual_planned, 1);
  EXPECT_EQ(f.grasp_successes, 1);
  ASSERT_EQ(f.dual_iteration_ms.size(), 1u);
  EXPECT_DOUBLE_EQ(f.dual_iteration_ms[0], 1000.0);
  EXPECT_DOUBLE_EQ(f.final_global_flatness, 90.0);
  const DualArmTrialFigures g = ComputeDualArmFigures(Trial2());
  EXPECT_FALSE(g.flattened);
  EXPECT_EQ(g.no_plan, 1);
  EXPECT_EQ(g.actions, 0);
}

// Written by the one writer, read back by the report alone: RNI 1 over the flattened
// trial, one censored, dual-arm success 1 of 2 decisions, grasp success 1 of 1.
TEST(DualArmReport, RoundTripThroughTrialsJsonl) {
  const fs::path dir = fs::temp_directory_path() / "cb_dual_arm_report_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    std::ofstream out(dir / "trials.jsonl");
    out << ToJson(Trial1()).dump() << "\n" << ToJson(Trial2()).dump() << "\n" << R"({"trial_id": "exp2/du)";
  }
  std::ofstream(dir / "run.json") << R"({"suite": "benchmark8", "kind": "dual_arm"})";
  EXPECT_TRUE(IsDualArmRun(dir));
  const auto files = WriteDualArmReport(dir);
  EXPECT_GE(files.size(), 5u);
  std::ifstream in(dir / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  ASSERT_EQ(s["groups"].size(), 1u);
  const auto& g = s["groups"][0];
  EXPECT_EQ(g["trials"], 2);
  EXPECT_EQ(g["censored"], 1);
  EXPECT_DOUBLE_EQ(g["rni_mean"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(g["dual_success_rate"].get<double>(), 50.0);
  EXPECT_DOUBLE_EQ(g["grasp_success_rate"].get<double>(), 100.0);
  EXPECT_DOUBLE_EQ(s["timings"]["median_dual_iteration_ms"].get<double>(), 1000.0);
  ASSERT_EQ(s["warnings"].size(), 1u);  // the truncated last line
  std::ifstream md(dir / "tables.md");
  const std::string text((std::istreambuf_iterator<char>(md)), {});
  EXPECT_NE(text.find("Table 4.3"), std::string::npos);
  EXPECT_NE(text.find("0(0) (c: no_plan)"), std::string::npos);  // actions(dual actions), censored
  EXPECT_NE(text.find("85 %"), std::string::npos);  // the thesis beside ours
  fs::remove_all(dir);
}

TEST(DualArmReport, MalformedLineNamesFileAndLine) {
  const fs::path dir = fs::temp_directory_path() / "cb_dual_arm_report_bad";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "trials.jsonl") << "{oops\n" << ToJson(Trial1()).dump() << "\n";
  try {
    WriteDualArmReport(dir);
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_EQ(std::string(e.what()),
              (dir / "trials.jsonl").string() + ":1: malformed trial record (not valid JSON)");
  }
  fs::remove_all(dir);
}


// --- the referee beside the policy rule -------------------------------------------------------

RefereeFigures Ref(double coverage, double max_wrinkle_height, double layered = 0.0,
                   int layers = 1) {
  RefereeFigures f;
  f.coverage = coverage;
  f.projected_area = 0.2025 * coverage;
  f.layered_fraction = layered;
  f.max_layers = layers;
  f.max_wrinkle_height = max_wrinkle_height;
  f.wrinkled_fraction = max_wrinkle_height > 0.005 ? 0.05 : 0.0;
  f.global_instability = 0.1;
  f.global_percent = 90.0;
  return f;
}

// A trial as the loop records it: `acts` executed actions (iterations 0..acts-1, single or dual
// by `mode`), then an iteration `acts` that halts with `halt`; `refs[k]` is iteration k's referee
// (size acts + 1; nullopt: none, as in schema 2 records).
EpisodeRecord Synthetic(const std::string& suite, const std::string& group,
                        const std::string& mode, int index, int repeat, int acts, HaltReason halt,
                        const std::vector<std::optional<RefereeFigures>>& refs) {
  EpisodeRecord r;
  r.suite = suite;
  r.config = (group == "benchmark8" ? "exp" : group) + std::to_string(index);
  r.config_index = index;
  r.trial_id = r.config + "/" + mode + "/r" + std::to_string(repeat);
  r.policy = "dual-arm";
  r.halt = halt;
  r.max_iterations = 20;
  r.actions = acts;
  r.trial = {{"group", group}, {"mode", mode}, {"repeat", repeat}, {"angle_deg", 0.0}};
  for (int k = 0; k <= acts; ++k) {
    IterationRecord it = Seen(k, k < acts ? 1 : 0, 50.0 + k);
    if (k < static_cast<int>(refs.size())) it.referee = refs[k];
    if (k < acts) {
      it.decision = {mode, HaltReason::kNone, "", {{"kind", mode}, {"dual_planned", mode == "dual"}}};
      ActionRecord a;
      a.kind = "robot_motion";
      a.label = mode + "_grasp";
      it.actions.push_back(a);
      it.judgement = {{"grasp_success", true}};
    } else {
      it.decision.halt = halt;
      if (halt == HaltReason::kNoPlan)
        it.decision.details = {{"kind", "halt"}, {"halt", "no_plan"}, {"dual_planned", false}};
    }
    r.iterations.push_back(it);
  }
  return r;
}

// The same referee figures at every iteration but the last, which gets `last`.
std::vector<std::optional<RefereeFigures>> Refs(int acts, RefereeFigures before,
                                                RefereeFigures last) {
  std::vector<std::optional<RefereeFigures>> v(acts, before);
  v.push_back(last);
  return v;
}

std::vector<DualArmTrialFigures> FiguresOf(const std::vector<EpisodeRecord>& records) {
  std::vector<DualArmTrialFigures> f;
  for (const auto& r : records) f.push_back(ComputeDualArmFigures(r));
  return f;
}

const nlohmann::json& GroupOf(const nlohmann::json& s, const std::string& group,
                              const std::string& policy) {
  for (const auto& g : s["groups"])
    if (g["group"] == group && g["policy"] == policy) return g;
  throw std::runtime_error("no group " + group + " " + policy);
}

// The policy rule halted the trial (every perceived distance < 0.5 cm) on a cloth folded to 60 %
// of its area: flat by the policy rule, not by the referee, and listed as such.
TEST(DualArmReport, PolicyRuleFlatButFoldedIsNotRefereeFlat) {
  const EpisodeRecord folded = Synthetic("towels", "towel", "dual", 1, 1, 3, HaltReason::kFlat,
                                         Refs(3, Ref(0.8, 0.02, 0.1, 3), Ref(0.6, 0.002, 0.4, 2)));
  const DualArmTrialFigures f = ComputeDualArmFigures(folded);
  EXPECT_TRUE(f.flattened);  // policy rule
  EXPECT_FALSE(f.flattened_by_referee);
  EXPECT_TRUE(f.has_referee);
  EXPECT_DOUBLE_EQ(f.initial_coverage, 0.8);
  EXPECT_DOUBLE_EQ(f.final_coverage, 0.6);
  EXPECT_DOUBLE_EQ(f.final_layered_fraction, 0.4);
  EXPECT_DOUBLE_EQ(f.initial_max_wrinkle_height, 0.02);
  EXPECT_DOUBLE_EQ(f.final_max_wrinkle_height, 0.002);
  EXPECT_EQ(f.final_max_layers, 2);
  EXPECT_EQ(f.last_iter, 3);
  EXPECT_FALSE(f.referee_event);  // censored at its last iteration
  EXPECT_EQ(f.referee_rni, 3);

  const EpisodeRecord spread = Synthetic("towels", "towel", "dual", 2, 1, 2, HaltReason::kFlat,
                                         Refs(2, Ref(0.8, 0.02), Ref(0.95, 0.003)));
  const nlohmann::json s = DualArmSummary(FiguresOf({folded, spread}), {{"suite", "towels"}});
  const auto& g = GroupOf(s, "towel", "dual");
  EXPECT_EQ(g["flattened_policy_rule"]["successes"], 2);
  EXPECT_EQ(g["flattened_referee"]["successes"], 1);
  EXPECT_EQ(g["agreement"]["policy_rule_only"], 1);
  ASSERT_EQ(s["policy_flat_referee_not"].size(), 1u);
  EXPECT_EQ(s["policy_flat_referee_not"][0]["trial_id"], "towel1/dual/r1");
  EXPECT_EQ(s["policy_flat_referee_not"][0]["why_not_flat"], nlohmann::json({"coverage"}));
  const std::string md = DualArmTablesMarkdown(s, {{"suite", "towels"}});
  EXPECT_NE(md.find("| towel1/dual/r1 | towel | dual | 3 | 0.600 | 0.400 | 2 | 2.0 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("1 of the 2 trials"), std::string::npos);
  EXPECT_NE(md.find("3 (c)"), std::string::npos);  // its referee RNI, censored
}

// The thresholds (coverage >= 0.9, max wrinkle height < 5 mm) and records without a referee.
TEST(DualArmReport, RefereeThresholdsAndMissingReferee) {
  const RefereeFlatCriterion c;
  EXPECT_TRUE(c.Holds(Ref(0.9, 0.0049)));
  EXPECT_FALSE(c.Holds(Ref(0.9, 0.005)));   // 0.5 cm is not below 0.5 cm
  EXPECT_FALSE(c.Holds(Ref(0.899, 0.001)));
  EXPECT_FALSE(c.Holds(Ref(std::nan(""), 0.001)));
  // referee flat at iteration 1, then a further action: the referee RNI is 1 (an event)
  const EpisodeRecord early = Synthetic("towels", "towel", "dual", 1, 1, 2, HaltReason::kFlat,
                                        {Ref(0.8, 0.02), Ref(0.95, 0.004), Ref(0.97, 0.003)});
  const DualArmTrialFigures e = ComputeDualArmFigures(early);
  EXPECT_TRUE(e.referee_event);
  EXPECT_EQ(e.referee_rni, 1);
  EXPECT_TRUE(e.flattened_by_referee);
  // a schema-2 record: no referee anywhere
  const DualArmTrialFigures n =
      ComputeDualArmFigures(Synthetic("towels", "towel", "dual", 2, 1, 1, HaltReason::kFlat, {}));
  EXPECT_FALSE(n.has_referee);
  EXPECT_FALSE(n.flattened_by_referee);
  EXPECT_TRUE(std::isnan(n.final_coverage));
  EXPECT_TRUE(std::isnan(n.initial_max_wrinkle_height));
  EXPECT_EQ(n.referee_rni, -1);
  const nlohmann::json s = DualArmSummary({n}, {{"suite", "towels"}});
  const auto& g = GroupOf(s, "towel", "dual");
  EXPECT_EQ(g["flattened_referee"]["n"], 0);  // not counted as "not flat"
  EXPECT_TRUE(g["flattened_referee"]["rate"].is_null());
  EXPECT_EQ(g["flattened_policy_rule"]["n"], 1);
  EXPECT_EQ(g["rni_referee"]["n"], 0);
}

// Ten towels, one trial per towel and policy: dual flat by the referee on towels 1-7, single on
// 1-3. Wilson intervals over the trials (7/10: [0.3968, 0.8922]; 3/10: [0.1078, 0.6032]),
// McNemar with 4 discordant pairs all for dual (p = 2 / 2^4 = 0.125), paired Wilcoxon on final
// coverage (dual - single = 0.005 k, all positive, exact p = 2 / 2^10).
TEST(DualArmReport, WilsonIntervalsAndPairedTestsInSummary) {
  std::vector<EpisodeRecord> r;
  for (int k = 1; k <= 10; ++k) {
    r.push_back(Synthetic("towels", "towel", "dual", k, 1, 3, HaltReason::kFlat,
                          Refs(3, Ref(0.8, 0.02), Ref(0.90 + 0.01 * k, k <= 7 ? 0.003 : 0.008))));
    r.push_back(Synthetic("towels", "towel", "single", k, 1, 8, HaltReason::kFlat,
                          Refs(8, Ref(0.8, 0.02), Ref(0.90 + 0.005 * k, k <= 3 ? 0.004 : 0.008))));
  }
  const nlohmann::json s = DualArmSummary(FiguresOf(r), {{"suite", "towels"}});
  const auto& d = GroupOf(s, "towel", "dual")["flattened_referee"];
  EXPECT_EQ(d["unit"], "trial");
  EXPECT_EQ(d["successes"], 7);
  EXPECT_EQ(d["n"], 10);
  EXPECT_EQ(d["method"], "wilson_trials");
  EXPECT_NEAR(d["rate"].get<double>(), 0.7, 1e-12);
  EXPECT_NEAR(d["ci_low"].get<double>(), 0.39678, 1e-4);
  EXPECT_NEAR(d["ci_high"].get<double>(), 0.89221, 1e-4);
  const auto& sg = GroupOf(s, "towel", "single")["flattened_referee"];
  EXPECT_NEAR(sg["ci_low"].get<double>(), 0.10779, 1e-4);
  EXPECT_NEAR(sg["ci_high"].get<double>(), 0.60322, 1e-4);
  const auto& pr = GroupOf(s, "towel", "dual")["flattened_policy_rule"];
  EXPECT_EQ(pr["successes"], 10);
  EXPECT_NEAR(pr["ci_low"].get<double>(), 0.72246, 1e-4);  // Wilson 10/10
  EXPECT_DOUBLE_EQ(pr["ci_high"].get<double>(), 1.0);
  // final referee coverage: mean and t interval, n = 10
  const auto& cov = GroupOf(s, "towel", "dual")["final_referee"]["coverage"];
  EXPECT_EQ(cov["n"], 10);
  EXPECT_TRUE(cov["ci_low"].is_number());
  ASSERT_EQ(s["comparisons"].size(), 1u);
  const auto& c = s["comparisons"][0];
  EXPECT_EQ(c["pairs"], 10);
  EXPECT_EQ(c["flattened_referee"]["test"], "mcnemar_exact");
  EXPECT_EQ(c["flattened_referee"]["a_only"], 4);
  EXPECT_EQ(c["flattened_referee"]["b_only"], 0);
  EXPECT_NEAR(c["flattened_referee"]["p_value"].get<double>(), 0.125, 1e-9);
  EXPECT_EQ(c["final_coverage"]["test"], "wilcoxon_signed_rank");
  EXPECT_TRUE(c["final_coverage"]["exact"].get<bool>());
  EXPECT_NEAR(c["final_coverage"]["p_value"].get<double>(), 2.0 / 1024, 1e-9);
  EXPECT_EQ(c["rni_policy_rule"]["test"], "log_rank");
  EXPECT_LT(c["rni_policy_rule"]["p_value"].get<double>(), 0.001);
  const std::string md = DualArmTablesMarkdown(s, {{"suite", "towels"}});
  EXPECT_NE(md.find("7/10 = 70 % [40, 89]"), std::string::npos) << md;
  EXPECT_NE(md.find("3/10 = 30 % [11, 60]"), std::string::npos);
  EXPECT_NE(md.find("McNemar exact: both 3, dual only 4, single only 0, neither 3"),
            std::string::npos);
  EXPECT_NE(md.find("4.7 (SD 0.95), n = 10"), std::string::npos);  // the thesis beside ours
}

// benchmark8-style: 8 states x 5 repeats. States 1-6 flat by both rules (RNI 1, the fifth
// repeat 2), state 7 flat by the policy rule but folded (coverage 0.6), state 8 refused by the
// planner at once (censored no_plan, coverage 0.7). Every interval is over the 8 states:
// Wilson 6/8 = [0.4093, 0.9285] for the referee (40 trials would give 30/40 = [0.5981, 0.8581]),
// coverage t interval over the 8 state means; within-state spread from the repeats.
TEST(DualArmReport, RepeatsGiveEffectiveNOfStates) {
  const std::vector<double> base = {0.92, 0.93, 0.94, 0.95, 0.96, 0.97, 0.60, 0.70};
  const std::vector<double> jitter = {-0.002, -0.001, 0.0, 0.001, 0.002};
  std::vector<EpisodeRecord> r;
  for (int k = 1; k <= 8; ++k)
    for (int rep = 1; rep <= 5; ++rep) {
      const double cov = base[k - 1] + jitter[rep - 1];
      if (k == 8)
        r.push_back(Synthetic("benchmark8", "benchmark8", "dual", k, rep, 0, HaltReason::kNoPlan,
                              {Ref(cov, 0.03)}));
      else {
        const int acts = rep == 5 ? 2 : 1;
        r.push_back(Synthetic("benchmark8", "benchmark8", "dual", k, rep, acts,
                              HaltReason::kNoWrinkle,
                              Refs(acts, Ref(0.9, 0.03), Ref(cov, k == 7 ? 0.002 : 0.003))));
      }
    }
  const nlohmann::json s = DualArmSummary(FiguresOf(r), {{"suite", "benchmark8"}});
  const auto& g = GroupOf(s, "benchmark8", "dual");
  EXPECT_EQ(g["trials"], 40);
  EXPECT_EQ(g["n_states"], 8);
  EXPECT_EQ(g["effective_n"], 8);
  EXPECT_EQ(g["unit"], "state");
  const auto& ref = g["flattened_referee"];
  EXPECT_EQ(ref["successes"], 30);
  EXPECT_EQ(ref["n"], 40);
  EXPECT_EQ(ref["effective_n"], 8);
  EXPECT_EQ(ref["method"], "wilson_states");
  EXPECT_NEAR(ref["rate"].get<double>(), 0.75, 1e-12);
  EXPECT_NEAR(ref["ci_low"].get<double>(), 0.40928, 1e-4);
  EXPECT_NEAR(ref["ci_high"].get<double>(), 0.92852, 1e-4);
  EXPECT_NEAR(g["flattened_policy_rule"]["ci_low"].get<double>(), 0.52911, 1e-4);  // 7 of 8
  const auto& cov = g["final_referee"]["coverage"];
  EXPECT_EQ(cov["n"], 8);
  EXPECT_EQ(cov["n_trials"], 40);
  EXPECT_NEAR(cov["mean"].get<double>(), 0.87125, 1e-9);
  EXPECT_NEAR(cov["ci_low"].get<double>(), 0.75417, 1e-4);  // t_{0.975,7} over the 8 means
  EXPECT_NEAR(cov["ci_high"].get<double>(), 0.98833, 1e-4);
  const auto& sp = g["within_state_spread"];
  EXPECT_NEAR(sp["final_coverage"]["within_state_sd"].get<double>(), 0.0015811, 1e-6);
  EXPECT_EQ(sp["final_coverage"]["within_df"], 32);
  EXPECT_NEAR(sp["final_coverage"]["between_state_sd"].get<double>(), 0.14004, 1e-4);
  EXPECT_NEAR(sp["rni_policy_rule"]["within_state_sd"].get<double>(), 0.44721, 1e-4);
  EXPECT_NEAR(sp["rni_policy_rule"]["between_state_sd"].get<double>(), 0.0, 1e-12);
  EXPECT_EQ(sp["rni_policy_rule"]["n_states"], 7);
  EXPECT_EQ(sp["rni_policy_rule"]["states_left_out"], 1);  // state 8: censored repeats
  // RNI: the median without an interval (repeats), the restricted mean over the state means
  const auto& rni = g["rni_policy_rule"];
  EXPECT_EQ(rni["unit"], "state");
  EXPECT_TRUE(rni["median_ci_low"].is_null());
  EXPECT_EQ(rni["rmst_n"], 8);
  EXPECT_EQ(rni["censored"], 5);
  EXPECT_EQ(rni["censored_by"]["no_plan"], 5);
  // state 8 never flat: its restricted mean is the cap (held, flagged), states 1-7: 1.2
  EXPECT_NEAR(rni["rmst"].get<double>(), (7 * 1.2 + 20.0) / 8, 1e-9);
  EXPECT_TRUE(rni["extrapolated"].get<bool>());
  EXPECT_EQ(s["policy_flat_referee_not"].size(), 5u);  // state 7's repeats
  const std::string md = DualArmTablesMarkdown(s, {{"suite", "benchmark8"}});
  EXPECT_NE(md.find("effective n = 8 states, not 40 trials"), std::string::npos) << md;
  EXPECT_NE(md.find("75 % [41, 93] over n = 8 states (30/40 trials)"), std::string::npos);
  EXPECT_NE(md.find("0(0) (c: no_plan)"), std::string::npos);
}

// Three towels: flat by the policy rule at 2, refused by the planner at 3 (censored), flat at 6.
// Kaplan-Meier: S = 2/3 from 2, 0 from 6; restricted mean to 20 = 2 + 4 (2/3) = 4.667, not the
// mean of 2, 3, 6 (3.667) nor of the flattened 2 and 6 (4); the censored 3 is never printed as
// an RNI.
TEST(DualArmReport, CensoredRniStaysCensored) {
  std::vector<EpisodeRecord> r = {
      Synthetic("towels", "towel", "dual", 1, 1, 2, HaltReason::kFlat, Refs(2, Ref(0.8, 0.02), Ref(0.95, 0.003))),
      Synthetic("towels", "towel", "dual", 2, 1, 3, HaltReason::kNoPlan, Refs(3, Ref(0.8, 0.02), Ref(0.85, 0.02))),
      Synthetic("towels", "towel", "dual", 3, 1, 6, HaltReason::kFlat, Refs(6, Ref(0.8, 0.02), Ref(0.95, 0.008)))};
  const std::vector<DualArmTrialFigures> f = FiguresOf(r);
  EXPECT_FALSE(f[1].flattened);
  EXPECT_EQ(f[1].last_iter, 3);
  const nlohmann::json s = DualArmSummary(f, {{"suite", "towels"}});
  const auto& g = GroupOf(s, "towel", "dual");
  const auto& rni = g["rni_policy_rule"];
  EXPECT_EQ(rni["n"], 3);
  EXPECT_EQ(rni["events"], 2);
  EXPECT_EQ(rni["censored"], 1);
  EXPECT_EQ(rni["censored_by"]["no_plan"], 1);
  EXPECT_NEAR(rni["rmst"].get<double>(), 2.0 + 4.0 * 2.0 / 3.0, 1e-9);
  EXPECT_DOUBLE_EQ(rni["median"].get<double>(), 6.0);
  EXPECT_DOUBLE_EQ(rni["event_times_mean"].get<double>(), 4.0);  // labelled conditional
  EXPECT_EQ(rni["event_times_n"], 2);
  for (const auto& e : g["states"])
    for (const auto& t : e["trials"])
      if (t["trial_id"] == "towel2/dual/r1") {
        EXPECT_FALSE(t["flattened_policy_rule"].get<bool>());
      }
  // the referee: flat only towel 1 (at 2); towel 3 ends 8 mm high: censored at 6
  EXPECT_EQ(g["rni_referee"]["events"], 1);
  EXPECT_EQ(g["rni_referee"]["censored"], 2);
  const std::string md = DualArmTablesMarkdown(s, {{"suite", "towels"}});
  EXPECT_NE(md.find("| Dual-arm, ours | 2(2) | 3(3) (c: no_plan) | 6(6) | 4.00 (n = 2 of 3) |"),
            std::string::npos)
      << md;
  EXPECT_EQ(md.find("3.67"), std::string::npos);  // no mean that counts the censored 3
  EXPECT_NE(md.find("4.67 ["), std::string::npos);
}

}  // namespace
}  // namespace cb::bench
