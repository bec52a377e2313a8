// The Slurm scripts of a sharded study (docs/cluster.md): what the array, merge and submit
// scripts ask of sbatch, what each task runs, and the refusals. The scripts are run on a real
// single-node cluster by slurm_cluster_test.sh.

#include <gtest/gtest.h>

#include "benchmarks/cluster/slurm.h"
#include "cell/error.h"
#include "tests/support/error_of.h"

namespace cb::cluster {
namespace {

SlurmStudy Study() {
  SlurmStudy s;
  s.program = "/opt/cb/bin/clothbench";
  s.workdir = "/home/me";
  s.out = "/scratch/study";
  s.run_args = {"flatten8", "--configs", "random:400"};
  s.options.shards = 8;
  s.options.cpus = 4;
  s.options.time = "02:00:00";
  s.options.mem = "8G";
  s.options.partition = "short";
  return s;
}

bool Has(const std::string& text, const std::string& line) {
  return text.find(line) != std::string::npos;
}

using cb::testing::ErrorOf;

TEST(SlurmScript, ArrayTaskKRunsShardKOfN) {
  const std::string t = ShardArrayScript(Study());
  EXPECT_EQ(t.rfind("#!/bin/bash\n", 0), 0u);
  for (const char* line :
       {"#SBATCH --array=0-7\n", "#SBATCH --cpus-per-task=4\n", "#SBATCH --time=02:00:00\n",
        "#SBATCH --mem=8G\n", "#SBATCH --partition=short\n", "#SBATCH --chdir=/home/me\n",
        "#SBATCH --job-name=clothbench\n",
        "#SBATCH --output=/scratch/study/slurm/logs/shard-%a-%A.out\n",
        "dir='/scratch/study/shards'/\"$k\"\n",
        "if [ -f \"$dir/trials.jsonl\" ]; then where=(--resume \"$dir\"); else where=(--out "
        "\"$dir\"); fi\n",
        "exec '/opt/cb/bin/clothbench' run 'flatten8' '--configs' 'random:400' -j 4 --shard "
        "\"$k/8\" \"${where[@]}\"\n"})
    EXPECT_TRUE(Has(t, line)) << "missing: " << line << "\nin:\n" << t;
  // every #SBATCH line comes before the first command (sbatch stops reading them there)
  EXPECT_LT(t.rfind("#SBATCH"), t.find("set -euo pipefail"));
}

TEST(SlurmScript, RunArgumentsWithJobsKeepThem) {
  SlurmStudy s = Study();
  s.run_args = {"grasp", "-j", "2", "--items", "it's"};
  const std::string t = ShardArrayScript(s);
  EXPECT_TRUE(Has(t, "run 'grasp' '-j' '2' '--items' 'it'\\''s' --shard \"$k/8\""));
}

TEST(SlurmScript, MergeJobMergesEveryShard) {
  const std::string t = MergeJobScript(Study());
  for (const char* line :
       {"#SBATCH --job-name=clothbench-merge\n", "#SBATCH --cpus-per-task=1\n",
        "#SBATCH --time=01:00:00\n", "#SBATCH --output=/scratch/study/slurm/logs/merge-%j.out\n",
        "for k in $(seq 0 7); do shards+=('/scratch/study/shards'/\"$k\"); done\n",
        "exec '/opt/cb/bin/clothbench' merge '/scratch/study/run' \"${shards[@]}\"\n"})
    EXPECT_TRUE(Has(t, line)) << "missing: " << line << "\nin:\n" << t;
  EXPECT_FALSE(Has(t, "--array"));
}

TEST(SlurmScript, SubmitMakesTheMergeWaitForTheWholeArray) {
  const std::string t = SubmitScript(Study());
  EXPECT_TRUE(Has(t, "array=$(sbatch --parsable '/scratch/study/slurm/shards.sbatch')\n"));
  EXPECT_TRUE(Has(t,
                  "merge=$(sbatch --parsable --dependency=afterok:\"$array\" "
                  "--kill-on-invalid-dep=yes '/scratch/study/slurm/merge.sbatch')\n"));
}

TEST(SlurmScript, LeavesOutWhatIsNotGiven) {
  SlurmStudy s = Study();
  s.options.mem.clear();
  s.options.partition.clear();
  const std::string t = ShardArrayScript(s) + MergeJobScript(s);
  EXPECT_FALSE(Has(t, "--mem"));
  EXPECT_FALSE(Has(t, "--partition"));
}

TEST(SlurmScript, Refusals) {
  SlurmStudy s = Study();
  s.run_args = {"flatten8", "--out", "x"};
  EXPECT_EQ(ErrorOf([&] { CheckStudy(s); }),
            "slurm: the run options hold '--out', which the job scripts set themselves (each "
            "shard's folder is OUT/shards/K; give --out to clothbench slurm)");
  s.run_args = {"flatten8", "--shard=0/2"};
  EXPECT_NE(ErrorOf([&] { CheckStudy(s); }).find("'--shard=0/2'"), std::string::npos);
  s = Study();
  s.out = "study";
  EXPECT_EQ(ErrorOf([&] { CheckStudy(s); }), "slurm: --out 'study' must be an absolute path");
  s = Study();
  s.workdir = "/home/my files";
  EXPECT_EQ(ErrorOf([&] { CheckStudy(s); }),
            "slurm: the working folder '/home/my files' holds white space, which #SBATCH lines "
            "cannot carry");
  s = Study();
  s.options.time = "2 hours";
  EXPECT_EQ(ErrorOf([&] { CheckStudy(s); }),
            "slurm: --time '2 hours': expected minutes, h:m:s or d-h:m:s (sbatch --time)");
  s = Study();
  s.options.mem = "lots";
  EXPECT_EQ(ErrorOf([&] { CheckStudy(s); }),
            "slurm: --mem 'lots': expected a size such as 4000 (MB) or 4G (sbatch --mem)");
  s = Study();
  s.options.shards = 0;
  EXPECT_EQ(ErrorOf([&] { CheckStudy(s); }), "slurm: --shards must be in [1, 100000]");
  for (const char* ok : {"30", "30:00", "2:00:00", "1-0", "1-12:00", "1-12:00:00"}) {
    s = Study();
    s.options.time = ok;
    EXPECT_EQ(ErrorOf([&] { CheckStudy(s); }), "") << ok;
  }
}

TEST(SlurmScript, ParsesSbatchParsableOutput) {
  EXPECT_EQ(ParseSbatchJobId("123\n"), "123");
  EXPECT_EQ(ParseSbatchJobId("sbatch: warning: something\n4567;cluster\n"), "4567");
  EXPECT_EQ(ErrorOf([] { ParseSbatchJobId("sbatch: error: invalid partition\n"); }),
            "sbatch --parsable printed no job id: 'sbatch: error: invalid partition\n'");
}

}  // namespace
}  // namespace cb::cluster
