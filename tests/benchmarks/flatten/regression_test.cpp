#include "benchmarks/flatten/regression.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "benchmarks/flatten/flatten_suite.h"
#include "cell/error.h"

namespace cb::bench {
namespace {

namespace fs = std::filesystem;

// A trial whose global flatness follows `curve` (one value per iteration), as the one writer
// writes it.
nlohmann::json Trial(const std::string& config, const std::vector<double>& curve) {
  EpisodeRecord r;
  r.suite = "flatten8";
  r.trial_id = config + "/geometry";
  r.config = config;
  r.config_index = 1;
  r.seed = 1;
  r.method = "geometry";
  r.halt = policies::HaltReason::kMaxIterations;
  r.max_iterations = 8;
  r.trial = {{"flatness_target", 100.0}};
  for (size_t i = 0; i < curve.size(); ++i) {
    IterationRecord it;
    it.iter = static_cast<int>(i);
    PerceptionRecord p;
    p.global_flatness_raw = 1.0;
    p.global_flatness = curve[i];
    p.local_flatness_raw = 5.0;
    p.local_flatness = 50.0;
    p.coverage = 0.9;
    p.wrinkle_count = 1;
    it.perception = p;
    r.iterations.push_back(it);
  }
  return ToJson(r);
}

class RegressionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("cb_regress_" + std::string(
                                ::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  void WriteRun(const std::vector<nlohmann::json>& trials) {
    std::ofstream out(dir_ / "trials.jsonl");
    for (const auto& t : trials) out << t.dump() << "\n";
  }
  fs::path dir_;
};

TEST_F(RegressionTest, SameRunPassesAWorseOneFailsAndNamesTheState) {
  // exp1 reaches 50 % at iter 3 and ends at 70 %; exp5 reaches 50 % at iter 2, ends at 80 %.
  WriteRun({Trial("exp1", {20, 30, 45, 55, 60, 70}), Trial("exp5", {30, 40, 60, 80})});
  const nlohmann::json base = MakeRegressionBaseline(dir_.string(), {5.0, 2});
  EXPECT_EQ(base["trials"]["exp1/geometry"]["rni_global"], 3);
  EXPECT_DOUBLE_EQ(base["trials"]["exp5/geometry"]["final_global"].get<double>(), 80.0);
  const std::string base_path = (dir_ / "baseline.json").string();
  std::ofstream(base_path) << base.dump();

  auto checks = CompareWithBaseline(dir_.string(), base_path);
  ASSERT_EQ(checks.size(), 2u);
  EXPECT_FALSE(checks[0].regressed);
  EXPECT_FALSE(checks[1].regressed);

  // exp5 now ends 6 points lower (beyond the 5-point tolerance); exp1 needs 2 more iterations
  // (within the tolerance of 2) and ends 2 points lower (within 5).
  WriteRun({Trial("exp1", {20, 30, 45, 48, 49, 68}), Trial("exp5", {30, 40, 60, 74})});
  checks = CompareWithBaseline(dir_.string(), base_path);
  EXPECT_FALSE(checks[0].regressed) << checks[0].message;
  EXPECT_TRUE(checks[1].regressed);
  EXPECT_NE(checks[1].message.find("exp5/geometry: final global flatness 74.0 %"),
            std::string::npos)
      << checks[1].message;
  EXPECT_NE(checks[1].message.find("FINAL GLOBAL FLATNESS REGRESSED"), std::string::npos);
}

TEST_F(RegressionTest, MissingOrFailedTrialsRegress) {
  WriteRun({Trial("exp1", {20, 60}), Trial("exp5", {30, 60})});
  const std::string base_path = (dir_ / "baseline.json").string();
  std::ofstream(base_path) << MakeRegressionBaseline(dir_.string(), {}).dump();
  nlohmann::json failed = Trial("exp1", {20});
  failed["status"] = "failed";
  failed["failure"] = "cloth left the table";
  WriteRun({failed});
  const auto checks = CompareWithBaseline(dir_.string(), base_path);
  ASSERT_EQ(checks.size(), 2u);
  EXPECT_TRUE(checks[0].regressed);
  EXPECT_EQ(checks[0].message, "exp1/geometry: failed: cloth left the table");
  EXPECT_TRUE(checks[1].regressed);
  EXPECT_EQ(checks[1].message, "exp5/geometry: missing from the run");
}

TEST_F(RegressionTest, MalformedBaselineIsNamed) {
  WriteRun({Trial("exp1", {20, 60})});
  const std::string base_path = (dir_ / "bad.json").string();
  std::ofstream(base_path) << "{\"trials\": 3}";
  try {
    CompareWithBaseline(dir_.string(), base_path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), base_path + ": needs objects 'trials' and 'tolerance'");
  }
}

TEST(FlattenConfigsTest, RandomStatesDependOnlyOnTheSeed) {
  FlattenSuiteOptions o;
  o.configs = "random:5";
  o.seed = 42;
  const auto a = ResolveFlattenConfigs(o, "/tmp/x");
  const auto b = ResolveFlattenConfigs(o, "/tmp/y");
  ASSERT_EQ(a.size(), 5u);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].seed, b[i].seed);
    EXPECT_EQ(a[i].drops, b[i].drops);
    EXPECT_GE(a[i].drops, 1);
    EXPECT_LE(a[i].drops, 5);
  }
  EXPECT_EQ(a[0].name, "random-0001");
  o.seed = 43;
  EXPECT_NE(ResolveFlattenConfigs(o, "/tmp/x")[0].seed, a[0].seed);
}

TEST(FlattenConfigsTest, BadConfigNamesAreRefused) {
  FlattenSuiteOptions o;
  o.configs = "random:lots";
  EXPECT_THROW(ResolveFlattenConfigs(o, "/tmp/x"), Error);
  o.configs = "flatten8";
  o.only = {"exp9"};
  EXPECT_THROW(ResolveFlattenConfigs(o, "/tmp/x"), Error);
  o.only = {"exp2", "exp7"};
  const auto c = ResolveFlattenConfigs(o, "/tmp/x");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[1].index, 7);
}

}  // namespace
}  // namespace cb::bench
