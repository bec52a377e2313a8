#include "benchmarks/dual_arm/dual_arm_suite.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <opencv2/imgcodecs.hpp>

#include "benchmarks/dual_arm/dual_arm_report.h"
#include "benchmarks/dual_arm/states.h"
#include "benchmarks/flatten/flatten_suite.h"
#include "cell/error.h"
#include "sim/snapshot.h"

#ifndef CB_SOURCE_DIR
#error "CB_SOURCE_DIR must be defined (the source tree, for the committed scenes and URDF)"
#endif

namespace cb::bench {
namespace fs = std::filesystem;

namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

std::string ScenesDir(const DualArmSuiteOptions& o) {
  return o.scenes_dir.empty() ? (fs::path(CB_SOURCE_DIR) / "scenes" / "dual_arm").string()
                              : o.scenes_dir;
}
std::string GarmentsDir(const DualArmSuiteOptions& o) {
  return o.garments_dir.empty() ? (fs::path(CB_SOURCE_DIR) / "scenes" / "garments").string()
                                : o.garments_dir;
}

// The garment presets of the garments suite: (group, file name candidates).
const std::vector<std::pair<std::string, std::vector<std::string>>>& GarmentFiles() {
  static const std::vector<std::pair<std::string, std::vector<std::string>>> files = {
      {"towel", {"towel.yaml"}},
      {"tshirt", {"tshirt.yaml", "t-shirt.yaml", "t_shirt.yaml"}},
      {"shorts", {"shorts.yaml", "pants.yaml"}}};
  return files;
}

std::string FindGarment(const std::string& dir, const std::vector<std::string>& names) {
  for (const auto& n : names)
    if (fs::exists(fs::path(dir) / n)) return (fs::path(dir) / n).string();
  return "";
}

nlohmann::json ReadManifest(const std::string& dir) {
  const fs::path p = fs::path(dir) / "manifest.json";
  std::ifstream in(p);
  if (!in) throw Error(p.string() + ": missing (make it with: clothbench scenes dual-arm)");
  nlohmann::json m = nlohmann::json::parse(in, nullptr, false);
  if (!m.is_object() || !m.contains("states") || !m["states"].is_array())
    throw Error(p.string() + ": not a dual-arm states manifest (no 'states' array)");
  return m;
}

// Makes on-demand garment states once, even when trials ask at the same time.
class StateMaker {
 public:
  void Ensure(const DualArmTrialConfig& c, const sim::ClothWorldOptions& world) {
    std::mutex* m;
    {
      std::lock_guard<std::mutex> lock(map_mu_);
      m = &per_state_[c.snapshot];
    }
    std::lock_guard<std::mutex> lock(*m);
    if (fs::exists(c.snapshot)) return;
    const sim::ClothMaterial material = sim::LoadMaterialYaml(c.material);
    const sim::Snapshot s = MakeTowelState(material, c.state_seed, world);
    fs::create_directories(fs::path(c.snapshot).parent_path());
    const std::string tmp = c.snapshot + ".tmp";
    sim::SaveSnapshot(tmp, s.material, s.state);
    fs::rename(tmp, c.snapshot);
  }

 private:
  std::mutex map_mu_;
  std::map<std::string, std::mutex> per_state_;
};

}  // namespace

bool GarmentPresetsAvailable(const std::string& dir, std::string* why) {
  std::string missing;
  for (const auto& [group, names] : GarmentFiles())
    if (FindGarment(dir, names).empty()) missing += (missing.empty() ? "" : ", ") + names[0];
  if (missing.empty()) return true;
  if (why) *why = dir + ": no garment preset " + missing;
  return false;
}

bool DualArmSuiteOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (suite != "benchmark8" && suite != "towels" && suite != "garments")
    return fail("suite must be benchmark8, towels or garments, got '" + suite + "'");
  if (repeats < 0 || repeats > 1000) return fail("repeats must be in [0, 1000]");
  if (pictures != "all" && pictures != "first" && pictures != "none")
    return fail("pictures must be all, first or none");
  if (runner.jobs < 1) return fail("jobs must be >= 1");
  std::string w;
  if (!loop.IsValid(&w)) return fail("loop: " + w);
  if (!parse.IsValid(&w)) return fail("parse: " + w);
  return true;
}

std::vector<DualArmTrialConfig> ResolveDualArmTrials(const DualArmSuiteOptions& o,
                                                     const std::string& run_dir) {
  std::vector<DualArmTrialConfig> states;
  if (o.suite == "benchmark8" || o.suite == "towels") {
    const std::string dir = (fs::path(ScenesDir(o)) / o.suite).string();
    const nlohmann::json m = ReadManifest(dir);
    int k = 0;
    for (const auto& s : m["states"]) {
      DualArmTrialConfig c;
      c.index = ++k;
      c.state = s.value("name", "state" + std::to_string(k));
      c.group = o.suite == "benchmark8" ? "benchmark8" : "towel";
      c.snapshot = (fs::path(dir) / s.value("file", "")).string();
      c.angle_deg = s.value("angle_deg", 0.0);
      c.state_seed = s.value("seed", uint64_t{0});
      states.push_back(c);
    }
  } else {
    const std::string gdir = GarmentsDir(o);
    std::string why;
    if (!GarmentPresetsAvailable(gdir, &why))
      throw Error("run garments needs the garment presets of scenes/garments/ (towel, t-shirt, "
                  "shorts flat patterns): " + why);
    for (const auto& [group, names] : GarmentFiles()) {
      for (int k = 1; k <= 10; ++k) {
        DualArmTrialConfig c;
        c.index = k;
        c.group = group;
        c.state = group + std::to_string(k);
        c.material = FindGarment(gdir, names);
        c.state_seed = 200 + k;
        c.snapshot = (fs::path(run_dir) / "states" / (c.state + ".snap")).string();
        states.push_back(c);
      }
    }
  }
  states = PickByName(
      states, o.only, [](const DualArmTrialConfig& c) { return c.state; }, "state",
      "suite " + o.suite);
  std::vector<policies::DualArmMode> modes = o.modes;
  if (modes.empty()) {
    modes = {policies::DualArmMode::kDual};
    if (o.suite == "towels") modes.push_back(policies::DualArmMode::kSingle);
  }
  const int repeats = o.repeats > 0 ? o.repeats : (o.suite == "benchmark8" ? 5 : 1);
  std::vector<DualArmTrialConfig> trials;
  for (const auto& s : states)
    for (auto mode : modes)
      for (int r = 1; r <= repeats; ++r) {
        DualArmTrialConfig c = s;
        c.mode = mode;
        c.repeat = r;
        c.trial_id = c.state + "/" + policies::DualArmModeName(mode) + "/r" + std::to_string(r);
        trials.push_back(c);
      }
  return trials;
}

nlohmann::json RunDualArmTrial(const DualArmTrialConfig& c, const DualArmSuiteOptions& o,
                               const std::string& run_dir) {
  sim::Snapshot snap = sim::LoadSnapshot(c.snapshot);
  // repeats differ by a seeded rigid perturbation (the simulation is deterministic)
  Perturbation pert;
  pert.seed = RepeatSeed(c.index + (c.group == "tshirt" ? 100 : c.group == "shorts" ? 200 : 0),
                         c.repeat);
  PerturbState(&snap.state, &pert);
  sim::SimCellOptions copt = o.cell;
  if (copt.urdf.empty()) copt.urdf = (fs::path(CB_SOURCE_DIR) / "urdf" / "clopema.urdf").string();
  copt.render.render_rgb = false;  // perception reads depth and mask only
  sim::SimCell cell(snap, copt);
  const robot::RobotModel* model = cell.robot_model();
  if (!model) throw Error("the simulated cell has no arms (" + copt.urdf + ")");
  perception::ParseOptions popt = o.parse;
  popt.method = perception::ParseMethod::kGeometry;  // triplets give Eq. 4.6 and 4.7
  popt.keep_maps = false;
  popt.compute_grasps = false;
  // coverage relative to this cloth's own flat area (the calibration's measured area is the
  // cotton cloth's; towels and garments differ, and a garment's coverage would exceed 1)
  popt.calibration.flat_area = snap.material.FlatArea();
  DualArmLoopOptions lopt = o.loop;
  lopt.policy.mode = c.mode;
  lopt.keep_pictures = o.pictures == "all" || (o.pictures == "first" && c.repeat == 1);
  DualArmTrialResult r = RunDualArmLoop(
      cell, *model, [&popt](const Frame& f) { return perception::ParseFrame(f, popt); }, lopt);
  nlohmann::json rec = {{"suite", o.suite},
                        {"trial_id", c.trial_id},
                        {"config", c.state},
                        {"config_index", c.index},
                        {"group", c.group},
                        {"repeat", c.repeat},
                        {"angle_deg", c.angle_deg},
                        {"state_seed", c.state_seed},
                        {"flat_area", popt.calibration.flat_area},
                        {"perturbation",
                         {{"seed", pert.seed},
                          {"rotation_deg", pert.rotation * kRadToDeg},
                          {"shift", {pert.shift.x(), pert.shift.y()}}}}};
  rec.update(r.record);
  if (!r.pictures.empty()) {
    std::string stem = c.state + "_" + policies::DualArmModeName(c.mode) + "_r" +
                       std::to_string(c.repeat);
    const fs::path dir = fs::path(run_dir) / "pictures" / stem;
    fs::create_directories(dir);
    for (size_t k = 0; k < r.pictures.size(); ++k) {
      char name[32];
      std::snprintf(name, sizeof(name), "iter%02zu.png", k);
      cv::imwrite((dir / name).string(), r.pictures[k]);
    }
  }
  return rec;
}

RunnerSummary RunDualArmSuite(const DualArmSuiteOptions& options, const std::string& run_dir) {
  std::string why;
  if (!options.IsValid(&why)) throw Error("dual-arm suite: " + why);
  CreateRunFolder(run_dir);
  const std::vector<DualArmTrialConfig> trials = ResolveDualArmTrials(options, run_dir);
  const auto& pol = options.loop.policy;
  nlohmann::json run = {
      {"suite", options.suite},
      {"kind", "dual_arm"},
      {"git_revision", SourceRevision()},
      {"date", UtcNow()},
      {"machine", MachineDescription()},
      {"command", options.command_line},
      {"options",
       {{"repeats", options.repeats},
        {"jobs", options.runner.jobs},
        {"max_iterations", options.loop.max_iterations},
        {"halt_distance", pol.halt_distance},
        {"exploration_interval_deg", pol.exploration.interval * kRadToDeg},
        {"exploration_per_side", pol.exploration.max_explorations},
        {"lean_deg", pol.poses.lean * kRadToDeg},
        {"touch_height", pol.poses.touch_height},
        {"freeze_speed", options.cell.robot.freeze_speed},
        {"solver_iterations", options.cell.world.solver_iterations},
        {"pull_gain", pol.poses.pull_gain},
        {"grasp_inset", pol.poses.grasp_inset},
        {"lift", pol.poses.lift},
        {"contour_radius_px", pol.geometry.contour_radius_px},
        {"max_border_pixels", options.loop.max_border_pixels},
        {"camera",
         {{"width", options.cell.camera.width},
          {"height", options.cell.camera.height},
          {"fx", options.cell.camera.fx},
          {"elevation", options.cell.camera.world_T_camera.translation().z()}}}}}};
  nlohmann::json list = nlohmann::json::array();
  for (const auto& t : trials)
    list.push_back({{"trial_id", t.trial_id}, {"snapshot", fs::path(t.snapshot).filename()},
                    {"state_seed", t.state_seed}, {"repeat", t.repeat}});
  run["trials"] = list;
  const fs::path run_json = fs::path(run_dir) / "run.json";
  std::ofstream(run_json) << run.dump(2) << "\n";

  StateMaker maker;
  std::vector<TrialJob> jobs;
  for (const auto& c : trials) {
    TrialJob job;
    job.trial_id = c.trial_id;
    job.failure_fields = {{"suite", options.suite},  {"config", c.state},
                          {"config_index", c.index}, {"group", c.group},
                          {"repeat", c.repeat},      {"policy", policies::DualArmModeName(c.mode)},
                          {"max_iterations", options.loop.max_iterations}};
    job.run = [&, c]() {
      if (!c.material.empty()) maker.Ensure(c, options.cell.world);
      return RunDualArmTrial(c, options, run_dir);
    };
    jobs.push_back(std::move(job));
  }
  RunnerOptions ropt = options.runner;
  ropt.label = "dual-arm " + options.suite;
  const auto t0 = std::chrono::steady_clock::now();
  const RunnerSummary summary = RunTrials(jobs, (fs::path(run_dir) / "trials.jsonl").string(), ropt);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  run["wall_time_s"] = wall;
  run["trials_run"] = summary.run;
  run["trials_skipped"] = summary.skipped;
  run["trials_failed"] = summary.failed;
  std::ofstream(run_json) << run.dump(2) << "\n";
  spdlog::info("dual-arm {}: {} trials run ({} failed), {} skipped, {:.1f} s wall", options.suite,
               summary.run, summary.failed, summary.skipped, wall);
  if (options.write_report && !StopRequested()) {
    const auto files = WriteDualArmReport(run_dir);
    spdlog::info("report: {} files written in {}", files.size(), run_dir);
  }
  return summary;
}

}  // namespace cb::bench
