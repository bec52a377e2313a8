// Shards of a suite's trial list and their merge (docs/cluster.md): the slice rule, what a
// shard's run.json records, that merging the shards gives the records of the run without
// shards, and every refusal of MergeShards and of a mismatched resume, with its message.
//
// The suite here is synthetic (no simulator): trial k of 10 returns a record computed from its
// seed, with a wall time that differs from run to run, and writes strips/<state>.txt into the
// run folder as the flatten suite writes its strips.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "benchmarks/runner/shard.h"
#include "benchmarks/suite/merge.h"
#include "benchmarks/suite/suite.h"
#include "cell/error.h"

namespace cb::bench {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteText(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << text;
}

// prefix + k (appending, not "s" + std::to_string(k): GCC 12 warns falsely on the latter)
std::string Numbered(const char* prefix, int k) {
  std::string name = prefix;
  name += std::to_string(k);
  return name;
}

json ReadJson(const fs::path& p) { return json::parse(ReadText(p)); }
void WriteJson(const fs::path& p, const json& j) { WriteText(p, j.dump(2) + "\n"); }

std::vector<json> Records(const fs::path& trials) {
  std::vector<json> out;
  std::istringstream in(ReadText(trials));
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(json::parse(line));
  return out;
}

// A 10-trial suite: states s0..s4 x methods a, b. `max_iterations` is an option of the run.
SuiteRun MakeSuite(const std::string& run_dir, int max_iterations = 3) {
  SuiteRun run;
  run.suite = "synthetic";
  run.kind = "flatten";
  run.options = {{"max_iterations", max_iterations}, {"jobs", 1}};
  run.extra["configs"] = "s0..s4";
  for (int s = 0; s < 5; ++s)
    for (const std::string m : {"a", "b"}) {
      SuiteTrial t;
      t.identity.suite = run.suite;
      t.identity.trial_id = Numbered("s", s) + "/" + m;
      t.identity.config = Numbered("s", s);
      t.identity.config_index = s + 1;
      t.identity.seed = 1000 + s;
      t.identity.method = m;
      t.identity.max_iterations = max_iterations;
      const uint64_t seed = t.identity.seed;
      t.run = [seed, m, run_dir, max_iterations]() {
        EpisodeRecord r;
        r.status = "ok";
        r.halt = policies::HaltReason::kMaxIterations;
        r.actions = static_cast<int>(seed % 7) + (m == "a" ? 0 : 1);
        r.max_iterations = max_iterations;
        r.result = {{"score", static_cast<double>(seed) / 3.0}};
        static int calls = 0;
        r.wall_time_s = 0.001 * ++calls;  // a timing: differs between runs
        r.sim_time_s = 0.5;
        fs::create_directories(fs::path(run_dir) / "strips");
        WriteText(fs::path(run_dir) / "strips" / ("s" + std::to_string(seed - 1000) + ".txt"),
                  "state " + std::to_string(seed) + "\n");  // the same bytes for both methods
        return r;
      };
      run.trials.push_back(std::move(t));
    }
  return run;
}

class ShardMerge : public testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() /
        ("cb_shard_" + std::string(testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Dir(const std::string& name) const { return (dir_ / name).string(); }

  RunnerSummary RunShard(int k, int n, const std::string& name, int max_iterations = 3,
                         bool resume = false) {
    RunnerOptions o;
    o.shard = {k, n};
    o.resume = resume;
    return RunSuite(MakeSuite(Dir(name), max_iterations), Dir(name), o, "test --shard", false);
  }

  // Four shards in shard-0..shard-3.
  std::vector<std::string> FourShards() {
    std::vector<std::string> dirs;
    for (int k = 0; k < 4; ++k) {
      RunShard(k, 4, "shard-" + std::to_string(k));
      dirs.push_back(Dir("shard-" + std::to_string(k)));
    }
    return dirs;
  }

  // The message of the cb::Error `f` throws ("" when it throws none).
  template <class F>
  static std::string ErrorOf(F f) {
    try {
      f();
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  }

  fs::path dir_;
};

// --- the slice ------------------------------------------------------------------------------

TEST(Shard, ParsesKOfN) {
  const Shard s = ParseShard("2/4");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 4);
  EXPECT_EQ(s.Name(), "2/4");
  EXPECT_TRUE(ParseShard("0/1").IsWhole());
}

TEST(Shard, RefusesMalformedText) {
  auto message = [](const std::string& text) {
    try {
      ParseShard(text);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message("4/4"), "--shard '4/4': the shard index must be in [0, 3], got 4");
  EXPECT_EQ(message("0/0"), "--shard '0/0': the number of shards must be in [1, 100000], got 0");
  EXPECT_EQ(message("3"), "--shard '3': expected K/N, e.g. 0/4 (the first of four shards)");
  EXPECT_EQ(message("a/4"), "--shard 'a/4': K and N must be whole numbers, e.g. 0/4");
  EXPECT_EQ(message("-1/4"), "--shard '-1/4': K and N must be whole numbers, e.g. 0/4");
}

TEST(Shard, HashIsFnv1a64) {
  EXPECT_EQ(TrialIdHash(""), 14695981039346656037ull);  // the offset basis
  EXPECT_EQ(TrialIdHash("a"), 0xaf63dc4c8601ec8cull);   // FNV-1a's published test vector
}

// Every trial in exactly one shard, each shard in list order, sizes that differ by at most one;
// the slice depends on the list only.
TEST(Shard, DealsTheListOutByHashRank) {
  std::vector<std::string> all;
  for (int i = 0; i < 10; ++i) all.push_back(Numbered("t", i));
  EXPECT_EQ(ShardOf(all, {0, 4}), (std::vector<std::string>{"t3", "t7", "t9"}));
  EXPECT_EQ(ShardOf(all, {1, 4}), (std::vector<std::string>{"t2", "t6", "t8"}));
  EXPECT_EQ(ShardOf(all, {2, 4}), (std::vector<std::string>{"t1", "t5"}));
  EXPECT_EQ(ShardOf(all, {3, 4}), (std::vector<std::string>{"t0", "t4"}));
  EXPECT_EQ(ShardOf(all, {0, 1}), all);
  for (int n = 1; n <= 12; ++n) {
    std::multiset<std::string> seen;
    size_t least = all.size(), most = 0;
    for (int k = 0; k < n; ++k) {
      const auto part = ShardOf(all, {k, n});
      EXPECT_TRUE(std::is_sorted(part.begin(), part.end()));  // t0..t9 sort as listed
      seen.insert(part.begin(), part.end());
      least = std::min(least, part.size());
      most = std::max(most, part.size());
    }
    EXPECT_EQ(seen, std::multiset<std::string>(all.begin(), all.end())) << n << " shards";
    EXPECT_LE(most - least, 1u) << n << " shards";
  }
}

// The reason for the hash rank: states x two methods in two shards would put every trial of
// one method in one shard if trials were dealt out by position.
TEST(Shard, TwoShardsOfStatesTimesTwoMethodsHoldBothMethods) {
  std::vector<std::string> all;
  for (int s = 1; s <= 8; ++s)
    for (const char* m : {"geometry", "clustering"})
      all.push_back("exp" + std::to_string(s) + "/" + m);
  for (int k = 0; k < 2; ++k) {
    int geometry = 0;
    for (const auto& id : ShardOf(all, {k, 2}))
      geometry += id.find("geometry") != std::string::npos;
    EXPECT_GT(geometry, 0) << "shard " << k;
    EXPECT_LT(geometry, 8) << "shard " << k;
  }
}

// --- a shard's run --------------------------------------------------------------------------

TEST_F(ShardMerge, AShardRunsItsSliceAndRecordsTheWholeList) {
  bool reported = false;
  SuiteRun run = MakeSuite(Dir("s1"));
  run.report = [&reported](const std::string&) { reported = true; };
  RunnerOptions o;
  o.shard = {1, 4};
  const RunnerSummary s = RunSuite(run, Dir("s1"), o, "cmd", true);
  EXPECT_EQ(s.run, 3);
  EXPECT_FALSE(reported) << "a shard writes no report";
  const json rj = ReadJson(dir_ / "s1" / "run.json");
  EXPECT_EQ(rj["trial_ids"].size(), 10u);
  EXPECT_EQ(rj["shard"]["index"], 1);
  EXPECT_EQ(rj["shard"]["count"], 4);
  EXPECT_EQ(rj["shard"]["trial_ids"], json({"s0/a", "s2/b", "s4/a"}));
  std::vector<std::string> ids;
  for (const json& r : Records(dir_ / "s1" / "trials.jsonl")) ids.push_back(r["trial_id"]);
  EXPECT_EQ(ids, (std::vector<std::string>{"s0/a", "s2/b", "s4/a"}));
}

TEST_F(ShardMerge, ListOnlyPrintsTheShardsIdsAndWritesNothing) {
  RunnerOptions o;
  o.shard = {3, 4};
  o.list_only = true;
  testing::internal::CaptureStdout();
  const RunnerSummary s = RunSuite(MakeSuite(Dir("l")), Dir("l"), o, "cmd", true);
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "s1/a\ns3/b\n");
  EXPECT_EQ(s.run, 0);
  EXPECT_FALSE(fs::exists(dir_ / "l"));
}

// --- merging --------------------------------------------------------------------------------

// Four shards merged == the run without shards (-j 1), record for record and byte for byte
// once the timings are removed, in the order of the trial list; the run definition the same.
TEST_F(ShardMerge, FourShardsMergedEqualTheWholeRun) {
  RunnerOptions whole;
  RunSuite(MakeSuite(Dir("whole")), Dir("whole"), whole, "cmd", false);
  const MergeSummary m = MergeShards(Dir("merged"), FourShards(), "clothbench merge ...");
  EXPECT_EQ(m.shards, 4);
  EXPECT_EQ(m.trials, 10);
  EXPECT_EQ(m.failed, 0);
  EXPECT_EQ(m.files_copied, 5);  // strips/s0..s4.txt, each written by two shards alike
  const auto a = Records(dir_ / "whole" / "trials.jsonl");
  const auto b = Records(dir_ / "merged" / "trials.jsonl");
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i)
    EXPECT_EQ(WithoutTimings(a[i]).dump(), WithoutTimings(b[i]).dump()) << "line " << i + 1;
  for (int s = 0; s < 5; ++s) {
    const std::string f = "strips/s" + std::to_string(s) + ".txt";
    EXPECT_EQ(ReadText(dir_ / "merged" / f), ReadText(dir_ / "whole" / f)) << f;
  }
  const json rw = ReadJson(dir_ / "whole" / "run.json");
  const json rm = ReadJson(dir_ / "merged" / "run.json");
  EXPECT_EQ(RunDefinitionDifference(rw, rm), "");
  EXPECT_FALSE(rm.contains("shard"));
  EXPECT_EQ(rm["command"], "clothbench merge ...");
  EXPECT_EQ(rm["trials_run"], 10);
  EXPECT_EQ(rm["merged"]["shards"], 4);
  EXPECT_EQ(rm["merged"]["from"].size(), 4u);
  // merging again into the merged folder is allowed (a rerun of the merge job)
  EXPECT_EQ(ErrorOf([&] { MergeShards(Dir("merged"), FourShards(), "again"); }), "");
}

// Shards may differ in -j: results do not depend on it.
TEST_F(ShardMerge, ShardsWithDifferentJobsMerge) {
  auto dirs = FourShards();
  json rj = ReadJson(fs::path(dirs[2]) / "run.json");
  rj["options"]["jobs"] = 8;
  WriteJson(fs::path(dirs[2]) / "run.json", rj);
  EXPECT_EQ(ErrorOf([&] { MergeShards(Dir("m"), dirs, "m"); }), "");
}

TEST_F(ShardMerge, RefusesShardsOfAnotherRevision) {
  auto dirs = FourShards();
  const fs::path f = fs::path(dirs[3]) / "run.json";
  json rj = ReadJson(f);
  rj["git_revision"] = "0123456789ab";
  WriteJson(f, rj);
  const std::string rev0 = ReadJson(fs::path(dirs[0]) / "run.json")["git_revision"];
  EXPECT_EQ(ErrorOf([&] { MergeShards(Dir("m"), dirs, "m"); }),
            f.string() + ": git revision '0123456789ab' differs from '" + rev0 + "' of " + dirs[0] +
                "/run.json: the shards of one study must come from one build");
  EXPECT_FALSE(fs::exists(dir_ / "m")) << "nothing is written when the merge is refused";
}

TEST_F(ShardMerge, RefusesShardsOfOtherOptions) {
  auto dirs = FourShards();
  RunShard(2, 4, "other", /*max_iterations=*/5);
  dirs[2] = Dir("other");
  EXPECT_EQ(ErrorOf([&] { MergeShards(Dir("m"), dirs, "m"); }),
            Dir("other") + "/run.json: the run differs from " + dirs[0] +
                "/run.json (/options/max_iterations: 3 vs 5): the shards were made with "
                "different options");
}

TEST_F(ShardMerge, NamesTheMissingTrialsAndTheFolderToResume) {
  auto dirs = FourShards();
  // shard 1 lost its last record (s4/a), as a task killed mid-run would
  const fs::path t1 = fs::path(dirs[1]) / "trials.jsonl";
  std::string text = ReadText(t1);
  text = text.substr(0, text.rfind('\n', text.size() - 2) + 1);
  WriteText(t1, text);
  EXPECT_EQ(ErrorOf([&] { MergeShards(Dir("m"), dirs, "m"); }),
            "merge: 1 of 10 trials have no record:\n  " + dirs[1] +
                " (shard 1/4): 1 of 3 trials: s4/a (finish them with the shard's command and "
                "--resume " +
                dirs[1] + ")");
  // the missing shard's trials are named too
  dirs.erase(dirs.begin() + 3);
  EXPECT_EQ(ErrorOf([&] { MergeShards(Dir("m"), dirs, "m"); }),
            "merge: 3 of 10 trials have no record:\n  " + dirs[1] +
                " (shard 1/4): 1 of 3 trials: s4/a (finish them with the shard's command and "
                "--resume " +
                dirs[1] + ")\n  shard 3/4: no folder given, its 2 trials: s1/a, s3/b");
  // resuming the shard runs only its missing trial; then the merge completes
  const RunnerSummary r = RunShard(1, 4, "shard-1", 3, /*resume=*/true);
  EXPECT_EQ(r.run, 1);
  EXPECT_EQ(r.skipped, 2);
  RunShard(3, 4, "shard-3");
  dirs.push_back(Dir("shard-3"));
  EXPECT_EQ(MergeShards(Dir("m"), dirs, "m").trials, 10);
}

TEST_F(ShardMerge, RefusesAShardGivenTwice) {
  auto dirs = FourShards();
  fs::copy(dirs[2], Dir("copy"), fs::copy_options::recursive);
  dirs.push_back(Dir("copy"));
  EXPECT_EQ(ErrorOf([&] { MergeShards(Dir("m"), dirs, "m"); }),
            Dir("copy") + ": shard 2/4 given twice (also " + dirs[2] + ")");
}

TEST_F(ShardMerge, RefusesAWholeRunAndMalformedFolders) {
  RunSuite(MakeSuite(Dir("whole")), Dir("whole"), RunnerOptions{}, "cmd", false);
  EXPECT_EQ(ErrorOf([&] { MergeShards(Dir("m"), {Dir("whole")}, "m"); }),
            Dir("whole") +
                "/run.json: no 'shard' member: the folder holds a whole run, not a shard (made "
                "without --shard K/N)");
  fs::create_directories(dir_ / "empty");
  EXPECT_EQ(ErrorOf([&] { MergeShards(Dir("m"), {Dir("empty")}, "m"); }),
            Dir("empty") +
                "/run.json: missing: not a run folder (clothbench run SUITE --shard K/N writes "
                "one)");
  EXPECT_EQ(ErrorOf([&] { MergeShards(Dir("m"), {Dir("nothere")}, "m"); }),
            Dir("nothere") + ": not a folder");
  auto dirs = FourShards();
  WriteText(fs::path(dirs[1]) / "run.json", "{\"shard\": ");
  EXPECT_EQ(ErrorOf([&] { MergeShards(Dir("m"), dirs, "m"); }),
            dirs[1] + "/run.json: not valid JSON");
  dirs = FourShards();
  fs::remove(fs::path(dirs[0]) / "trials.jsonl");
  EXPECT_EQ(ErrorOf([&] { MergeShards(Dir("m"), dirs, "m"); }),
            dirs[0] + "/trials.jsonl: cannot open trials file");
}

TEST_F(ShardMerge, RefusesARecordOfAnotherShard) {
  auto dirs = FourShards();
  // shard 0's first record appended to shard 2's file
  const std::string first = ReadText(fs::path(dirs[0]) / "trials.jsonl");
  std::ofstream(fs::path(dirs[2]) / "trials.jsonl", std::ios::app)
      << first.substr(0, first.find('\n') + 1);
  EXPECT_EQ(ErrorOf([&] { MergeShards(Dir("m"), dirs, "m"); }),
            dirs[2] + "/trials.jsonl:3: trial 's0/b' is not in shard 2/4");
}

TEST_F(ShardMerge, RefusesFilesThatDifferAtOnePath) {
  auto dirs = FourShards();
  WriteText(fs::path(dirs[1]) / "strips" / "s0.txt", "another state\n");
  EXPECT_EQ(ErrorOf([&] { MergeShards(Dir("m"), dirs, "m"); }),
            dirs[1] + "/strips/s0.txt: differs from " + dirs[0] + "/strips/s0.txt (both would be " +
                Dir("m") + "/strips/s0.txt)");
}

TEST_F(ShardMerge, RefusesToMergeIntoAShardOrARun) {
  auto dirs = FourShards();
  EXPECT_EQ(ErrorOf([&] { MergeShards(dirs[1], dirs, "m"); }),
            dirs[1] + ": is the folder of shard 1/4: merge into a new folder");
  RunSuite(MakeSuite(Dir("whole")), Dir("whole"), RunnerOptions{}, "cmd", false);
  EXPECT_EQ(ErrorOf([&] { MergeShards(Dir("whole"), dirs, "m"); }),
            Dir("whole") +
                ": holds a run that is not a merge (trials.jsonl without a merged run.json): "
                "merge into a new folder");
}

// --- resuming a shard -----------------------------------------------------------------------

TEST_F(ShardMerge, ResumeRefusesAnotherShardOtherOptionsOrAnotherRevision) {
  RunShard(1, 4, "s");
  const std::string f = Dir("s") + "/run.json";
  EXPECT_EQ(ErrorOf([&] { RunShard(2, 4, "s", 3, true); }),
            f + ": this folder holds shard 1/4, the command asks for shard 2/4: resume with the "
                "--shard of the run");
  EXPECT_EQ(ErrorOf([&] {
              RunnerOptions o;
              o.resume = true;
              RunSuite(MakeSuite(Dir("s")), Dir("s"), o, "cmd", false);
            }),
            f + ": this folder holds shard 1/4, the command asks for the whole suite (no "
                "--shard): resume with the --shard of the run");
  EXPECT_EQ(ErrorOf([&] { RunShard(1, 4, "s", 7, true); }),
            f + ": the run differs from this command's (/options/max_iterations: 3 vs 7): resume "
                "with the options of the run");
  json rj = ReadJson(f);
  const json revision = rj["git_revision"];
  rj["git_revision"] = "0123456789ab";
  WriteJson(f, rj);
  EXPECT_EQ(ErrorOf([&] { RunShard(1, 4, "s", 3, true); }),
            f + ": the run was made by revision '0123456789ab', this program is '" +
                revision.get<std::string>() + "': resume with the build that made the run");
  rj["git_revision"] = revision;
  WriteJson(f, rj);
  const RunnerSummary again = RunShard(1, 4, "s", 3, true);
  EXPECT_EQ(again.run, 0);
  EXPECT_EQ(again.skipped, 3);
}

}  // namespace
}  // namespace cb::bench
