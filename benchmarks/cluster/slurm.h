#pragma once
// A sharded study on Slurm (docs/cluster.md): one job array whose task K runs
// `clothbench run SUITE ... --shard K/N` into OUT/shards/K, and one merge job that runs
// `clothbench merge OUT/run OUT/shards/0 ... OUT/shards/N-1` once every task has ended with exit
// code 0 (`--dependency=afterok:<array>`), and is cancelled instead of waiting forever when one
// has not (`--kill-on-invalid-dep=yes`). A task costs Slurm about half a second to schedule, so
// a shard is a slice of many trials, never one trial.

#include <string>
#include <vector>

namespace cb::cluster {

/// What each job asks of Slurm.
struct SlurmOptions {
  int shards = 0;                       ///< array tasks (N of --shard K/N)
  std::string partition;                ///< sbatch --partition ("" = the cluster's default)
  std::string time = "04:00:00";        ///< sbatch --time of each shard (Slurm's time formats)
  std::string mem;                      ///< sbatch --mem of each job, e.g. 4G ("" = the default)
  int cpus = 2;                         ///< sbatch --cpus-per-task of a shard, and its -j
  std::string merge_time = "01:00:00";  ///< sbatch --time of the merge job
  std::string job_name = "clothbench";  ///< sbatch --job-name (the merge adds "-merge")

  bool IsValid(std::string* why) const;
};

/// One study: what to run and where.
struct SlurmStudy {
  std::string program;                ///< absolute path of the clothbench program
  std::string workdir;                ///< absolute folder the jobs start in (sbatch --chdir)
  std::vector<std::string> run_args;  ///< after `clothbench run`: suite and its options
  std::string out;                    ///< absolute study folder
  SlurmOptions options;
};

/// OUT/shards/K: shard K's run folder.
std::string ShardFolder(const SlurmStudy& study, int k);
/// OUT/run: the merged run.
std::string MergedFolder(const SlurmStudy& study);
/// OUT/slurm: the scripts; OUT/slurm/logs: the jobs' output.
std::string ScriptFolder(const SlurmStudy& study);

/// Throws cb::Error naming the problem when the study cannot make scripts: invalid options, a
/// relative or whitespace-holding path (sbatch reads #SBATCH lines without a shell), or run
/// arguments that set what the scripts set (--out, -o, --resume, --shard, --list-trials).
void CheckStudy(const SlurmStudy& study);

/// The job-array script (sbatch --array=0-(N-1)): task K runs shard K/N into ShardFolder(K), or
/// resumes it (--resume) when that folder already holds trials.jsonl, so resubmitting a failed
/// task (`sbatch --array=K ...`) runs only its missing trials. Adds `-j cpus` unless the run
/// arguments set -j.
std::string ShardArrayScript(const SlurmStudy& study);
/// The merge job's script: clothbench merge MergedFolder() ShardFolder(0..N-1).
std::string MergeJobScript(const SlurmStudy& study);
/// A bash script that submits both: the array, then the merge with
/// --dependency=afterok:<array id> --kill-on-invalid-dep=yes; prints both ids.
std::string SubmitScript(const SlurmStudy& study);

/// `s` in single quotes for bash (a ' becomes '\'').
std::string ShellQuote(const std::string& s);

/// The job id in the output of `sbatch --parsable` ("123" or "123;cluster"); throws cb::Error
/// quoting the output when it holds none.
std::string ParseSbatchJobId(const std::string& output);

}  // namespace cb::cluster
