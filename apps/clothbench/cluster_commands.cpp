// clothbench merge OUT RUN...: shard folders into one run and its report; clothbench slurm
// SUITE --shards N: the job array and merge job of a sharded study, submitted with --submit
// (docs/cluster.md).

#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "apps/clothbench/commands.h"
#include "apps/clothbench/run_folder.h"
#include "benchmarks/cluster/slurm.h"
#include "benchmarks/suite/merge.h"
#include "cell/error.h"

namespace cb::app {
namespace fs = std::filesystem;

namespace {

struct Captured {
  int code = -1;  ///< exit code, or -1 when the command did not exit
  std::string out;
};

// Runs a shell command line; its stdout (and its stderr when `with_stderr`) captured.
Captured RunCapture(const std::string& command, bool with_stderr) {
  Captured c;
  FILE* p = popen((command + (with_stderr ? " 2>&1" : "")).c_str(), "r");
  if (!p) throw Error("cannot run: " + command);
  std::array<char, 4096> buf;
  size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) c.out.append(buf.data(), n);
  const int status = pclose(p);
  if (status != -1 && WIFEXITED(status)) c.code = WEXITSTATUS(status);
  return c;
}

std::string ThisProgram() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error("slurm: cannot find this program's path (/proc/self/exe): " + ec.message());
  return p.string();
}

void WriteScript(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::trunc);
  out << text;
  if (!out.flush()) throw Error(file.string() + ": cannot write");
  fs::permissions(file, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                  fs::perm_options::add);
}

// The trial ids `clothbench run ARGS --list-trials` prints: checks the run options before any
// job is submitted and counts the trials to share out.
std::vector<std::string> ListTrials(const cluster::SlurmStudy& s) {
  std::string cmd = cluster::ShellQuote(s.program) + " run";
  for (const auto& a : s.run_args) cmd += " " + cluster::ShellQuote(a);
  cmd += " --list-trials";
  const fs::path err =
      fs::temp_directory_path() / ("clothbench-slurm-" + std::to_string(getpid()) + ".err");
  const Captured c = RunCapture(cmd + " 2>" + cluster::ShellQuote(err.string()), false);
  std::ifstream in(err);
  std::ostringstream e;
  e << in.rdbuf();
  in.close();
  fs::remove(err);
  if (c.code != 0) {
    std::string why = e.str();
    while (!why.empty() && (why.back() == '\n' || why.back() == '\r')) why.pop_back();
    throw Error("slurm: the run command does not start: clothbench run" + [&] {
      std::string t;
      for (const auto& a : s.run_args) t += " " + a;
      return t;
    }() + ": " + why);
  }
  std::vector<std::string> ids;
  std::istringstream lines(c.out);
  for (std::string line; std::getline(lines, line);)
    if (!line.empty()) ids.push_back(line);
  return ids;
}

std::string Submit(const fs::path& script, const std::string& extra) {
  const std::string cmd = "sbatch --parsable " + extra + cluster::ShellQuote(script.string());
  const Captured c = RunCapture(cmd, true);
  if (c.code != 0)
    throw Error("slurm: " + cmd + " failed (exit code " + std::to_string(c.code) + "): " + c.out);
  return cluster::ParseSbatchJobId(c.out);
}

}  // namespace

void RegisterClusterCommands(CLI::App& app) {
  struct MergeArgs {
    std::string out;
    std::vector<std::string> runs;
    bool no_report = false;
    bool no_png = false;
  };
  auto m = std::make_shared<MergeArgs>();
  CLI::App* merge = app.add_subcommand(
      "merge",
      "merge the shard folders of one study (clothbench run SUITE --shard K/N) into one run "
      "folder OUT: trials.jsonl in the order of the suite's trial list, run.json, the shards' "
      "strips/pictures/states, and the report, as a run without shards would have them. The "
      "shards must come from one revision and one set of options; a missing trial is named "
      "(docs/cluster.md)");
  merge->add_option("OUT", m->out, "the merged run folder")->required();
  merge->add_option("RUN", m->runs, "shard run folders")->required();
  merge->add_flag("--no-report", m->no_report, "do not write tables and plots");
  merge->add_flag("--no-png", m->no_png, "do not write PNG copies of the plots");
  merge->callback([m] {
    std::ostringstream cmd;
    cmd << "clothbench merge " << m->out;
    for (const auto& r : m->runs) cmd << " " << r;
    const bench::MergeSummary s = bench::MergeShards(m->out, m->runs, cmd.str());
    for (const auto& w : s.warnings) spdlog::warn("{}", w);
    spdlog::info("merged {} shards: {} trials ({} failed), {} other files, into {}", s.shards,
                 s.trials, s.failed, s.files_copied, m->out);
    if (!m->no_report) {
      report::FlattenReportOptions o;
      o.write_png = !m->no_png;
      WriteRunReport(m->out, o);
    }
    std::cout << "merged run: " << m->out << "\n"
              << s.trials << " trials from " << s.shards << " shards, " << s.failed << " failed\n";
    if (fs::exists(fs::path(m->out) / "tables.md"))
      std::cout << "tables: " << m->out << "/tables.md\n";
  });

  struct SlurmArgs {
    std::string suite;
    std::vector<std::string> run_args;
    std::string out;
    cluster::SlurmOptions options;
    bool submit = false;
  };
  auto a = std::make_shared<SlurmArgs>();
  CLI::App* slurm = app.add_subcommand(
      "slurm",
      "write the Slurm scripts of a sharded study (and with --submit submit them): a job array "
      "of N tasks, task K running `clothbench run SUITE RUN_ARGS --shard K/N` into "
      "OUT/shards/K, and a merge job into OUT/run that starts when every task has succeeded "
      "(--dependency=afterok) and is cancelled when one has failed (--kill-on-invalid-dep=yes). "
      "Suite options go after --, e.g. clothbench slurm flatten8 --shards 8 --out study -- "
      "--configs random:400 (docs/cluster.md)");
  slurm->add_option("SUITE", a->suite, "flatten8, grasp, dual-arm or garments")
      ->required()
      ->check(CLI::IsMember({"flatten8", "grasp", "dual-arm", "garments"}));
  slurm->add_option("RUN_ARGS", a->run_args, "options of clothbench run SUITE (after --)");
  slurm->add_option("--shards", a->options.shards, "array tasks N; each runs a slice of the trials")
      ->required();
  slurm->add_option("-o,--out", a->out, "study folder: slurm/, shards/K/, run/")->required();
  slurm->add_option("--partition", a->options.partition,
                    "sbatch --partition (default: the "
                    "cluster's)");
  slurm->add_option("--time", a->options.time, "sbatch --time of each shard")
      ->capture_default_str();
  slurm->add_option("--mem", a->options.mem, "sbatch --mem of each job, e.g. 4G");
  slurm
      ->add_option("--cpus", a->options.cpus,
                   "sbatch --cpus-per-task of each shard, and its -j (unless RUN_ARGS set -j)")
      ->capture_default_str();
  slurm->add_option("--merge-time", a->options.merge_time, "sbatch --time of the merge job")
      ->capture_default_str();
  slurm->add_option("--job-name", a->options.job_name, "sbatch --job-name")->capture_default_str();
  slurm->add_flag("--submit", a->submit,
                  "submit with sbatch: the array, then the merge depending on it");
  slurm->callback([a] {
    cluster::SlurmStudy s;
    s.program = ThisProgram();
    s.workdir = fs::current_path().string();
    s.out = fs::absolute(a->out).lexically_normal().string();
    while (s.out.size() > 1 && s.out.back() == '/') s.out.pop_back();
    s.run_args = {a->suite};
    s.run_args.insert(s.run_args.end(), a->run_args.begin(), a->run_args.end());
    s.options = a->options;
    cluster::CheckStudy(s);
    const std::vector<std::string> ids = ListTrials(s);
    const int n = s.options.shards;
    if (ids.size() < static_cast<size_t>(n))
      throw Error("slurm: " + std::to_string(n) + " shards for " + std::to_string(ids.size()) +
                  " trials would leave shards empty: use at most " + std::to_string(ids.size()));
    const size_t least = ids.size() / n, most = (ids.size() + n - 1) / n;
    // each task costs the scheduler about half a second: a shard should be many trials
    if (least < 4)
      spdlog::warn(
          "slurm: {} trials in {} shards is {} per shard; a task costs Slurm about half "
          "a second to schedule, so fewer, larger shards waste less",
          ids.size(), n, least);
    const fs::path dir = cluster::ScriptFolder(s);
    fs::create_directories(dir / "logs");
    fs::create_directories(fs::path(s.out) / "shards");
    WriteScript(dir / "shards.sbatch", cluster::ShardArrayScript(s));
    WriteScript(dir / "merge.sbatch", cluster::MergeJobScript(s));
    WriteScript(dir / "submit.sh", cluster::SubmitScript(s));
    std::cout << ids.size() << " trials in " << n << " shards of " << least
              << (most != least ? "-" + std::to_string(most) : "") << "\n"
              << "job array: " << (dir / "shards.sbatch").string() << "\n"
              << "merge job: " << (dir / "merge.sbatch").string() << "\n";
    if (!a->submit) {
      std::cout << "submit with: bash " << (dir / "submit.sh").string() << "\n";
      return;
    }
    const std::string array = Submit(dir / "shards.sbatch", "");
    const std::string merged = Submit(
        dir / "merge.sbatch", "--dependency=afterok:" + array + " --kill-on-invalid-dep=yes ");
    std::ofstream(dir / "jobs.json")
        << "{\"array\": " << array << ", \"merge\": " << merged << "}\n";
    std::cout << "array job " << array << " (" << n << " tasks), merge job " << merged
              << " (after the array succeeds): " << cluster::MergedFolder(s) << "\n";
  });
}

}  // namespace cb::app
