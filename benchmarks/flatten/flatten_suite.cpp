#include "benchmarks/flatten/flatten_suite.h"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "benchmarks/episode/pictures.h"
#include "benchmarks/report/flatten_report.h"
#include "benchmarks/states/state_files.h"
#include "benchmarks/suite/suite.h"
#include "cell/data_dir.h"
#include "cell/error.h"
#include "cell_factory/make_cell.h"

namespace cb::bench {
namespace fs = std::filesystem;

bool FlattenSuiteOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (configs != "flatten8" && configs.rfind("random:", 0) != 0)
    return fail("configs must be 'flatten8' or 'random:N', got '" + configs + "'");
  if (methods.empty()) return fail("at least one method is needed");
  if (runner.jobs < 1) return fail("jobs must be >= 1");
  std::string w;
  if (!episode.IsValid(&w)) return fail("episode: " + w);
  if (!policy.IsValid(&w)) return fail("policy: " + w);
  if (!parse.IsValid(&w)) return fail("parse: " + w);
  if (cell.camera && !cell.camera->IsValid(&w)) return fail("cell: " + w);
  return true;
}

std::vector<FlattenConfig> ResolveFlattenConfigs(const FlattenSuiteOptions& options,
                                                 const std::string& run_dir) {
  std::vector<FlattenConfig> all;
  if (options.configs == "flatten8") {
    const std::string dir = options.scenes_dir.empty()
                                ? DataPath("scenes/flatten8")
                                : options.scenes_dir;
    // the committed states' manifest (docs/formats.md, "flatten8 manifest")
    const fs::path manifest = fs::path(dir) / "manifest.json";
    std::ifstream in(manifest);
    if (!in) throw Error(manifest.string() + ": missing (make it with: clothbench scenes flatten8)");
    const nlohmann::json m = nlohmann::json::parse(in, nullptr, false);
    if (!m.is_object() || !m.contains("states") || !m["states"].is_array())
      throw Error(manifest.string() + ": not a flatten8 manifest (no 'states' array)");
    int k = 0;
    for (const auto& e : m["states"]) {
      ++k;
      if (!e.is_object() || !e.contains("file") || !e["file"].is_string() ||
          !e.value("seed", nlohmann::json()).is_number_unsigned() ||
          !e.value("drops", nlohmann::json()).is_number_integer())
        throw Error(manifest.string() + ": state " + std::to_string(k) +
                    ": needs 'file', 'seed' and 'drops'");
      all.push_back({"exp" + std::to_string(k), k, e["seed"].get<uint64_t>(),
                     e["drops"].get<int>(), (fs::path(dir) / e["file"].get<std::string>()).string()});
    }
  } else {
    const std::string n_text = options.configs.substr(7);
    int n = 0;
    try {
      n = std::stoi(n_text);
    } catch (const std::exception&) {
      throw Error("--configs random:N needs a whole number N, got '" + n_text + "'");
    }
    if (n < 1 || n > 100000) throw Error("--configs random:N needs 1 <= N <= 100000");
    // One generator draws every state's seed and drop count: the list depends only on `seed`.
    std::mt19937_64 rng(options.seed);
    std::uniform_int_distribution<int> drops(1, 5);  // thesis Fig. 3.10: 1-5 drops
    for (int k = 1; k <= n; ++k) {
      char name[32];
      std::snprintf(name, sizeof(name), "random-%04d", k);
      FlattenConfig c;
      c.name = name;
      c.index = k;
      c.seed = rng();
      c.drops = drops(rng);
      c.snapshot = (fs::path(run_dir) / "states" / (c.name + ".snap")).string();
      all.push_back(c);
    }
  }
  return PickByName(
      all, options.only, [](const FlattenConfig& c) { return c.name; }, "cloth state",
      options.configs);
}

perception::Parse PerceiveForFlattening(const Frame& frame,
                                        const perception::ParseOptions& options) {
  perception::ParseOptions opt = options;
  opt.keep_maps = false;
  opt.compute_grasps = false;  // the single-arm policy does not use them
  return perception::ParseFrame(frame, opt);
}

namespace {

nlohmann::json OptionsJson(const FlattenSuiteOptions& o, const CameraModel& camera,
                           const std::string& policy_name) {
  nlohmann::json methods = nlohmann::json::array();
  for (auto m : o.methods) methods.push_back(perception::ParseMethodName(m));
  const auto& p = o.policy.pull;
  return {{"configs", o.configs},
          {"seed", o.seed},
          {"methods", methods},
          {"max_iterations", o.episode.max_iterations},
          {"flatness_target", o.policy.flatness_target ? *o.policy.flatness_target : 100.0},
          {"jobs", o.runner.jobs},
          {"max_border_pixels", o.episode.max_border_pixels},
          // a policy from a factory has its own constants: only its name is known here
          {"policy", o.policy_factory
                         ? nlohmann::json{{"name", policy_name}}
                         : nlohmann::json{{"metres_per_score", p.metres_per_score},
                                          {"min_pull", p.min_pull},
                                          {"max_pull", p.max_pull},
                                          {"speed", p.speed},
                                          {"grasp_radius", p.grasp_radius},
                                          {"border_inset", p.border_inset}}},
          {"camera",
           {{"width", camera.width},
            {"height", camera.height},
            {"fx", camera.fx},
            {"elevation", camera.world_T_camera.translation().z()},
            {"framing", CameraFramingName(o.cell.camera_framing)}}},
          {"table_size", o.cell.table_size ? nlohmann::json(*o.cell.table_size)
                                           : nlohmann::json(nullptr)},
          {"calibration", o.parse.calibration.source},
          {"calibration_provisional", o.parse.calibration.provisional}};
}

}  // namespace

RunnerSummary RunFlattenSuite(const FlattenSuiteOptions& options, const std::string& run_dir) {
  std::string why;
  if (!options.IsValid(&why)) throw Error("flatten suite: " + why);
  if (!options.runner.list_only) CreateRunFolder((fs::path(run_dir) / "strips").string());
  const std::vector<FlattenConfig> configs = ResolveFlattenConfigs(options, run_dir);
  const bool random = options.configs != "flatten8";

  SuiteRun run;
  run.suite = random ? "flatten-random" : "flatten8";
  run.kind = "flatten";
  const std::string policy_name =
      options.policy_factory ? options.policy_factory()->Name() : "single-arm-pull";
  run.options = OptionsJson(options, options.cell.camera.value_or(CameraModel::DefaultOverhead()),
                            policy_name);
  nlohmann::json seeds = nlohmann::json::array();
  for (const auto& c : configs)
    seeds.push_back({{"config", c.name}, {"seed", c.seed}, {"drops", c.drops}});
  run.extra["configs"] = seeds;

  const std::string material =
      options.material.empty()
          ? DataPath("scenes/materials/cotton.yaml")
          : options.material;
  auto states = std::make_shared<StateFiles>();
  for (const auto& c : configs) {
    for (const auto method : options.methods) {
      const std::string mname = perception::ParseMethodName(method);
      SuiteTrial t;
      t.identity.suite = run.suite;
      t.identity.trial_id = c.name + "/" + mname;
      t.identity.config = c.name;
      t.identity.config_index = c.index;
      t.identity.seed = c.seed;
      t.identity.method = mname;
      t.identity.policy = policy_name;
      t.identity.max_iterations = options.episode.max_iterations;
      t.identity.trial = {
          {"drops", c.drops},
          {"flatness_target",
           options.policy.flatness_target ? *options.policy.flatness_target : 100.0}};
      t.run = [&options, &run_dir, states, material, random, c, method, mname]() {
        if (random)
          states->Ensure({StateRecipe::Kind::kCrumpled, material, c.seed, c.drops,
                          options.cell.solver_iterations},
                         c.snapshot);
        CellSpec spec = options.cell;
        spec.render_rgb = false;  // perception reads depth and mask only: half the cost
        spec.state.snapshot = c.snapshot;
        MadeCell made = MakeCell(spec);
        perception::ParseOptions popt = options.parse;
        popt.method = method;
        std::unique_ptr<policies::Policy> policy =
            options.policy_factory
                ? options.policy_factory()
                : std::make_unique<policies::SingleArmPullPolicy>(options.policy);
        if (!policy) throw Error("flatten suite: the policy factory returned no policy");
        const auto* built_in = dynamic_cast<const policies::SingleArmPullPolicy*>(policy.get());
        EpisodeOptions eopt = options.episode;
        if (options.write_strips)
          eopt.picture = [built_in](const Frame& f, const perception::Parse&,
                                    const policies::Decision* d, policies::HaltReason) {
            const bool pulled = built_in && d && !d->actions.empty();
            return DepthPicture(f, pulled ? &built_in->last() : nullptr);
          };
        EpisodeResult r = RunEpisode(
            *made.cell, [&popt](const Frame& f) { return PerceiveForFlattening(f, popt); },
            *policy, eopt);
        if (options.write_strips && !r.pictures.empty())
          cv::imwrite((fs::path(run_dir) / "strips" / (c.name + "_" + mname + ".png")).string(),
                      PictureStrip(r.pictures));
        return std::move(r.record);
      };
      run.trials.push_back(std::move(t));
    }
  }
  run.report = [](const std::string& dir) {
    const report::WrittenReport w = report::WriteFlattenReport(dir);
    for (const auto& warning : w.warnings) spdlog::warn("report: {}", warning);
    spdlog::info("report: {} files written in {}", w.files.size(), dir);
  };
  return RunSuite(run, run_dir, options.runner, options.command_line, options.write_report);
}

}  // namespace cb::bench
