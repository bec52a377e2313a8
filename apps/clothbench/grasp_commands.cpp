// clothbench run grasp: the grasping benchmark (thesis 4.6.1, Tables 4.1 and 4.2); and the
// grasp branch of clothbench report (GraspReportIfGraspRun).

#include <spdlog/spdlog.h>

#include <filesystem>
#include <iostream>
#include <sstream>

#include "apps/clothbench/commands.h"
#include "apps/clothbench/run_folder.h"
#include "benchmarks/grasp/grasp_report.h"
#include "cell/error.h"
#include "cell/io/cell_yaml.h"
#ifdef CB_WITH_GRASP_SUITE
#include "benchmarks/grasp/grasp_suite.h"
#endif

namespace cb::app {
namespace fs = std::filesystem;

bool GraspReportIfGraspRun(const std::string& run_dir, bool write_png) {
  if (!report::IsGraspRun(run_dir)) return false;
  const report::WrittenGraspReport w = report::WriteGraspReport(run_dir, write_png);
  for (const std::string& warning : w.warnings) spdlog::warn("{}", warning);
  spdlog::info("grasp report of {} trials ({} failed){}", w.n_trials, w.n_failed,
               w.png_written ? "" : "; no PNG copies");
  for (const auto& f : w.files) std::cout << f.string() << "\n";
  return true;
}

void RegisterGraspCommands(CLI::App& app, int argc, char** argv) {
#ifdef CB_WITH_GRASP_SUITE
  const std::string command = CommandLine(argc, argv);
  CLI::App* run = app.get_subcommand("run");  // made by RegisterRunCommands
  struct Args {
    std::string out = "out/grasp/run";
    std::string resume;
    std::string items = "all";
    int trials = 20;
    int jobs = 2;
    uint64_t seed = 1;
    int max_attempts = policies::GraspingPolicyOptions{}.max_attempts;
    std::string first = "flatness";
    std::string urdf;
    std::string cell;
    bool no_report = false;
  };
  static Args a;
  auto* g = run->add_subcommand(
      "grasp",
      "the grasping benchmark (thesis 4.6.1): garments x random drops, grasp attempts with the "
      "URDF arms until success or the cap; Tables 4.1 and 4.2, CSVs, plots and trials.jsonl in "
      "the run folder");
  g->add_option("-o,--out", a.out, "run folder")->capture_default_str();
  g->add_option("--resume", a.resume, "continue the run in this folder, skipping finished trials");
  g->add_option("--items", a.items,
                "'all' or a comma-separated list of items (tshirt-1, ...) or categories (jeans)")
      ->capture_default_str();
  g->add_option("--trials", a.trials, "trials per item (thesis: 20)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  g->add_option("-j,--jobs", a.jobs, "trials run in parallel (results do not depend on it)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  g->add_option("--seed", a.seed, "base seed of the drops")->capture_default_str();
  g->add_option("--max-attempts", a.max_attempts, "grasp attempts per trial at most")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  g->add_option("--first-strategy", a.first, "strategy of the first attempt: flatness or height")
      ->capture_default_str();
  g->add_option("--urdf", a.urdf, "arms' URDF (default: urdf/clopema.urdf of the source tree)");
  g->add_option("--cell", a.cell,
                "cell YAML (docs/formats.md \"Cell YAML\"; its fields override the defaults)");
  g->add_flag("--no-report", a.no_report, "do not write tables and plots at the end");
  static ShardArgs shard;
  AddShardOptions(g, &shard);
  const std::string cmd = command;
  g->callback([cmd]() {
    bench::GraspSuiteOptions o;
    o.items = a.items;
    o.trials = a.trials;
    o.seed = a.seed;
    o.urdf = a.urdf;
    o.trial.policy.max_attempts = a.max_attempts;
    o.trial.policy.first_strategy = policies::GraspStrategyFromName(a.first);
    if (!a.cell.empty()) io::ReadCellYaml(a.cell, &o.trial.cell);
    o.runner.jobs = a.jobs;
    o.write_report = !a.no_report;
    o.command_line = cmd;
    const std::string dir = ResolveRunFolder(a.out, a.resume, shard, &o.runner);
    bench::InstallStopHandler();
    PrintRunSummary(dir, o.runner, bench::RunGraspSuite(o, dir));
  });
#else
  (void)app;
  (void)argc;
  (void)argv;
#endif
}

}  // namespace cb::app
