#include "apps/clothbench/run_folder.h"

#include <filesystem>
#include <iostream>
#include <sstream>

#include "cell/error.h"

namespace cb::app {

namespace fs = std::filesystem;

std::string CommandLine(int argc, char** argv) {
  std::ostringstream s;
  for (int i = 0; i < argc; ++i) s << (i ? " " : "") << argv[i];
  return s.str();
}

void AddShardOptions(CLI::App* c, ShardArgs* a) {
  c->add_option("--shard", a->shard,
                "run only shard K of N of the trial list, K = 0..N-1 (dealt out by the hash of "
                "the trial ids; ids and seeds do not change; no report: clothbench merge "
                "writes it; docs/cluster.md)");
  c->add_flag("--list-trials", a->list_trials,
              "print the trial ids (of the --shard) one a line and exit without running");
}

std::string ResolveRunFolder(const std::string& out, const std::string& resume,
                             const ShardArgs& shard, bench::RunnerOptions* runner) {
  if (!shard.shard.empty()) runner->shard = bench::ParseShard(shard.shard);
  runner->list_only = shard.list_trials;
  if (resume.empty()) return out;
  if (!fs::exists(fs::path(resume) / "trials.jsonl"))
    throw Error(resume + ": no trials.jsonl to resume");
  runner->resume = true;
  return resume;
}

void PrintRunSummary(const std::string& dir, const bench::RunnerOptions& runner,
                     const bench::RunnerSummary& s) {
  if (runner.list_only) return;
  std::cout << "run folder: " << dir << "\n"
            << s.run << " trials run, " << s.failed << " failed, " << s.skipped << " skipped\n";
  if (fs::exists(fs::path(dir) / "tables.md") && runner.shard.IsWhole())
    std::cout << "tables: " << dir << "/tables.md\n";
  if (s.unfinished > 0)
    throw Error("stopped before the end: " + std::to_string(s.unfinished) +
                " of the trials did not run; finish with --resume " + dir);
}

}  // namespace cb::app
