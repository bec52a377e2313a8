#include "benchmarks/runner/trial_runner.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cell/error.h"

namespace cb::bench {
namespace {

namespace fs = std::filesystem;

std::string TempFile(const std::string& name) {
  return (fs::temp_directory_path() /
          ("cb_runner_" + name + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".jsonl"))
      .string();
}

std::vector<nlohmann::json> ReadLines(const std::string& path) {
  std::vector<nlohmann::json> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) out.push_back(nlohmann::json::parse(line));
  return out;
}

std::vector<TrialJob> SquareJobs(int n, int* calls) {
  std::vector<TrialJob> jobs;
  for (int i = 0; i < n; ++i)
    jobs.push_back({"t" + std::to_string(i), [i, calls]() {
                      if (calls) ++*calls;  // only used single-threaded
                      return nlohmann::json{{"value", i * i}, {"status", "ok"}};
                    }});
  return jobs;
}

TEST(TrialRunnerTest, ParallelRunGivesTheSameRecordsAsSerial) {
  const std::string a = TempFile("a"), b = TempFile("b");
  RunTrials(SquareJobs(20, nullptr), a, {1, false, "t"});
  RunTrials(SquareJobs(20, nullptr), b, {2, false, "t"});
  auto ra = ReadLines(a), rb = ReadLines(b);
  auto by_id = [](const nlohmann::json& x, const nlohmann::json& y) {
    return x["trial_id"] < y["trial_id"];
  };
  std::sort(ra.begin(), ra.end(), by_id);
  std::sort(rb.begin(), rb.end(), by_id);
  EXPECT_EQ(ra, rb);
  EXPECT_EQ(ra.size(), 20u);
  fs::remove(a);
  fs::remove(b);
}

TEST(TrialRunnerTest, ResumeSkipsFinishedTrialsAndRecoversACutLine) {
  const std::string p = TempFile("r");
  {
    std::ofstream out(p);
    out << R"({"trial_id":"t0","status":"ok","value":0})" << "\n";
    out << R"({"trial_id":"t1","status":"ok","va)";  // cut by a crash mid-write
  }
  int calls = 0;
  const RunnerSummary s = RunTrials(SquareJobs(3, &calls), p, {1, true, "t"});
  EXPECT_EQ(s.skipped, 1);
  EXPECT_EQ(s.run, 2);
  EXPECT_EQ(calls, 2);
  const auto ids = FinishedTrialIds(p);
  EXPECT_EQ(ids, (std::set<std::string>{"t0", "t1", "t2"}));
  fs::remove(p);
}

TEST(TrialRunnerTest, AThrowingTrialIsRecordedAsFailedAndTheRunGoesOn) {
  const std::string p = TempFile("f");
  std::vector<TrialJob> jobs = SquareJobs(2, nullptr);
  jobs.insert(jobs.begin(), TrialJob{"bad", []() -> nlohmann::json {
                                       throw Error("scene.snap: checksum mismatch");
                                     },
                                     {{"config", "exp1"}}});
  const RunnerSummary s = RunTrials(jobs, p, {1, false, "t"});
  EXPECT_EQ(s.run, 3);
  EXPECT_EQ(s.failed, 1);
  const auto lines = ReadLines(p);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0]["status"], "failed");
  EXPECT_EQ(lines[0]["failure"], "scene.snap: checksum mismatch");
  EXPECT_EQ(lines[0]["config"], "exp1");
  fs::remove(p);
}

TEST(TrialRunnerTest, DuplicateIdsAreRejected) {
  std::vector<TrialJob> jobs = SquareJobs(1, nullptr);
  jobs.push_back(jobs[0]);
  EXPECT_THROW(RunTrials(jobs, TempFile("d"), {}), Error);
}

}  // namespace
}  // namespace cb::bench
