// The one trial-record writer and reader: round trips, NaN as null, strict errors naming the
// field, the file reader's torn-line and duplicate rules, and the timing-free comparison.

#include "benchmarks/episode/episode_record.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "cell/error.h"

namespace cb::bench {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;
using policies::HaltReason;

EpisodeRecord ARecord() {
  EpisodeRecord r;
  r.suite = "flatten8";
  r.trial_id = "exp3/geometry";
  r.config = "exp3";
  r.config_index = 3;
  r.seed = 18446744073709551615ull;  // seeds are unsigned 64-bit
  r.method = "geometry";
  r.policy = "single-arm-pull";
  r.cell = "sim";
  r.halt = HaltReason::kNoWrinkle;
  r.halt_why = "no wrinkle detected";
  r.max_iterations = 30;
  r.actions = 1;
  IterationRecord a;
  a.iter = 0;
  PerceptionRecord p;
  p.wrinkle_count = 2;
  p.global_flatness = 41.5;
  p.local_flatness = std::nan("");  // undefined: written as null
  p.coverage = 0.75;
  p.border_pixels = 3;
  a.perception = p;
  a.decision = {"pull", HaltReason::kNone, "", {{"wrinkle_score", 8.5}}};
  ActionRecord act;
  act.kind = "robot_motion";
  act.label = "grasp";
  act.params = {{"hold_time", 0.2}};
  act.outcome.touch = {true, false};
  act.outcome.settled = true;
  act.outcome.action_time = 2.5;
  act.held = HeldRecord{{4, 0}, {0.12, std::nan("")}, {0.13, std::nan("")}};
  a.actions.push_back(act);
  a.judgement = {{"grasp_success", true}};
  a.timings.capture_ms = 3;
  a.timings.stages_ms = {{"surface", 12.5}};
  a.timings.actions_ms = {40};
  IterationRecord b;
  b.iter = 1;
  b.decision.halt = HaltReason::kNoWrinkle;
  r.iterations = {a, b};
  r.trial = {{"drops", 3}};
  r.result = {{"flattened", true}};
  r.sim_time_s = 12.25;
  r.wall_time_s = 7.5;
  return r;
}

TEST(EpisodeRecordTest, RoundTripsThroughTheOneWriterAndReader) {
  const EpisodeRecord r = ARecord();
  const json j = ToJson(r);
  EXPECT_EQ(j["schema"], kEpisodeSchema);
  EXPECT_TRUE(j["iterations"][0]["perception"]["local_flatness"].is_null());
  EXPECT_TRUE(j["iterations"][1]["perception"].is_null());
  EXPECT_EQ(j["halt"], "no_wrinkle");
  const EpisodeRecord back = EpisodeFromJson(json::parse(j.dump()), "t");
  EXPECT_EQ(ToJson(back), j);
  EXPECT_EQ(back.seed, 18446744073709551615ull);
  EXPECT_TRUE(std::isnan(back.iterations[0].perception->local_flatness));
  EXPECT_FALSE(back.iterations[1].perception.has_value());
  EXPECT_EQ(back.iterations[0].actions[0].held->held_nodes, (std::vector<int>{4, 0}));
  EXPECT_EQ(back.iterations[0].actions[0].outcome.touch, (std::vector<bool>{true, false}));
  EXPECT_DOUBLE_EQ(back.wall_time_s, 7.5);
}

std::string ErrorOf(const json& j) {
  try {
    EpisodeFromJson(j, "f.jsonl:4");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// Friction-limited grasps (cell/outcome.h): slipped nodes and a lost grasp are written only when
// they happened, so records of rigid grasps keep their old form; both read back.
TEST(EpisodeRecordTest, SlipsAreWrittenOnlyWhenTheyHappenedAndReadBack) {
  EpisodeRecord r = ARecord();
  json j = ToJson(r);
  const json& o = j["iterations"][0]["actions"][0]["outcome"];
  EXPECT_FALSE(o.contains("slipped_nodes"));
  EXPECT_FALSE(o.contains("grasp_lost"));
  r.iterations[0].actions[0].outcome.slipped_nodes = 5;
  r.iterations[0].actions[0].outcome.grasp_lost = true;
  j = ToJson(r);
  EXPECT_EQ(j["iterations"][0]["actions"][0]["outcome"]["slipped_nodes"], 5);
  EXPECT_EQ(j["iterations"][0]["actions"][0]["outcome"]["grasp_lost"], true);
  const EpisodeRecord back = EpisodeFromJson(json::parse(j.dump()), "t");
  EXPECT_EQ(back.iterations[0].actions[0].outcome.slipped_nodes, 5);
  EXPECT_TRUE(back.iterations[0].actions[0].outcome.grasp_lost);
  EXPECT_EQ(ToJson(back), j);
  j["iterations"][0]["actions"][0]["outcome"]["slipped_nodes"] = -1;
  EXPECT_THROW(EpisodeFromJson(j, "t"), Error);
}

TEST(EpisodeRecordTest, TheReaderNamesTheFieldThatIsWrong) {
  json j = ToJson(ARecord());
  j["schema"] = 1;
  EXPECT_EQ(ErrorOf(j),
            "f.jsonl:4: field 'schema': version 1, this reader reads 2 to 3 (docs/trials_format.md)");
  j = ToJson(ARecord());
  j.erase("trial_id");
  EXPECT_EQ(ErrorOf(j), "f.jsonl:4: field 'trial_id': missing");
  j = ToJson(ARecord());
  j["halt"] = "tired";
  EXPECT_THAT(ErrorOf(j), HasSubstr("f.jsonl:4: field 'halt': unknown halt reason 'tired'"));
  j = ToJson(ARecord());
  j["iterations"][1]["iter"] = 5;
  EXPECT_EQ(ErrorOf(j), "f.jsonl:4: field 'iterations': iteration 1 has iter 5");
  j = ToJson(ARecord());
  j["iterations"][0]["actions"][0]["outcome"]["status"] = "maybe";
  EXPECT_EQ(ErrorOf(j),
            "f.jsonl:4: iteration 0: action 0: outcome: field 'status': expected ok, refused or "
            "failed, got 'maybe'");
  j = ToJson(ARecord());
  j["seed"] = -1;
  EXPECT_THAT(ErrorOf(j), HasSubstr("field 'seed': expected a non-negative integer"));
  EXPECT_EQ(ErrorOf(json::array()), "f.jsonl:4: not a JSON object");
}

TEST(EpisodeRecordTest, EveryHaltReasonHasAStableNameThatReadsBack) {
  for (int k = 0; k <= static_cast<int>(HaltReason::kMaxAttempts); ++k) {
    const auto h = static_cast<HaltReason>(k);
    EXPECT_EQ(policies::HaltFromName(policies::HaltName(h)), h) << k;
  }
  EXPECT_STREQ(policies::HaltName(HaltReason::kOutOfView), "out_of_view");
  EXPECT_STREQ(policies::HaltName(HaltReason::kNone), "");
}

fs::path TestFile(const std::string& text) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::temp_directory_path() / "cb_episode_record_test" / info->name();
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "trials.jsonl") << text;
  return dir / "trials.jsonl";
}

TEST(EpisodeRecordTest, TheFileReaderSkipsATornLastLineAndKeepsTheLaterDuplicate) {
  EpisodeRecord a = ARecord(), b = ARecord();
  b.trial_id = "exp1/geometry";
  const std::string la = ToJson(a).dump(), lb = ToJson(b).dump();
  a.actions = 7;  // a retried trial
  const std::string la2 = ToJson(a).dump();
  const fs::path f = TestFile(la + "\n\n" + lb + "\n" + la2 + "\n" + lb.substr(0, 40));
  const EpisodesFile file = ReadEpisodesJsonl(f);
  ASSERT_EQ(file.trials.size(), 2u);
  EXPECT_EQ(file.trials[0].trial_id, "exp1/geometry");  // sorted by id
  EXPECT_EQ(file.trials[1].actions, 7);
  EXPECT_EQ(file.trials[1].line, 4);
  ASSERT_EQ(file.warnings.size(), 2u);
  EXPECT_THAT(file.warnings[0], HasSubstr("lines 1 and 4: the later one is used"));
  EXPECT_THAT(file.warnings[1], HasSubstr(":5: last line is not valid JSON (a write cut short?), skipped"));
}

TEST(EpisodeRecordTest, ATornLineInTheMiddleIsAnError) {
  const std::string l = ToJson(ARecord()).dump();
  const fs::path f = TestFile(l.substr(0, 30) + "\n" + l + "\n");
  try {
    ReadEpisodesJsonl(f);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), f.string() + ":1: malformed trial record (not valid JSON)");
  }
  EXPECT_THROW(ReadEpisodesJsonl(f.parent_path() / "absent.jsonl"), Error);
}

TEST(EpisodeRecordTest, ComparisonIgnoresTimingsAndNamesTheFirstDifference) {
  const json a = ToJson(ARecord());
  json b = a;
  b["timings"]["wall_time_s"] = 99.0;
  b["iterations"][0]["timings"]["capture_ms"] = 1234.0;
  EXPECT_EQ(FirstDifference(a, b), "");
  b["iterations"][0]["perception"]["coverage"] = 0.75 * (1 + 1e-12);  // rounding noise
  EXPECT_EQ(FirstDifference(a, b), "");
  b["iterations"][0]["perception"]["coverage"] = 0.76;
  EXPECT_EQ(FirstDifference(a, b), "/iterations/0/perception/coverage: 0.75 vs 0.76");
  b = a;
  b["halt"] = "flat";
  EXPECT_EQ(FirstDifference(a, b), "/halt: \"no_wrinkle\" vs \"flat\"");
  b = a;
  b["iterations"].erase(1);
  EXPECT_EQ(FirstDifference(a, b), "/iterations: 2 vs 1 entries");
}

}  // namespace
}  // namespace cb::bench
