#include "benchmarks/dual_arm/dual_arm_report.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace cb::bench {
namespace {
namespace fs = std::filesystem;

// Two benchmark8 trials of exp1: r1 flattened by one dual-arm action whose grasps both held;
// r2 refused by the planner in the first decision (censored, no_plan).
nlohmann::json Trial1() {
  nlohmann::json it0 = {{"iter", 0},
                        {"wrinkle_count", 1},
                        {"global_flatness", 40.0},
                        {"decision", {{"kind", "dual"}, {"dual_planned", true}, {"arms", {0, 1}},
                                      {"offsets_deg", {0.0, 10.0}}}},
                        {"motions", {{{"label", "dual_grasp"}, {"status", "ok"}},
                                     {{"label", "dual_pull_release"}, {"status", "ok"}}}},
                        {"grasp_success", true},
                        {"timings_ms", {{"capture", 10}, {"parse", 40}, {"decide", 50}, {"act", 900}}}};
  nlohmann::json it1 = {{"iter", 1}, {"wrinkle_count", 0}, {"global_flatness", 90.0}};
  return {{"suite", "benchmark8"}, {"trial_id", "exp1/dual/r1"}, {"config", "exp1"},
          {"config_index", 1},     {"group", "benchmark8"},     {"policy", "dual"},
          {"repeat", 1},           {"angle_deg", -45.0},        {"status", "ok"},
          {"failure", ""},         {"halt", "no_wrinkle"},      {"iterations", {it0, it1}},
          {"wall_time_s", 2.0}};
}
nlohmann::json Trial2() {
  nlohmann::json it0 = {{"iter", 0},
                        {"wrinkle_count", 1},
                        {"decision", {{"kind", "halt"}, {"halt", "no_plan"},
                                      {"dual_planned", false}}}};
  return {{"suite", "benchmark8"}, {"trial_id", "exp1/dual/r2"}, {"config", "exp1"},
          {"config_index", 1},     {"group", "benchmark8"},     {"policy", "dual"},
          {"repeat", 2},           {"angle_deg", -45.0},        {"status", "ok"},
          {"failure", ""},         {"halt", "no_plan"},         {"iterations", {it0}},
          {"wall_time_s", 1.0}};
}

TEST(DualArmReport, FiguresOfATrial) {
  const DualArmTrialFigures f = ComputeDualArmFigures(Trial1(), "t");
  EXPECT_TRUE(f.flattened);
  EXPECT_EQ(f.actions, 1);
  EXPECT_EQ(f.decisions, 1);
  EXPECT_EQ(f.dual_planned, 1);
  EXPECT_EQ(f.grasp_successes, 1);
  ASSERT_EQ(f.dual_iteration_ms.size(), 1u);
  EXPECT_DOUBLE_EQ(f.dual_iteration_ms[0], 1000.0);
  EXPECT_DOUBLE_EQ(f.final_global_flatness, 90.0);
  const DualArmTrialFigures g = ComputeDualArmFigures(Trial2(), "t");
  EXPECT_FALSE(g.flattened);
  EXPECT_EQ(g.no_plan, 1);
  EXPECT_EQ(g.actions, 0);
  nlohmann::json bad = Trial1();
  bad.erase("status");
  EXPECT_THROW(
      {
        try {
          ComputeDualArmFigures(bad, "f.jsonl:3");
        } catch (const std::exception& e) {
          EXPECT_STREQ(e.what(), "f.jsonl:3: field 'status': missing or not a string");
          throw;
        }
      },
      std::exception);
}

// Written as the loop writes them, read back by the report alone: RNI 1 over the flattened
// trial, one censored, dual-arm success 1 of 2 decisions, grasp success 1 of 1.
TEST(DualArmReport, RoundTripThroughTrialsJsonl) {
  const fs::path dir = fs::temp_directory_path() / "cb_dual_arm_report_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    std::ofstream out(dir / "trials.jsonl");
    out << Trial1().dump() << "\n" << Trial2().dump() << "\n" << R"({"trial_id": "exp2/du)";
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
  std::ofstream(dir / "trials.jsonl") << "{oops\n" << Trial1().dump() << "\n";
  try {
    ReadDualArmTrials(dir / "trials.jsonl");
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "trials.jsonl").string() + ":1: not valid JSON");
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cb::bench
