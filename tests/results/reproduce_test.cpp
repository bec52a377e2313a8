// Committed results reproduce at HEAD (docs/trials_format.md): every committed trials.jsonl
// reads with the one record reader, and a few trials of every committed suite, rerun here with
// the options of their run, equal the committed records field for field (timings excluded). A
// failure names the trial and the first field that differs: code that changes an outcome needs
// new committed results (regenerate them at one revision and say so in the commit).

#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "benchmarks/dual_arm/dual_arm_suite.h"
#include "benchmarks/episode/episode_record.h"
#include "benchmarks/flatten/flatten_suite.h"
#include "benchmarks/grasp/grasp_suite.h"

namespace cb::bench {
namespace {

namespace fs = std::filesystem;

const fs::path kResults = fs::path(CB_SOURCE_DIR) / "results";

fs::path FreshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / "cb_reproduce_test" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Compares every trial of `rerun` with the committed record of the same id. A committed trial
// that failed (a recorded simulation fault) must fail again in the same way: the whole record,
// failure message included, is compared.
void ExpectSameOutcomes(const fs::path& rerun, const fs::path& committed, size_t expected) {
  const EpisodesFile now = ReadEpisodesJsonl(rerun / "trials.jsonl");
  const EpisodesFile then = ReadEpisodesJsonl(committed / "trials.jsonl");
  std::map<std::string, const EpisodeRecord*> by_id;
  for (const auto& t : then.trials) by_id[t.trial_id] = &t;
  ASSERT_EQ(now.trials.size(), expected) << rerun;
  for (const auto& t : now.trials) {
    ASSERT_TRUE(by_id.count(t.trial_id)) << t.trial_id << " is not in " << committed;
    EXPECT_EQ(t.status, by_id[t.trial_id]->status) << t.trial_id << ": " << t.failure;
    const std::string diff = FirstDifference(ToJson(t), ToJson(*by_id[t.trial_id]));
    EXPECT_EQ(diff, "") << committed.string() << ": trial " << t.trial_id
                        << " differs from the committed record at " << diff;
  }
}

TEST(CommittedResults, EveryTrialsFileReadsWithTheOneReader) {
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(kResults)) {
    if (e.path().filename() != "trials.jsonl") continue;
    ++files;
    const EpisodesFile f = ReadEpisodesJsonl(e.path());
    EXPECT_TRUE(f.warnings.empty()) << e.path() << ": " << f.warnings.front();
    EXPECT_FALSE(f.trials.empty()) << e.path();
    for (const auto& t : f.trials) EXPECT_EQ(t.schema, kEpisodeSchema) << t.trial_id;
  }
  EXPECT_GE(files, 7);
}

TEST(CommittedResults, Flatten8ReferenceTrialsReproduce) {
  FlattenSuiteOptions o;
  o.only = {"exp1"};
  o.write_strips = false;
  o.write_report = false;
  o.runner.jobs = 2;
  const fs::path dir = FreshDir("flatten8");
  RunFlattenSuite(o, dir.string());
  ExpectSameOutcomes(dir, kResults / "flatten8" / "reference", 2);
}

TEST(CommittedResults, Random64TrialsReproduce) {
  FlattenSuiteOptions o;
  o.configs = "random:64";
  o.seed = 1;
  o.only = {"random-0052"};
  o.write_strips = false;
  o.write_report = false;
  o.runner.jobs = 2;
  const fs::path dir = FreshDir("random64");
  RunFlattenSuite(o, dir.string());
  ExpectSameOutcomes(dir, kResults / "flatten8" / "random64", 2);
}

TEST(CommittedResults, GraspTrialsReproduce) {
  GraspSuiteOptions o;
  o.items = "tshirt-1,jeans-1";
  o.trials = 2;
  o.seed = 1;
  o.write_report = false;
  o.runner.jobs = 2;
  const fs::path dir = FreshDir("grasp");
  RunGraspSuite(o, dir.string());
  ExpectSameOutcomes(dir, kResults / "grasp" / "reference", 4);
}

void RunDualArm(const std::string& suite, const std::vector<std::string>& only, double pull_gain,
                const fs::path& committed, size_t expected) {
  DualArmSuiteOptions o;
  o.suite = suite;
  o.only = only;
  o.repeats = 1;
  o.policy.poses.pull_gain = pull_gain;
  o.pictures = "none";
  o.write_report = false;
  o.runner.jobs = 2;
  const fs::path dir = FreshDir(suite + "_" + std::to_string(pull_gain));
  RunDualArmSuite(o, dir.string());
  ExpectSameOutcomes(dir, committed, expected);
}

TEST(CommittedResults, DualArmBenchmark8TrialsReproduce) {
  const double gain = DualArmSuiteOptions{}.policy.poses.pull_gain;
  RunDualArm("benchmark8", {"exp4", "exp8"}, gain, kResults / "dual_arm" / "benchmark8", 2);
  // the thesis's pull (Eq. 4.7 as printed)
  RunDualArm("benchmark8", {"exp8"}, 1.0, kResults / "dual_arm" / "benchmark8_thesis_pull", 1);
}

TEST(CommittedResults, TowelAndGarmentTrialsReproduce) {
  const double gain = DualArmSuiteOptions{}.policy.poses.pull_gain;
  RunDualArm("towels", {"towel3"}, gain, kResults / "dual_arm" / "towels", 2);
  RunDualArm("garments", {"towel3"}, gain, kResults / "garments" / "run", 1);
}

}  // namespace
}  // namespace cb::bench
