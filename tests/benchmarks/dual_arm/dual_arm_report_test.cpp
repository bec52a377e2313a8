#include "benchmarks/dual_arm/dual_arm_report.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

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
  EXPECT_NE(text.find("0(0)+ (no_plan)"), std::string::npos);  // actions(dual actions)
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

}  // namespace
}  // namespace cb::bench
