// clothbench run flatten8, clothbench regress flatten.

#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "apps/clothbench/commands.h"
#include "apps/clothbench/run_folder.h"
#include "benchmarks/flatten/flatten_suite.h"
#include "benchmarks/flatten/regression.h"
#include "cell/error.h"
#include "cell/io/cell_yaml.h"

namespace cb::app {
namespace fs = std::filesystem;

namespace {

struct FlattenArgs {
  std::string out = "out/flatten8/run";
  std::string resume;
  int jobs = 2;
  std::string configs = "flatten8";
  uint64_t seed = 1;
  std::vector<std::string> methods = {"geometry", "clustering"};
  std::vector<std::string> only;
  int max_iterations = 30;
  double target = 100.0;
  double metres_per_score = policies::SingleArmOptions{}.metres_per_score;
  double min_pull = policies::SingleArmOptions{}.min_pull;
  double max_pull = policies::SingleArmOptions{}.max_pull;
  double camera_height = 1.0;
  std::string camera_framing = "follow_cloth";
  bool no_strips = false;
  bool no_report = false;
  std::string cell;  ///< cell YAML
};

void AddFlattenOptions(CLI::App* c, FlattenArgs* a) {
  c->add_option("-j,--jobs", a->jobs, "trials run in parallel (results do not depend on it)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  c->add_option("--configs", a->configs,
                "cloth states: 'flatten8' (the committed eight) or 'random:N' (N new ones)")
      ->capture_default_str();
  c->add_option("--seed", a->seed, "base seed of random:N states")->capture_default_str();
  c->add_option("--methods", a->methods, "perception methods (geometry, clustering)")
      ->delimiter(',')
      ->capture_default_str();
  c->add_option("--only", a->only, "run only these states, e.g. exp1,exp5")->delimiter(',');
  c->add_option("--max-iterations", a->max_iterations, "actions per trial at most")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  c->add_option("--target", a->target,
                "halt once global flatness [%] reaches this (100 = run to no wrinkle or the cap)")
      ->capture_default_str();
  c->add_option("--metres-per-score", a->metres_per_score,
                "pull length per unit wrinkle score [m] (docs/policies.md)")
      ->capture_default_str();
  c->add_option("--min-pull", a->min_pull, "shorter pulls are lengthened to this [m]")
      ->capture_default_str();
  c->add_option("--max-pull", a->max_pull,
                "longer pulls are clipped to this [m] (a gripper's reach per action)")
      ->capture_default_str();
  c->add_option("--camera-height", a->camera_height,
                "height [m] of the overhead camera (60 deg horizontal field of view, 640 x 480); "
                "1.0 sees 1.15 x 0.87 m of table, 1.4 the whole 1.6 x 1.2 m table")
      ->check(CLI::Range(0.3, 5.0))
      ->capture_default_str();
  c->add_option("--camera-framing", a->camera_framing,
                "follow_cloth: the camera moves over the cloth before each capture (the thesis's "
                "range map holds the whole cloth); fixed: it stays over the table centre")
      ->check(CLI::IsMember({"follow_cloth", "fixed"}))
      ->capture_default_str();
  c->add_option("--cell", a->cell,
                 "cell YAML (docs/formats.md \"Cell YAML\"; default: the simulated cell)");
  c->add_flag("--no-strips", a->no_strips, "do not write depth picture strips");
  c->add_flag("--no-report", a->no_report, "do not write tables and plots at the end");
}

bench::FlattenSuiteOptions SuiteOptions(const FlattenArgs& a, const std::string& command) {
  bench::FlattenSuiteOptions o;
  o.configs = a.configs;
  o.seed = a.seed;
  o.only = a.only;
  o.methods.clear();
  for (const auto& m : a.methods) o.methods.push_back(perception::ParseMethodFromName(m));
  o.episode.max_iterations = a.max_iterations;
  if (a.target < 100.0) o.policy.flatness_target = a.target;
  o.policy.pull.metres_per_score = a.metres_per_score;
  o.policy.pull.min_pull = a.min_pull;
  o.policy.pull.max_pull = a.max_pull;
  o.runner.jobs = a.jobs;
  const CameraModel d = CameraModel::DefaultOverhead();
  o.cell.camera = CameraModel::LookAt(d.width, d.height, 2.0 * std::atan(0.5 * d.width / d.fx),
                                      {0, 0, a.camera_height}, {0, 0, 0}, {0, 1, 0});
  o.cell.camera_framing = CameraFramingFromName(a.camera_framing);
  if (!a.cell.empty()) io::ReadCellYaml(a.cell, &o.cell);
  o.write_strips = !a.no_strips;
  o.write_report = !a.no_report;
  o.command_line = command;
  return o;
}


}  // namespace

void RegisterRunCommands(CLI::App& app, int argc, char** argv) {
  const std::string command = CommandLine(argc, argv);
  auto* run = app.add_subcommand("run", "run a benchmark suite");
  run->require_subcommand(1);

  static FlattenArgs flat;
  auto* f8 = run->add_subcommand(
      "flatten8",
      "the flattening benchmark (thesis 3.7): cloth states x perception methods, single-arm "
      "pulls, RNI tables, plots and trials.jsonl in the run folder");
  f8->add_option("-o,--out", flat.out, "run folder")->capture_default_str();
  f8->add_option("--resume", flat.resume,
                 "continue the run in this folder, skipping finished trials");
  AddFlattenOptions(f8, &flat);
  static ShardArgs flat_shard;
  AddShardOptions(f8, &flat_shard);
  f8->callback([command]() {
    bench::FlattenSuiteOptions o = SuiteOptions(flat, command);
    const std::string dir = ResolveRunFolder(flat.out, flat.resume, flat_shard, &o.runner);
    bench::InstallStopHandler();
    PrintRunSummary(dir, o.runner, bench::RunFlattenSuite(o, dir));
  });

  static FlattenArgs reg;
  static std::string baseline;
  static bool update = false;
  static double tol_points = bench::RegressionTolerance{}.final_global_points;
  static int tol_rni = bench::RegressionTolerance{}.rni_iterations;
  reg.out = "out/regress/flatten";
  reg.only = {"exp5", "exp7"};  // states whose RNI is above 0, so an RNI regression shows
  reg.methods = {"geometry"};
  reg.max_iterations = 8;
  auto* regress = app.add_subcommand("regress", "CI regressions against committed baselines");
  regress->require_subcommand(1);
  auto* rf = regress->add_subcommand(
      "flatten",
      "short deterministic flattening subset (default exp5, exp7 x geometry x 8 iterations) "
      "compared with a baseline; exit 1 and name the state when flattening got worse");
  rf->add_option("--baseline", baseline, "baseline JSON (results/flatten8/ci_baseline.json)")
      ->required();
  rf->add_flag("--update", update, "write the baseline from this run instead of comparing");
  rf->add_option("--tolerance-points", tol_points,
                 "with --update: allowed drop of final global flatness [% points]")
      ->capture_default_str();
  rf->add_option("--tolerance-rni", tol_rni, "with --update: allowed growth of the RNI")
      ->capture_default_str();
  rf->add_option("-o,--out", reg.out, "run folder")->capture_default_str();
  AddFlattenOptions(rf, &reg);
  rf->callback([command]() {
    bench::FlattenSuiteOptions o = SuiteOptions(reg, command);
    o.write_strips = false;
    fs::remove_all(reg.out);
    const bench::RunnerSummary s = bench::RunFlattenSuite(o, reg.out);
    if (update) {
      const nlohmann::json b =
          bench::MakeRegressionBaseline(reg.out, {tol_points, tol_rni});
      std::ofstream(baseline) << b.dump(2) << "\n";
      if (!std::ofstream(baseline, std::ios::app)) throw Error(baseline + ": cannot write");
      std::cout << "baseline written: " << baseline << " (" << s.run << " trials)\n";
      return;
    }
    const auto checks = bench::CompareWithBaseline(reg.out, baseline);
    int bad = 0;
    for (const auto& c : checks) {
      std::cout << (c.regressed ? "REGRESSED " : "ok        ") << c.message << "\n";
      bad += c.regressed;
    }
    std::cout << checks.size() - bad << " passed, " << bad << " failed\n";
    if (bad) throw Error("flatness regression in " + std::to_string(bad) + " of " +
                         std::to_string(checks.size()) + " trials (see above)");
  });
}

}  // namespace cb::app
