// Grasp trial records through the trial runner's JSONL file and back (ReadGraspTrials), and the
// report's figures against hand counts.

#include "benchmarks/grasp/grasp_report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "benchmarks/grasp/grasp_record.h"
#include "benchmarks/runner/trial_runner.h"
#include "cell/error.h"

namespace cb::report {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path FreshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("cb_grasp_report_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A record as RunGraspTrial writes it (benchmarks/grasp/grasp_trial.cpp: one episode of the
// grasping policy, docs/trials_format.md), with `success_at` the 1-based successful attempt
// (0 = none within `max_attempts`).
bench::EpisodeRecord Episode(const std::string& item, const std::string& cat, int item_index,
                             int trial, int success_at, int max_attempts = 5) {
  using policies::HaltReason;
  bench::EpisodeRecord r;
  char id[64];
  std::snprintf(id, sizeof(id), "%s/%02d", item.c_str(), trial);
  r.suite = "grasp";
  r.trial_id = id;
  r.config = item;
  r.config_index = item_index;
  r.seed = 1000 + trial;
  r.policy = "grasping";
  r.trial = {{"item", item},     {"category", cat},       {"trial", trial},
             {"max_attempts", max_attempts}, {"success_height", 0.10}};
  r.wall_time_s = 2.0 + trial;
  auto step = [&](const std::string& name, int a) {
    bench::IterationRecord it;
    it.iter = static_cast<int>(r.iterations.size());
    it.decision.kind = name;
    it.decision.details = {{"step", name}, {"attempt", a}};
    bench::ActionRecord act;
    act.kind = "robot_motion";
    act.label = name;
    act.held = bench::HeldRecord{{a == success_at ? 9 : 0, 0}, {0.15, std::nan("")},
                                 {0.16, std::nan("")}};
    it.actions.push_back(act);
    return it;
  };
  const int n = success_at ? success_at : max_attempts;
  for (int a = 1; a <= n; ++a) {
    bench::IterationRecord plan = step("plan", a);
    plan.decision.kind = "approach";
    plan.decision.details["strategy"] = a % 2 ? "flatness" : "height";
    plan.decision.details["n_candidates"] = 12;
    plan.decision.details["planned"] = 2;
    plan.decision.details["arm"] = 0;
    plan.decision.details["skips"] = json::array(
        {{{"candidate", 3}, {"arm", 1}, {"reason", "before pose: unreachable: 1.52 m"}}});
    plan.perception = bench::PerceptionRecord{};
    plan.timings.capture_ms = 4.0 * a;
    plan.timings.parse_ms = 30.0;
    plan.timings.decide_ms = 2.0;
    r.iterations.push_back(plan);
    bench::IterationRecord close = step("close", a);
    close.judgement = {{"touch_after_close", a == success_at}};
    r.iterations.push_back(close);
    if (a == success_at) {
      bench::IterationRecord lift = step("lift", a);
      lift.judgement = {{"touch_after_hold", true}};
      r.iterations.push_back(lift);
    } else {
      r.iterations.push_back(step("retreat", a));
    }
  }
  bench::IterationRecord end;
  end.iter = static_cast<int>(r.iterations.size());
  end.decision.halt = success_at ? HaltReason::kSuccess : HaltReason::kMaxAttempts;
  r.iterations.push_back(end);
  r.halt = end.decision.halt;
  r.actions = static_cast<int>(r.iterations.size()) - 1;
  r.result = bench::GraspResult(r, 0.10);
  return r;
}

json Record(const std::string& item, const std::string& cat, int item_index, int trial,
            int success_at, int max_attempts = 5) {
  return bench::ToJson(Episode(item, cat, item_index, trial, success_at, max_attempts));
}

// Writes records through the trial runner (the suite's own path to trials.jsonl); one job
// throws, which the runner turns into a failed record.
fs::path WriteRun(const std::string& name, const std::vector<json>& records) {
  const fs::path dir = FreshDir(name);
  std::vector<bench::TrialJob> jobs;
  for (const json& r : records) {
    bench::TrialJob j;
    j.trial_id = r["trial_id"];
    j.run = [r] { return r; };
    jobs.push_back(j);
  }
  bench::TrialJob bad;
  bad.trial_id = "jeans-1/09";
  bench::EpisodeRecord failed = Episode("jeans-1", "jeans", 9, 9, 0);
  failed.iterations.clear();
  failed.status = "failed";
  failed.halt = policies::HaltReason::kError;
  bad.failure_fields = bench::ToJson(failed);
  bad.run = []() -> json { throw Error("drop: simulation failed: nan position"); };
  jobs.push_back(bad);
  bench::RunnerOptions o;
  o.jobs = 2;
  bench::RunTrials(jobs, (dir / "trials.jsonl").string(), o);
  std::ofstream(dir / "run.json") << json({{"suite", "grasp"},
                                           {"git_revision", "abc123"},
                                           {"date", "2026-01-01T00:00:00Z"},
                                           {"machine", "test"},
                                           {"options", {{"seed", 5}}}})
                                         .dump();
  return dir;
}

std::vector<json> Sample() {
  // tshirt-1: successes at 1, 1, 2, none; jeans-1: 1, 3.
  return {Record("tshirt-1", "tshirt", 0, 0, 1), Record("tshirt-1", "tshirt", 0, 1, 1),
          Record("tshirt-1", "tshirt", 0, 2, 2), Record("tshirt-1", "tshirt", 0, 3, 0),
          Record("jeans-1", "jeans", 9, 0, 1),   Record("jeans-1", "jeans", 9, 1, 3)};
}

TEST(GraspRecords, JsonlRoundTripThroughTheRunner) {
  const fs::path dir = WriteRun("roundtrip", Sample());
  const GraspTrials t = ReadGraspTrials(dir / "trials.jsonl");
  EXPECT_TRUE(t.warnings.empty());
  ASSERT_EQ(t.trials.size(), 7u);
  // sorted by (item_index, trial)
  EXPECT_EQ(t.trials[0].trial_id, "tshirt-1/00");
  EXPECT_EQ(t.trials[3].trial_id, "tshirt-1/03");
  EXPECT_EQ(t.trials[6].trial_id, "jeans-1/09");
  const GraspTrialRecord& r = t.trials[2];
  EXPECT_EQ(r.item, "tshirt-1");
  EXPECT_EQ(r.category, "tshirt");
  EXPECT_EQ(r.seed, 1002u);
  EXPECT_TRUE(r.success);
  EXPECT_FALSE(r.first_attempt_success);
  EXPECT_EQ(r.attempts_to_success, 2);
  ASSERT_EQ(r.attempts.size(), 2u);
  EXPECT_EQ(r.attempts[0].strategy, "flatness");
  EXPECT_EQ(r.attempts[1].strategy, "height");
  EXPECT_EQ(r.attempts[1].timings_ms.at("capture_ms"), 8.0);
  EXPECT_EQ(r.attempts[0].skip_reasons.at(0), "before pose: unreachable: 1.52 m");
  EXPECT_EQ(t.trials[6].status, "failed");
  EXPECT_EQ(t.trials[6].failure, "drop: simulation failed: nan position");
}

TEST(GraspRecords, CutLastLineIsSkippedDuplicatesKeepTheLater) {
  const fs::path dir = WriteRun("cut", Sample());
  json again = Record("tshirt-1", "tshirt", 0, 3, 4);  // a resumed retry succeeded at 4
  std::ofstream(dir / "trials.jsonl", std::ios::app) << again.dump() << "\n{\"trial_id\": \"x";
  const GraspTrials t = ReadGraspTrials(dir / "trials.jsonl");
  ASSERT_EQ(t.warnings.size(), 2u);
  EXPECT_NE(t.warnings[1].find("not valid JSON"), std::string::npos) << t.warnings[1];
  EXPECT_EQ(t.trials[3].attempts_to_success, 4);
}

TEST(GraspRecords, MissingFieldNamesLineAndField) {
  const fs::path dir = FreshDir("bad");
  json r = Record("tshirt-1", "tshirt", 0, 0, 1);
  r.erase("actions");
  std::ofstream(dir / "trials.jsonl") << r.dump() << "\n" << r.dump() << "\n";
  try {
    ReadGraspTrials(dir / "trials.jsonl");
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              (dir / "trials.jsonl").string() + ":1: field 'actions': missing");
  }
}

// k = 0: the Wilson interval is [0, (z^2/n) / (1 + z^2/n)]; k = n mirrors it.
TEST(GraspReport, WilsonIntervalEdges) {
  const double z = 1.959963984540054, q = z * z / 10;
  const Proportion p0 = WilsonProportion(0, 10);
  EXPECT_EQ(p0.low, 0.0);
  EXPECT_NEAR(p0.high, q / (1 + q), 1e-12);
  const Proportion p1 = WilsonProportion(10, 10);
  EXPECT_NEAR(p1.low, 1 - q / (1 + q), 1e-12);
  EXPECT_EQ(p1.high, 1.0);
  EXPECT_TRUE(std::isnan(WilsonProportion(0, 0).rate));
}

TEST(GraspReport, FiguresAgainstHandCounts) {
  const fs::path dir = WriteRun("figures", Sample());
  const GraspReport r = BuildGraspReport(ReadGraspTrials(dir / "trials.jsonl"), json::object());
  const auto& ts = r.per_item.at("tshirt-1");
  EXPECT_EQ(ts.n, 4);
  EXPECT_EQ(ts.first_attempt.k, 2);
  EXPECT_DOUBLE_EQ(ts.first_attempt.rate, 0.5);
  EXPECT_EQ(ts.success_within_cap.k, 3);
  EXPECT_DOUBLE_EQ(ts.mean_attempts, (1 + 1 + 2) / 3.0);
  EXPECT_EQ(ts.no_success, 1);
  const auto& je = r.per_category.at("jeans");
  EXPECT_EQ(je.n, 2);
  EXPECT_EQ(je.n_failed, 1);
  EXPECT_DOUBLE_EQ(je.mean_attempts, 2.0);
  // category order follows the thesis (t-shirts before jeans)
  ASSERT_EQ(r.categories, (std::vector<std::string>{"tshirt", "jeans"}));
  EXPECT_DOUBLE_EQ(r.category_mean_first_attempt, (0.5 + 0.5) / 2);
  EXPECT_DOUBLE_EQ(r.category_mean_attempts, (4.0 / 3 + 2.0) / 2);
  EXPECT_EQ(r.overall.attempts_histogram, (std::vector<int>{3, 1, 1, 0, 0}));
  // attempts executed per strategy: flatness on odd attempts, height on even
  // trials: 1,1,2,5(none),1,3 attempts -> flatness 1+1+1+3+1+2 = 9, height 0+0+1+2+0+1 = 4
  EXPECT_EQ(r.per_strategy.at("flatness").first, 9);
  EXPECT_EQ(r.per_strategy.at("height").first, 4);
  EXPECT_EQ(r.per_strategy.at("flatness").second, 4);  // successes at 1,1,1,3
  EXPECT_EQ(r.per_strategy.at("height").second, 1);
  EXPECT_EQ(r.refusal_classes.at("before pose: unreachable"), 13);
  EXPECT_DOUBLE_EQ(r.median_trial_wall_s, 3.0);  // ok walls 2, 3, 4, 5, 2, 3
}

TEST(GraspReport, RefusalClass) {
  EXPECT_EQ(RefusalClass("descent: waypoint 12: collision: left link_b vs table"),
            "descent: waypoint #");
  EXPECT_EQ(RefusalClass("excluded: 1.2 cm from a failed grasp"),
            "excluded: #.# cm from a failed grasp");
}

TEST(GraspReport, WritesEveryFileAndDispatches) {
  const fs::path dir = WriteRun("write", Sample());
  EXPECT_TRUE(IsGraspRun(dir));
  const WrittenGraspReport w = WriteGraspReport(dir, false);
  EXPECT_EQ(w.n_trials, 7);
  EXPECT_EQ(w.n_failed, 1);
  for (const char* f : {"tables.md", "summary.json", "trials.csv", "attempts.csv", "items.csv",
                        "success_per_category.svg", "attempts_histogram.svg"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  std::ifstream in(dir / "tables.md");
  const std::string md((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(md.find("| git revision | `abc123` |"), std::string::npos);
  EXPECT_NE(md.find("| categories (thesis) | 90.0% | 76.7% | 84.7% |"), std::string::npos) << md;
  EXPECT_NE(md.find("| categories (ours) | 50.0% | 50.0% | 50.0% |"), std::string::npos) << md;
  EXPECT_NE(md.find("drop: simulation failed: nan position"), std::string::npos);
  const json s = json::parse(std::ifstream(dir / "summary.json"));
  EXPECT_EQ(s["items"]["tshirt-1"]["first_attempt_successes"], 2);
  EXPECT_EQ(s["categories"]["jeans"]["thesis"]["mean_trials"], 1.27);
  // a flattening run is not taken for a grasp run
  const fs::path flat = FreshDir("flat");
  std::ofstream(flat / "run.json") << R"({"suite": "flatten8"})";
  EXPECT_FALSE(IsGraspRun(flat));
}

}  // namespace
}  // namespace cb::report
