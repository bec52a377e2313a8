#include "benchmarks/grasp/grasp_suite.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>

#include "benchmarks/flatten/flatten_suite.h"  // SourceRevision, MachineDescription
#include "benchmarks/grasp/grasp_report.h"
#include "cell/error.h"

#ifndef CB_SOURCE_DIR
#error "CB_SOURCE_DIR must be defined (the source tree, for the committed URDF and materials)"
#endif

namespace cb::bench {
namespace fs = std::filesystem;

namespace {

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

std::string DefaultUrdf() { return (fs::path(CB_SOURCE_DIR) / "urdf" / "clopema.urdf").string(); }

nlohmann::json OptionsJson(const GraspSuiteOptions& o, const std::string& urdf) {
  const auto& p = o.trial.planner;
  return {{"items", o.items},
          {"trials", o.trials},
          {"seed", o.seed},
          {"jobs", o.runner.jobs},
          {"urdf", urdf},
          {"max_attempts", o.trial.max_attempts},
          {"first_strategy", policies::GraspStrategyName(o.trial.first_strategy)},
          {"success_height", o.trial.success_height},
          {"freeze_speed", o.trial.cell.robot.freeze_speed},
          {"drops", o.trial.drop.drops},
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
           {{"width", o.trial.cell.camera.width},
            {"height", o.trial.cell.camera.height},
            {"fx", o.trial.cell.camera.fx},
            {"elevation", o.trial.cell.camera.world_T_camera.translation().z()}}}};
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
  CreateRunFolder(run_dir);
  const std::vector<GraspTrialSpec> specs = ResolveGraspTrials(options);
  GraspTrialOptions topt = options.trial;
  const std::string urdf = options.urdf.empty() ? DefaultUrdf() : options.urdf;
  if (topt.cell.urdf.empty()) topt.cell.urdf = urdf;

  nlohmann::json run = {{"suite", "grasp"},
                        {"git_revision", SourceRevision()},
                        {"date", UtcNow()},
                        {"machine", MachineDescription()},
                        {"command", options.command_line},
                        {"options", OptionsJson(options, topt.cell.urdf)}};
  nlohmann::json items = nlohmann::json::array();
  for (const auto& s : specs)
    if (s.trial == 0)
      items.push_back({{"item", s.item.name},
                       {"category", s.item.category},
                       {"material", fs::relative(s.item.material, CB_SOURCE_DIR).string()}});
  run["items"] = items;
  run["seeds"] =
      "drop seed of trial k of item i = GraspTrialSeed(seed, i, k) "
      "(benchmarks/grasp/grasp_trial.h); each record has its own";
  const fs::path run_json = fs::path(run_dir) / "run.json";
  std::ofstream(run_json) << run.dump(2) << "\n";

  std::vector<TrialJob> jobs;
  for (const auto& s : specs) {
    TrialJob job;
    job.trial_id = GraspTrialId(s.item, s.trial);
    job.failure_fields = {
        {"suite", "grasp"},           {"item", s.item.name}, {"category", s.item.category},
        {"item_index", s.item.index}, {"trial", s.trial},    {"seed", s.seed}};
    job.run = [s, topt]() { return RunGraspTrial(s, topt); };
    jobs.push_back(std::move(job));
  }
  RunnerOptions ropt = options.runner;
  ropt.label = "grasp";
  const auto t0 = std::chrono::steady_clock::now();
  const RunnerSummary summary =
      RunTrials(jobs, (fs::path(run_dir) / "trials.jsonl").string(), ropt);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Wall time of this invocation (a resumed run counts only its own part).
  run["wall_time_s"] = wall;
  run["trials_run"] = summary.run;
  run["trials_skipped"] = summary.skipped;
  run["trials_failed"] = summary.failed;
  std::ofstream(run_json) << run.dump(2) << "\n";
  spdlog::info("grasp: {} trials run ({} failed), {} skipped, {:.1f} s wall", summary.run,
               summary.failed, summary.skipped, wall);
  if (options.write_report && !StopRequested()) {
    const report::WrittenGraspReport w = report::WriteGraspReport(run_dir);
    for (const auto& warning : w.warnings) spdlog::warn("report: {}", warning);
    spdlog::info("report: {} files written in {}", w.files.size(), run_dir);
  }
  return summary;
}

}  // namespace cb::bench
