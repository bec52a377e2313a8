// clothbench run dual-arm, clothbench run garments, clothbench scenes dual-arm: the dual-arm
// flattening benchmarks of thesis 4.6.2 (docs/reports.md, "Dual-arm flattening").

#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "apps/clothbench/commands.h"
#include "apps/clothbench/run_folder.h"
#include "benchmarks/dual_arm/dual_arm_report.h"
#include "benchmarks/dual_arm/dual_arm_suite.h"
#include "benchmarks/dual_arm/states.h"
#include "cell/data_dir.h"
#include "cell/error.h"
#include "cell/io/cell_yaml.h"
#include "sim/cloth_material.h"


namespace cb::app {
namespace fs = std::filesystem;

namespace {

struct DualArmArgs {
  std::string suite = "benchmark8";
  std::string out;
  std::string resume;
  int jobs = 2;
  int repeats = 0;
  int max_iterations = bench::DualArmSuiteOptions{}.episode.max_iterations;
  std::vector<std::string> policies;
  std::vector<std::string> only;
  std::string pictures = "first";
  double interval_deg = 10.0;
  int explorations = 3;
  double pull_gain = policies::FlatteningPoseOptions().pull_gain;
  double lean_deg = policies::FlatteningPoseOptions().lean * 180.0 / 3.14159265358979323846;
  int solver_iterations = sim::ClothWorldOptions{}.solver_iterations;
  bool no_report = false;
  std::string cell;  ///< cell YAML
  ShardArgs shard;
};

void AddCommonOptions(CLI::App* c, DualArmArgs* a) {
  c->add_option("-o,--out", a->out, "run folder")->capture_default_str();
  c->add_option("--resume", a->resume, "continue the run in this folder, skipping finished trials");
  c->add_option("-j,--jobs", a->jobs, "trials run in parallel (results do not depend on it)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  c->add_option("--repeats", a->repeats,
                "trials per state and policy (0 = the suite's: benchmark8 5, others 1)")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  c->add_option("--max-iterations", a->max_iterations, "actions per trial at most")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  c->add_option("--policies", a->policies,
                "dual, single (default: the suite's; towels runs both)")
      ->delimiter(',');
  c->add_option("--only", a->only, "run only these states, e.g. exp1,exp5")->delimiter(',');
  c->add_option("--pictures", a->pictures,
                "Fig. 4.8-style pictures per iteration: all, first (repeat 1 only), none")
      ->capture_default_str();
  c->add_option("--interval-deg", a->interval_deg, "Alg. 7 direction interval d_I [deg]")
      ->capture_default_str();
  c->add_option("--explorations", a->explorations, "Alg. 7 explorations per side N_E")
      ->capture_default_str();
  c->add_option("--pull-gain", a->pull_gain,
                 "multiplies the Eq. 4.7 pulling distance (1 = the thesis's; the default pulls "
                 "the whole Gaussian cross-section, docs/policies.md)")
      ->capture_default_str();
  c->add_option("--lean-deg", a->lean_deg,
                 "sideways lean of the grippers, wrist towards the arm's base [deg]")
      ->capture_default_str();
  c->add_option("--solver-iterations", a->solver_iterations,
                 "Bullet position-solver iterations of the cloth (more: less snap-back of pulls)")
      ->check(CLI::Range(1, 200))
      ->capture_default_str();
  c->add_option("--cell", a->cell,
                 "cell YAML (docs/formats.md \"Cell YAML\"; its fields override the options above)");
  c->add_flag("--no-report", a->no_report, "do not write tables and plots at the end");
  AddShardOptions(c, &a->shard);
}

void RunSuite(const DualArmArgs& a, const std::string& suite, const std::string& command) {
  bench::DualArmSuiteOptions o;
  o.suite = suite;
  o.repeats = a.repeats;
  o.only = a.only;
  for (const auto& p : a.policies) o.modes.push_back(policies::DualArmModeFromName(p));
  o.episode.max_iterations = a.max_iterations;
  o.policy.exploration.interval = a.interval_deg * 3.14159265358979323846 / 180.0;
  o.policy.exploration.max_explorations = a.explorations;
  o.policy.poses.pull_gain = a.pull_gain;
  o.policy.poses.lean = a.lean_deg * 3.14159265358979323846 / 180.0;
  o.cell.solver_iterations = a.solver_iterations;
  if (!a.cell.empty()) io::ReadCellYaml(a.cell, &o.cell);
  o.pictures = a.pictures;
  o.runner.jobs = a.jobs;
  o.write_report = !a.no_report;
  o.command_line = command;
  const std::string dir =
      ResolveRunFolder(a.out.empty() ? "out/dual_arm/" + suite : a.out, a.resume, a.shard,
                       &o.runner);
  bench::InstallStopHandler();
  PrintRunSummary(dir, o.runner, bench::RunDualArmSuite(o, dir));
}


}  // namespace

bool DualArmReportIfDualArmRun(const std::string& run_dir) {
  if (!bench::IsDualArmRun(run_dir)) return false;
  const auto files = bench::WriteDualArmReport(run_dir);
  spdlog::info("dual-arm report: {} files", files.size());
  for (const auto& f : files) std::cout << f.string() << "\n";
  return true;
}

void RegisterDualArmCommands(CLI::App& app, int argc, char** argv) {
  const std::string command = CommandLine(argc, argv);
  CLI::App* run = app.get_subcommand("run");  // made by RegisterRunCommands

  auto da = std::make_shared<DualArmArgs>();
  auto* d = run->add_subcommand(
      "dual-arm",
      "dual-arm flattening with the URDF arms (thesis 4.6.2): --suite benchmark8 (8 "
      "single-wrinkle states x 5 repeats, Table 4.3), towels (30 towels, dual vs single arm, "
      "Table 4.4) or towels-tuning; trials.jsonl, tables, CSVs, plots and Fig. 4.8-style pictures in the run "
      "folder");
  d->add_option("--suite", da->suite,
                "benchmark8, towels (30 evaluation towels) or towels-tuning (8 towels of other "
                "seeds, for choosing constants)")
      ->check(CLI::IsMember({"benchmark8", "towels", "towels-tuning"}))
      ->capture_default_str();
  AddCommonOptions(d, da.get());
  d->callback([da, command] { RunSuite(*da, da->suite, command); });

  auto ga = std::make_shared<DualArmArgs>();
  auto* g = run->add_subcommand(
      "garments",
      "dual-arm flattening of towels, t-shirts and shorts (thesis Table 4.5: 10 trials each) on "
      "the garment presets of scenes/garments/");
  AddCommonOptions(g, ga.get());
  g->callback([ga, command] {
    std::string why;
    const std::string gdir = DataPath("scenes/garments");
    if (!bench::GarmentPresetsAvailable(gdir, &why))
      throw Error("run garments: the garment flat patterns are not in yet (" + why +
                  "); this suite needs towel, t-shirt and shorts presets in scenes/garments/");
    RunSuite(*ga, "garments", command);
  });

  CLI::App* scenes = app.get_subcommand("scenes");  // made by RegisterSimCommands
  auto sa = std::make_shared<std::pair<std::string, std::string>>("all", "");
  auto* s = scenes->add_subcommand(
      "dual-arm",
      "write the dual-arm benchmark states (scenes/dual_arm/benchmark8: 8 single wrinkles at "
      "-45..45 deg; scenes/dual_arm/towels: 30 crumpled towels; towels-tuning: 8 more) with their "
      "manifests");
  s->add_option("--suite", sa->first, "benchmark8, towels, towels-tuning or all")
      ->check(CLI::IsMember({"benchmark8", "towels", "towels-tuning", "all"}))
      ->capture_default_str();
  s->add_option("-o,--out", sa->second, "folder (default: the source tree's scenes/dual_arm)");
  s->callback([sa] {
    const std::string root =
        sa->second.empty() ? DataPath("scenes/dual_arm")
                           : sa->second;
    for (const std::string suite : {"benchmark8", "towels", "towels-tuning"}) {
      if (sa->first != "all" && sa->first != suite) continue;
      const sim::ClothMaterial material =
          suite == "benchmark8"
              ? sim::LoadMaterialYaml(
                    DataPath("scenes/materials/cotton.yaml"))
              : sim::LoadMaterialYaml((DataDir() / "scenes" / "dual_arm" /
                                       "towel.yaml")
                                          .string());
      const auto m = bench::WriteDualArmStates(suite, (fs::path(root) / suite).string(), material);
      std::cout << suite << ": " << m["states"].size() << " states in " << root << "/" << suite
                << "\n";
    }
  });
}

}  // namespace cb::app
