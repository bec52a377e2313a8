#include "benchmarks/runner/trial_runner.h"

#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>

#include "benchmarks/episode/episode_record.h"
#include "benchmarks/report/trials.h"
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

// Runner options: `jobs` threads, resuming or not, label "t".
RunnerOptions Options(int jobs, bool resume) {
  RunnerOptions o;
  o.jobs = jobs;
  o.resume = resume;
  o.label = "t";
  return o;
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
  for (int i = 0; i < n; ++i) {
    // (appended, not "t" + ...: GCC 12 gives a false -Wrestrict for the latter here)
    std::string id = "t";
    id += std::to_string(i);
    jobs.push_back({id, [i, calls]() {
                      if (calls) ++*calls;  // only used single-threaded
                      return nlohmann::json{{"value", i * i}, {"status", "ok"}};
                    }});
  }
  return jobs;
}

TEST(TrialRunnerTest, ParallelRunGivesTheSameRecordsAsSerial) {
  const std::string a = TempFile("a"), b = TempFile("b");
  RunTrials(SquareJobs(20, nullptr), a, Options(1, false));
  RunTrials(SquareJobs(20, nullptr), b, Options(2, false));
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

TEST(TrialRunnerTest, OnTrialDoneSeesEveryFinishedTrialOnceInOrderOfFinishing) {
  const std::string p = TempFile("progress");
  std::vector<TrialJob> jobs = SquareJobs(6, nullptr);
  jobs[2].run = []() -> nlohmann::json { throw Error("trial two breaks"); };
  RunnerOptions options{2, false, "t"};
  std::vector<int> finished;
  std::set<std::string> ids;
  int failed = 0, total = -1;
  options.on_trial_done = [&](int k, int n, const std::string& id, bool f) {
    finished.push_back(k);  // the runner calls one at a time
    ids.insert(id);
    total = n;
    failed += f;
  };
  const RunnerSummary s = RunTrials(jobs, p, options);
  EXPECT_EQ(finished, (std::vector<int>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(ids.size(), 6u);
  EXPECT_EQ(total, 6);
  EXPECT_EQ(failed, 1);
  EXPECT_EQ(s.failed, 1);
  fs::remove(p);
}

TEST(TrialRunnerTest, ResumeSkipsFinishedTrialsAndRecoversACutLine) {
  const std::string p = TempFile("r");
  {
    std::ofstream out(p);
    out << R"({"trial_id":"t0","status":"ok","value":0})" << "\n";
    out << R"({"trial_id":"t1","status":"ok","va)";  // cut by a crash mid-write
  }
  int calls = 0;
  const RunnerSummary s = RunTrials(SquareJobs(3, &calls), p, Options(1, true));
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
  const RunnerSummary s = RunTrials(jobs, p, Options(1, false));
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

// --- resume after a torn last line -----------------------------------------------------------

// A record as the one writer writes it (benchmarks/episode/episode_record.h).
nlohmann::json FlattenRecord(int i) {
  EpisodeRecord r;
  r.suite = "flatten8";
  r.trial_id = "s" + std::to_string(i) + "/geometry";
  r.config = "s" + std::to_string(i);
  r.config_index = i + 1;
  r.method = "geometry";
  r.halt = policies::HaltReason::kFlat;
  r.max_iterations = 3;
  return ToJson(r);
}

std::vector<TrialJob> FlattenJobs(int n, std::vector<std::string>* ran) {
  std::vector<TrialJob> jobs;
  for (int i = 0; i < n; ++i) {
    const nlohmann::json rec = FlattenRecord(i);
    jobs.push_back({rec["trial_id"].get<std::string>(), [rec, ran]() {
                      if (ran) ran->push_back(rec["trial_id"]);  // only used single-threaded
                      return rec;
                    }});
  }
  return jobs;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

// Every line of the file, which must end with a newline.
std::vector<std::string> TextLines(const std::string& path) {
  const std::string text = ReadText(path);
  EXPECT_TRUE(text.empty() || text.back() == '\n') << path << " does not end with a newline";
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Collects what the runner logs while it lives (the default logger gets a string sink).
class LogCapture {
 public:
  LogCapture() : previous_(spdlog::default_logger()) {
    auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(text_);
    sink->set_pattern("%l %v");
    spdlog::set_default_logger(std::make_shared<spdlog::logger>("capture", sink));
  }
  ~LogCapture() { spdlog::set_default_logger(previous_); }
  std::string text() const { return text_.str(); }

 private:
  std::shared_ptr<spdlog::logger> previous_;
  std::ostringstream text_;
};

class TrialRunnerResume : public testing::Test {
 protected:
  void TearDown() override {
    ResetStop();
    fs::remove(path_);
  }
  const std::string path_ = TempFile("resume");
};

// s0, s1, s2 finished; the run was killed half-way through writing s3:
//
//   {"trial_id":"s0/geometry",...}\n
//   {"trial_id":"s1/geometry",...}\n
//   {"trial_id":"s2/geometry",...}\n
//   {"trial_id":"s3/geometry","con            <- no newline
//
// Resuming with s0..s3 cuts the torn line off and runs s3 once: four valid lines.
TEST_F(TrialRunnerResume, TornLastLineIsCutOffAndItsTrialRunsAgain) {
  std::string text;
  for (int i = 0; i < 3; ++i) text += FlattenRecord(i).dump() + "\n";
  const std::string whole = FlattenRecord(3).dump();
  const std::string torn = whole.substr(0, whole.size() / 2);
  WriteText(path_, text + torn);

  std::vector<std::string> ran;
  RunnerSummary s;
  std::string log;
  {
    LogCapture capture;
    s = RunTrials(FlattenJobs(4, &ran), path_, Options(1, true));
    log = capture.text();
  }
  EXPECT_EQ(s.skipped, 3);
  EXPECT_EQ(s.run, 1);
  EXPECT_EQ(ran, (std::vector<std::string>{"s3/geometry"}));
  EXPECT_NE(log.find("warning " + path_ +
                     ": last line is not a complete trial record (a write cut short?): dropped " +
                     std::to_string(torn.size()) + " bytes"),
            std::string::npos)
      << log;

  const std::vector<std::string> lines = TextLines(path_);
  ASSERT_EQ(lines.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(nlohmann::json::parse(lines[i]), FlattenRecord(i)) << i;

  const report::TrialsFile f = report::ReadTrialsJsonl(path_);
  EXPECT_TRUE(f.warnings.empty()) << f.warnings.front();
  ASSERT_EQ(f.trials.size(), 4u);
  for (int i = 0; i < 4; ++i)
    EXPECT_EQ(f.trials[i].trial_id, "s" + std::to_string(i) + "/geometry");
}

// A garbage last line that does end with a newline is not a write of ours cut short (a record
// and its newline go out together), but it is still the last line: resuming after it would
// leave it in the middle of the file, where every reader refuses the file. It is dropped like a
// torn line, with the same warning, so the resumed file stays readable.
TEST_F(TrialRunnerResume, GarbageLastLineWithNewlineIsDroppedToo) {
  const std::string text = FlattenRecord(0).dump() + "\n";
  const std::string garbage = "#!@ not a record\n";
  WriteText(path_, text + garbage + "\n\n");  // trailing blank lines do not hide it

  std::string log;
  RunnerSummary s;
  {
    LogCapture capture;
    s = RunTrials(FlattenJobs(2, nullptr), path_, Options(1, true));
    log = capture.text();
  }
  EXPECT_EQ(s.skipped, 1);
  EXPECT_EQ(s.run, 1);
  EXPECT_NE(log.find(path_ + ": last line is not a complete trial record (a write cut short?): "
                             "dropped " + std::to_string(garbage.size() + 2) + " bytes"),
            std::string::npos)
      << log;
  EXPECT_EQ(ReadText(path_), text + FlattenRecord(1).dump() + "\n");
  EXPECT_TRUE(report::ReadTrialsJsonl(path_).warnings.empty());
}

// Valid JSON that is not an object is not a record either.
TEST_F(TrialRunnerResume, LastLineThatIsNotAnObjectIsDropped) {
  const std::string text = FlattenRecord(0).dump() + "\n";
  WriteText(path_, text + "[1, 2]\n");
  RunTrials(FlattenJobs(1, nullptr), path_, Options(1, true));
  EXPECT_EQ(ReadText(path_), text);
}

// A complete last record whose newline was not written is kept; the line is ended.
TEST_F(TrialRunnerResume, CompleteLastRecordWithoutNewlineIsKept) {
  const std::string text = FlattenRecord(0).dump();
  WriteText(path_, text);
  std::string log;
  RunnerSummary s;
  {
    LogCapture capture;
    s = RunTrials(FlattenJobs(2, nullptr), path_, Options(1, true));
    log = capture.text();
  }
  EXPECT_EQ(s.skipped, 1);
  EXPECT_EQ(s.run, 1);
  EXPECT_EQ(log.find("warning"), std::string::npos) << log;
  EXPECT_EQ(ReadText(path_), text + "\n" + FlattenRecord(1).dump() + "\n");
}

// A torn line in the middle of the file was not left by the last crash: the runner leaves it,
// and the readers report it with its line number.
TEST_F(TrialRunnerResume, TornMiddleLineIsLeftForTheReaders) {
  const std::string head = FlattenRecord(0).dump() + "\n" + R"({"trial_id":"s1/geo)" + "\n";
  WriteText(path_, head + FlattenRecord(2).dump() + "\n");
  const RunnerSummary s = RunTrials(FlattenJobs(4, nullptr), path_, Options(1, true));
  EXPECT_EQ(s.skipped, 2);
  EXPECT_EQ(s.run, 2);  // s1 and s3
  const std::vector<std::string> lines = TextLines(path_);
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[1], R"({"trial_id":"s1/geo)");
  try {
    report::ReadTrialsJsonl(path_);
    ADD_FAILURE() << "expected cb::Error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path_ + ":2: malformed trial record (not valid JSON)", 0),
              0u)
        << e.what();
  }
}

TEST_F(TrialRunnerResume, EmptyFileRunsEverything) {
  WriteText(path_, "");
  const RunnerSummary s = RunTrials(FlattenJobs(2, nullptr), path_, Options(1, true));
  EXPECT_EQ(s.skipped, 0);
  EXPECT_EQ(s.run, 2);
  EXPECT_EQ(TextLines(path_).size(), 2u);
}

TEST_F(TrialRunnerResume, BlankFileRunsEverythingAndKeepsTheBlankLines) {
  WriteText(path_, "\n\n");
  const RunnerSummary s = RunTrials(FlattenJobs(1, nullptr), path_, Options(1, true));
  EXPECT_EQ(s.run, 1);
  EXPECT_EQ(ReadText(path_), "\n\n" + FlattenRecord(0).dump() + "\n");
  EXPECT_EQ(report::ReadTrialsJsonl(path_).trials.size(), 1u);
}

TEST_F(TrialRunnerResume, MissingFileIsCreated) {
  fs::remove(path_);
  const RunnerSummary s = RunTrials(FlattenJobs(2, nullptr), path_, Options(1, true));
  EXPECT_EQ(s.skipped, 0);
  EXPECT_EQ(s.run, 2);
  EXPECT_EQ(TextLines(path_).size(), 2u);
}

TEST_F(TrialRunnerResume, OnlyTheTornLineIsCut) {
  // a torn line made of a single character, right after a complete record
  const std::string text = FlattenRecord(0).dump() + "\n";
  WriteText(path_, text + "{");
  RunTrials({}, path_, Options(1, true));
  EXPECT_EQ(ReadText(path_), text);
}

TEST_F(TrialRunnerResume, FinishedTrialIdsIgnoresTheTornLine) {
  WriteText(path_, FlattenRecord(0).dump() + "\n" + FlattenRecord(1).dump() + "\n" +
                       R"({"trial_id":"s2/geometry","config":"s)");
  EXPECT_EQ(FinishedTrialIds(path_), (std::set<std::string>{"s0/geometry", "s1/geometry"}));
  // a torn line cut right after its trial_id does not count as finished either
  WriteText(path_, FlattenRecord(0).dump() + "\n" + R"({"trial_id":"s1/geometry")");
  EXPECT_EQ(FinishedTrialIds(path_), (std::set<std::string>{"s0/geometry"}));
  EXPECT_TRUE(FinishedTrialIds(path_ + ".missing").empty());
}

// --- stop and resume --------------------------------------------------------------------------

// One thread: the trial that asks for the stop finishes and is written; no later trial starts.
// Resuming runs exactly the missing ones; each trial is in the file once.
TEST_F(TrialRunnerResume, StoppedRunResumesWithOnlyTheMissingTrials) {
  std::vector<std::string> ran;
  std::vector<TrialJob> jobs = FlattenJobs(6, &ran);
  const auto run2 = jobs[2].run;
  jobs[2].run = [run2]() {
    RequestStopForTesting();
    return run2();
  };
  const RunnerSummary first = RunTrials(jobs, path_, Options(1, false));
  EXPECT_TRUE(StopRequested());
  EXPECT_EQ(first.run, 3);
  EXPECT_EQ(ran, (std::vector<std::string>{"s0/geometry", "s1/geometry", "s2/geometry"}));

  // a stop still requested starts nothing, even on resume
  ran.clear();
  EXPECT_EQ(RunTrials(FlattenJobs(6, &ran), path_, Options(1, true)).run, 0);
  EXPECT_TRUE(ran.empty());

  ResetStop();
  EXPECT_FALSE(StopRequested());
  const RunnerSummary second = RunTrials(FlattenJobs(6, &ran), path_, Options(1, true));
  EXPECT_EQ(second.skipped, 3);
  EXPECT_EQ(second.run, 3);
  EXPECT_EQ(ran, (std::vector<std::string>{"s3/geometry", "s4/geometry", "s5/geometry"}));
  const report::TrialsFile f = report::ReadTrialsJsonl(path_);
  EXPECT_TRUE(f.warnings.empty());  // no trial_id repeats
  EXPECT_EQ(f.trials.size(), 6u);
}

// The real handler: the first SIGINT only requests the stop.
TEST_F(TrialRunnerResume, FirstSignalRequestsAStop) {
  InstallStopHandler();
  std::vector<std::string> ran;
  std::vector<TrialJob> jobs = FlattenJobs(3, &ran);
  const auto run0 = jobs[0].run;
  jobs[0].run = [run0]() {
    std::raise(SIGINT);
    return run0();
  };
  EXPECT_EQ(RunTrials(jobs, path_, Options(1, false)).run, 1);
  EXPECT_TRUE(StopRequested());
  ResetStop();
  std::signal(SIGINT, SIG_DFL);
  EXPECT_EQ(RunTrials(FlattenJobs(3, &ran), path_, Options(1, true)).run, 2);
  EXPECT_EQ(ran, (std::vector<std::string>{"s0/geometry", "s1/geometry", "s2/geometry"}));
}

// --- PickByName (--only) ----------------------------------------------------------------------

std::string Same(const std::string& s) { return s; }

TEST(PickByName, PicksInTheOrderOfTheNames) {
  const std::vector<std::string> all = {"exp1", "exp2", "exp3"};
  EXPECT_EQ(PickByName(all, {}, Same, "cloth state", "flatten8"), all);
  EXPECT_EQ(PickByName(all, {"exp3", "exp1"}, Same, "cloth state", "flatten8"),
            (std::vector<std::string>{"exp3", "exp1"}));
}

TEST(PickByName, UnknownNameIsAnError) {
  try {
    PickByName(std::vector<std::string>{"exp1"}, {"nosuchstate"}, Same, "cloth state",
               "flatten8");
    ADD_FAILURE() << "expected cb::Error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "no cloth state named 'nosuchstate' in flatten8");
  }
}

TEST(PickByName, RepeatedNameIsAnError) {
  const std::vector<std::string> all = {"exp1", "exp2"};
  using Names = std::vector<std::string>;
  for (const Names& names : {Names{"exp1", "exp1"}, Names{"exp1", "exp2", "exp1"}}) {
    try {
      PickByName(all, names, Same, "cloth state", "flatten8");
      ADD_FAILURE() << "expected cb::Error";
    } catch (const Error& e) {
      EXPECT_STREQ(e.what(), "'exp1' named twice in --only");
    }
  }
}

}  // namespace
}  // namespace cb::bench
