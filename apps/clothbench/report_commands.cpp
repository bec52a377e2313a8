// clothbench report RUN_DIR: regenerates a flattening run's tables, CSVs, summary.json and
// plots from its trials.jsonl (and run.json) alone; see docs/reports.md.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <string>

#include "apps/clothbench/commands.h"
#include "benchmarks/report/flatten_report.h"
#include "cell/error.h"

namespace cb::app {

void RegisterReportCommands(CLI::App& app) {
  struct Args {
    std::string run_dir;
    cb::report::FlattenReportOptions options;
    bool no_png = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "report",
      "Regenerate a run's report from RUN_DIR/trials.jsonl (+ run.json), by the run's kind: "
      "flattening (flatten8: tables.md with thesis Tables 3.1, 3.2, Fig. 3.12 figures, "
      "summary.json, rni.csv, sd_differences.csv, quality.csv, iterations.csv, "
      "flatness_curves.svg, quality.svg, timings.svg), grasping (Tables 4.1, 4.2) or dual-arm "
      "(Tables 4.3-4.5); PNG copies of the plots when rsvg-convert is installed "
      "(docs/reports.md). The flattening options below apply to flattening runs only");
  cmd->add_option("RUN_DIR", args->run_dir, "run folder holding trials.jsonl")->required();
  cmd->add_option("--rni-threshold", args->options.rni_threshold,
                  "flatness [%] whose first reach is the RNI (thesis 3.7.3)")
      ->capture_default_str();
  cmd->add_option("--ci-level", args->options.ci_level,
                  "confidence level of the mean's Student t interval")
      ->capture_default_str();
  cmd->add_option("--per-experiment-max", args->options.max_per_experiment_configs,
                  "up to this many cloth states get one table column each")
      ->capture_default_str();
  cmd->add_flag("--no-png", args->no_png, "do not write PNG copies of the plots");
  cmd->callback([args] {
    args->options.write_png = !args->no_png;
    WriteRunReport(args->run_dir, args->options);
  });
}

void WriteRunReport(const std::string& run_dir, const cb::report::FlattenReportOptions& options) {
  // A grasp run has its own report (grasp_commands.cpp); everything else is a flattening run.
  if (GraspReportIfGraspRun(run_dir, options.write_png)) return;
  if (DualArmReportIfDualArmRun(run_dir)) return;  // dual_arm_commands.cpp
  std::string why;
  if (!options.IsValid(&why)) throw cb::Error("report: " + why);
  const cb::report::WrittenReport w = cb::report::WriteFlattenReport(run_dir, options);
  for (const std::string& warning : w.warnings) spdlog::warn("{}", warning);
  spdlog::info("report of {} trials ({} failed){}", w.n_trials, w.n_failed,
               w.png_written ? "" : "; no PNG copies");
  for (const auto& f : w.files) std::cout << f.string() << "\n";
}

}  // namespace cb::app
