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
#include "benchmarks/episode/pictures.h"
#include "benchmarks/states/state_files.h"
#include "benchmarks/suite/suite.h"
#include "cell/data_dir.h"
#include "cell/error.h"
#include "cell_factory/make_cell.h"

namespace cb::bench {
namespace fs = std::filesystem;

namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

std::string ScenesDir(const DualArmSuiteOptions& o) {
  return o.scenes_dir.empty() ? DataPath("scenes/dual_arm")
                              : o.scenes_dir;
}
std::string GarmentsDir(const DualArmSuiteOptions& o) {
  return o.garments_dir.empty() ? DataPath("scenes/garments")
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
  if (suite != "benchmark8" && suite != "towels" && suite != "towels-tuning" &&
      suite != "garments")
    return fail("suite must be benchmark8, towels, towels-tuning or garments, got '" + suite +
                "'");
  if (repeats < 0 || repeats > 1000) return fail("repeats must be in [0, 1000]");
  if (pictures != "all" && pictures != "first" && pictures != "none")
    return fail("pictures must be all, first or none");
  if (runner.jobs < 1) return fail("jobs must be >= 1");
  std::string w;
  if (!episode.IsValid(&w)) return fail("episode: " + w);
  if (!policy.IsValid(&w)) return fail("policy: " + w);
  if (!parse.IsValid(&w)) return fail("parse: " + w);
  return true;
}

std::vector<DualArmTrialConfig> ResolveDualArmTrials(const DualArmSuiteOptions& o,
                                                     const std::string& run_dir) {
  std::vector<DualArmTrialConfig> states;
  const bool towels = o.suite == "towels" || o.suite == "towels-tuning";
  if (o.suite == "benchmark8" || towels) {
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
    if (towels) modes.push_back(policies::DualArmMode::kSingle);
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

EpisodeRecord RunDualArmTrial(const DualArmTrialConfig& c, const DualArmSuiteOptions& o,
                              const std::string& run_dir) {
  CellSpec spec = o.cell;
  if (spec.urdf.empty()) spec.urdf = DataPath("urdf/clopema.urdf");
  spec.render_rgb = false;  // perception reads depth and mask only
  spec.state.snapshot = c.snapshot;
  // repeats differ by a seeded rigid perturbation (the simulation is deterministic)
  spec.state.perturb_seed =
      RepeatSeed(c.index + (c.group == "tshirt" ? 100 : c.group == "shorts" ? 200 : 0), c.repeat);
  MadeCell made = MakeCell(spec);
  if (!made.cell->robot_model()) throw Error("the cell has no arms (" + spec.urdf + ")");
  perception::ParseOptions popt = o.parse;
  popt.method = perception::ParseMethod::kGeometry;  // triplets give Eq. 4.6 and 4.7
  popt.keep_maps = false;
  popt.compute_grasps = false;
  // coverage relative to this cloth's own flat area where the cell knows it (the calibration's
  // measured area is the cotton cloth's; towels and garments differ, and a garment's coverage
  // would exceed 1)
  if (const GroundTruth* truth = made.cell->ground_truth())
    popt.calibration.flat_area = truth->FlatArea();
  policies::DualArmOptions pol = o.policy;
  pol.mode = c.mode;
  std::unique_ptr<policies::Policy> made_policy =
      o.policy_factory ? o.policy_factory(c.mode)
                       : std::make_unique<policies::DualArmFlatteningPolicy>(pol);
  if (!made_policy) throw Error("dual-arm suite: the policy factory returned no policy");
  policies::Policy& policy = *made_policy;
  const auto* built_in = dynamic_cast<const policies::DualArmFlatteningPolicy*>(&policy);
  EpisodeOptions eopt = o.episode;
  if (built_in && (o.pictures == "all" || (o.pictures == "first" && c.repeat == 1)))
    eopt.picture = [built_in](const Frame& f, const perception::Parse& p,
                              const policies::Decision* d, policies::HaltReason halt) {
      policies::DualArmDecision shown = d ? built_in->last() : policies::DualArmDecision{};
      // a halt decided before planning (flat, no wrinkle, cap, out of view) is named too
      if (shown.kind == "halt" && shown.halt.empty()) shown.halt = policies::HaltName(halt);
      return PlannedPosesPicture(f, p.wrinkles, shown);
    };
  EpisodeResult r = RunEpisode(
      *made.cell, [&popt](const Frame& f) { return perception::ParseFrame(f, popt); }, policy,
      eopt);
  EpisodeRecord rec = std::move(r.record);
  rec.trial = {{"flat_area", popt.calibration.flat_area},
               {"halt_distance", pol.halt_distance},
               {"preparation", made.preparation}};
  rec.result = {{"flattened", rec.status == "ok" && (rec.halt == policies::HaltReason::kFlat ||
                                                     rec.halt == policies::HaltReason::kNoWrinkle)}};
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
  if (!options.runner.list_only) CreateRunFolder(run_dir);
  const std::vector<DualArmTrialConfig> trials = ResolveDualArmTrials(options, run_dir);
  const auto& pol = options.policy;
  const CameraModel camera = options.cell.camera.value_or(CameraModel::DefaultOverhead());
  SuiteRun run;
  run.suite = options.suite;
  run.kind = "dual_arm";
  run.options = {{"repeats", options.repeats},
                 {"jobs", options.runner.jobs},
                 {"max_iterations", options.episode.max_iterations},
                 {"halt_distance", pol.halt_distance},
                 {"exploration_interval_deg", pol.exploration.interval * kRadToDeg},
                 {"exploration_per_side", pol.exploration.max_explorations},
                 {"lean_deg", pol.poses.lean * kRadToDeg},
                 {"touch_height", pol.poses.touch_height},
                 {"freeze_speed", options.cell.freeze_speed.value_or(0.0)},
                 {"solver_iterations", options.cell.solver_iterations
                                           ? nlohmann::json(*options.cell.solver_iterations)
                                           : nlohmann::json("default")},
                 {"pull_gain", pol.poses.pull_gain},
                 {"grasp_inset", pol.poses.grasp_inset},
                 {"lift", pol.poses.lift},
                 {"contour_radius_px", pol.geometry.contour_radius_px},
                 {"max_border_pixels", options.episode.max_border_pixels},
                 {"camera",
                  {{"width", camera.width},
                   {"height", camera.height},
                   {"fx", camera.fx},
                   {"elevation", camera.world_T_camera.translation().z()}}}};
  nlohmann::json list = nlohmann::json::array();
  for (const auto& t : trials)
    list.push_back({{"trial_id", t.trial_id}, {"snapshot", fs::path(t.snapshot).filename()},
                    {"state_seed", t.state_seed}, {"repeat", t.repeat}});
  run.extra["trials"] = list;

  auto states = std::make_shared<StateFiles>();
  for (const auto& c : trials) {
    SuiteTrial t;
    t.identity.suite = options.suite;
    t.identity.trial_id = c.trial_id;
    t.identity.config = c.state;
    t.identity.config_index = c.index;
    t.identity.seed = c.state_seed;
    t.identity.method = perception::ParseMethodName(perception::ParseMethod::kGeometry);
    t.identity.policy = options.policy_factory
                            ? options.policy_factory(c.mode)->Name()
                            : (c.mode == policies::DualArmMode::kDual ? "dual-arm" : "single-arm");
    t.identity.max_iterations = options.episode.max_iterations;
    t.identity.trial = {{"group", c.group},
                        {"mode", policies::DualArmModeName(c.mode)},
                        {"repeat", c.repeat},
                        {"angle_deg", c.angle_deg}};
    t.run = [&options, &run_dir, states, c]() {
      if (!c.material.empty())
        states->Ensure({StateRecipe::Kind::kTowel, c.material, c.state_seed, 0,
                        options.cell.solver_iterations},
                       c.snapshot);
      return RunDualArmTrial(c, options, run_dir);
    };
    run.trials.push_back(std::move(t));
  }
  run.report = [](const std::string& dir) {
    const auto files = WriteDualArmReport(dir);
    spdlog::info("report: {} files written in {}", files.size(), dir);
  };
  return RunSuite(run, run_dir, options.runner, options.command_line, options.write_report);
}

}  // namespace cb::bench
