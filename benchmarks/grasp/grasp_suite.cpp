#include "benchmarks/grasp/grasp_suite.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>

#include "benchmarks/grasp/grasp_report.h"
#include "benchmarks/suite/suite.h"
#include "cell/data_dir.h"
#include "cell/error.h"

namespace cb::bench {
namespace fs = std::filesystem;

namespace {

std::string DefaultUrdf() { return DataPath("urdf/clopema.urdf"); }

nlohmann::json OptionsJson(const GraspSuiteOptions& o, const std::string& urdf) {
  const auto& p = o.trial.policy.planner;
  const CameraModel camera = o.trial.cell.camera.value_or(CameraModel::DefaultOverhead());
  return {{"items", o.items},
          {"trials", o.trials},
          {"seed", o.seed},
          {"jobs", o.runner.jobs},
          {"urdf", urdf},
          {"max_attempts", o.trial.policy.max_attempts},
          {"first_strategy", policies::GraspStrategyName(o.trial.policy.first_strategy)},
          {"success_height", o.trial.success_height},
          {"freeze_speed", o.trial.cell.freeze_speed.value_or(0.0)},
          {"drops", o.trial.drops},
          {"planner",
           {{"approach_distance", p.poses.approach_distance},
            {"opening", p.poses.opening},
            {"min_tool_height", p.poses.min_tool_height},
            {"min_depth", p.poses.min_depth},
            {"lift_height", p.lift_height},
            {"hold_time", p.hold_time},
            {"gripper_time", p.gripper_time},
            {"max_candidates", p.max_candidates},
            {"exclusion_radius", p.exclusion_radius},
            {"try_both_arms", p.try_both_arms},
            {"tool_speed", p.trajectory.max_tool_speed},
            {"velocity_scale", p.trajectory.velocity_scale},
            {"transfer_tool_speed", p.transfer.max_tool_speed},
            {"transfer_velocity_scale", p.transfer.velocity_scale}}},
          {"camera",
           {{"width", camera.width},
            {"height", camera.height},
            {"fx", camera.fx},
            {"elevation", camera.world_T_camera.translation().z()}}}};
}

}  // namespace

bool GraspSuiteOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (trials < 1 || trials > 100000) return fail("trials must be in [1, 100000]");
  if (runner.jobs < 1) return fail("jobs must be >= 1");
  GraspTrialOptions t = trial;
  if (t.cell.urdf.empty()) t.cell.urdf = urdf.empty() ? DefaultUrdf() : urdf;
  std::string w;
  if (!t.IsValid(&w)) return fail("trial: " + w);
  return true;
}

std::vector<GraspTrialSpec> ResolveGraspTrials(const GraspSuiteOptions& options) {
  const std::vector<GraspItem> all =
      LoadGraspItems(options.index.empty() ? DefaultGraspIndexPath() : options.index);
  std::vector<GraspTrialSpec> specs;
  for (const auto& item : SelectGraspItems(all, options.items))
    for (int k = 0; k < options.trials; ++k)
      specs.push_back({item, k, GraspTrialSeed(options.seed, item.index, k)});
  return specs;
}

RunnerSummary RunGraspSuite(const GraspSuiteOptions& options, const std::string& run_dir) {
  std::string why;
  if (!options.IsValid(&why)) throw Error("grasp suite: " + why);
  const std::vector<GraspTrialSpec> specs = ResolveGraspTrials(options);
  GraspTrialOptions topt = options.trial;
  const std::string urdf = options.urdf.empty() ? DefaultUrdf() : options.urdf;
  if (topt.cell.urdf.empty()) topt.cell.urdf = urdf;

  SuiteRun run;
  run.suite = "grasp";
  run.kind = "grasp";
  run.options = OptionsJson(options, topt.cell.urdf);
  nlohmann::json items = nlohmann::json::array();
  for (const auto& s : specs)
    if (s.trial == 0)
      items.push_back({{"item", s.item.name},
                       {"category", s.item.category},
                       {"material", fs::path(s.item.material).filename().string()}});
  run.extra["items"] = items;
  run.extra["seeds"] =
      "drop seed of trial k of item i = GraspTrialSeed(seed, i, k) "
      "(benchmarks/grasp/grasp_trial.h); each record has its own";
  for (const auto& s : specs) {
    SuiteTrial t;
    t.identity = GraspTrialIdentity(s, topt);
    t.run = [s, topt]() { return RunGraspTrial(s, topt); };
    run.trials.push_back(std::move(t));
  }
  run.report = [](const std::string& dir) {
    const report::WrittenGraspReport w = report::WriteGraspReport(dir);
    for (const auto& warning : w.warnings) spdlog::warn("report: {}", warning);
    spdlog::info("report: {} files written in {}", w.files.size(), dir);
  };
  return RunSuite(run, run_dir, options.runner, options.command_line, options.write_report);
}

}  // namespace cb::bench
