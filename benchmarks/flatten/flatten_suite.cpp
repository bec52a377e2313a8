#include "benchmarks/flatten/flatten_suite.h"

#include <spdlog/spdlog.h>
#include <sys/utsname.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <thread>

#include "benchmarks/report/flatten_report.h"
#include "cell/error.h"
#include "sim/crumple.h"
#include "sim/snapshot.h"

#ifndef CB_SOURCE_DIR
#error "CB_SOURCE_DIR must be defined (the source tree, for the committed scenes)"
#endif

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
  if (!loop.IsValid(&w)) return fail("loop: " + w);
  if (!parse.IsValid(&w)) return fail("parse: " + w);
  if (!cell.IsValid(&w)) return fail("cell: " + w);
  return true;
}

std::vector<FlattenConfig> ResolveFlattenConfigs(const FlattenSuiteOptions& options,
                                                 const std::string& run_dir) {
  std::vector<FlattenConfig> all;
  if (options.configs == "flatten8") {
    const std::string dir = options.scenes_dir.empty()
                                ? (fs::path(CB_SOURCE_DIR) / "scenes" / "flatten8").string()
                                : options.scenes_dir;
    int k = 0;
    for (const auto& e : sim::Flatten8Plan()) {
      ++k;
      all.push_back({"exp" + std::to_string(k), k, e.seed, e.drops, (fs::path(dir) / e.file).string()});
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

Perceived PerceiveWithParse(const Frame& frame, const perception::ParseOptions& options) {
  perception::ParseOptions opt = options;
  opt.keep_maps = false;
  opt.compute_grasps = false;  // the single-arm policy does not use them
  const perception::Parse parse = perception::ParseFrame(frame, opt);
  Perceived p;
  p.wrinkles = parse.wrinkles;
  // Undefined flatness (no cloth in view) is recorded as NaN -> null, never as a number.
  p.global_flatness_raw = parse.flatness.global_instability;
  p.global_flatness = parse.flatness.global_percent;
  p.local_flatness_raw = parse.flatness.local_score;
  p.local_flatness = parse.flatness.local_percent;
  p.coverage = parse.flatness.coverage;
  p.flatness_ms = parse.timings.flatness_ms;
  p.stage_ms = {{"surface", parse.timings.surface_ms},
                {"wrinkles", parse.timings.wrinkles_ms},
                {"flatness", parse.timings.flatness_ms}};
  return p;
}

std::string SourceRevision() {
  const std::string cmd = "git -C '" + std::string(CB_SOURCE_DIR) +
                          "' describe --always --dirty --abbrev=12 2>/dev/null";
  std::array<char, 128> buf{};
  std::string out;
  if (FILE* f = popen(cmd.c_str(), "r")) {
    while (fgets(buf.data(), buf.size(), f)) out += buf.data();
    pclose(f);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out.empty() ? "unknown" : out;
}

std::string MachineDescription() {
  std::string cpu = "unknown CPU";
  std::ifstream info("/proc/cpuinfo");
  std::string line;
  while (std::getline(info, line))
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  long mem_kb = 0;
  std::ifstream mem("/proc/meminfo");
  while (std::getline(mem, line))
    if (line.rfind("MemTotal:", 0) == 0) mem_kb = std::stol(line.substr(9));
  utsname u{};
  uname(&u);
  char text[512];
  std::snprintf(text, sizeof(text), "%s, %u cores, %.0f GiB, %s %s", cpu.c_str(),
                std::thread::hardware_concurrency(), mem_kb / 1048576.0, u.sysname, u.release);
  return text;
}

namespace {

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

// Makes the random states' snapshots once, even when both methods' trials ask at the same time.
class StateMaker {
 public:
  explicit StateMaker(sim::ClothMaterial material) : material_(std::move(material)) {}
  void Ensure(const FlattenConfig& c, const sim::ClothWorldOptions& world) {
    std::mutex* m;
    {
      std::lock_guard<std::mutex> lock(map_mu_);
      m = &per_config_[c.name];
    }
    std::lock_guard<std::mutex> lock(*m);
    if (fs::exists(c.snapshot)) return;
    const sim::Snapshot s = sim::MakeCrumpled(material_, c.seed, c.drops, world);
    fs::create_directories(fs::path(c.snapshot).parent_path());
    const std::string tmp = c.snapshot + ".tmp";
    sim::SaveSnapshot(tmp, s.material, s.state);
    fs::rename(tmp, c.snapshot);  // a crash never leaves a half-written state behind
  }

 private:
  sim::ClothMaterial material_;
  std::mutex map_mu_;
  std::map<std::string, std::mutex> per_config_;
};

nlohmann::json OptionsJson(const FlattenSuiteOptions& o) {
  nlohmann::json methods = nlohmann::json::array();
  for (auto m : o.methods) methods.push_back(perception::ParseMethodName(m));
  const auto& p = o.loop.policy;
  return {{"configs", o.configs},
          {"seed", o.seed},
          {"methods", methods},
          {"max_iterations", o.loop.max_iterations},
          {"flatness_target", o.loop.flatness_target ? *o.loop.flatness_target : 100.0},
          {"jobs", o.runner.jobs},
          {"max_border_pixels", o.loop.max_border_pixels},
          {"policy",
           {{"metres_per_score", p.metres_per_score},
            {"min_pull", p.min_pull},
            {"max_pull", p.max_pull},
            {"speed", p.speed},
            {"grasp_radius", p.grasp_radius},
            {"border_inset", p.border_inset}}},
          {"camera",
           {{"width", o.cell.camera.width},
            {"height", o.cell.camera.height},
            {"fx", o.cell.camera.fx},
            {"elevation", o.cell.camera.world_T_camera.translation().z()}}},
          {"calibration", o.parse.calibration.source},
          {"calibration_provisional", o.parse.calibration.provisional}};
}

}  // namespace

RunnerSummary RunFlattenSuite(const FlattenSuiteOptions& options, const std::string& run_dir) {
  std::string why;
  if (!options.IsValid(&why)) throw Error("flatten suite: " + why);
  CreateRunFolder((fs::path(run_dir) / "strips").string());
  const std::vector<FlattenConfig> configs = ResolveFlattenConfigs(options, run_dir);
  const std::string suite = options.configs == "flatten8" ? "flatten8" : "flatten-random";

  nlohmann::json run = {{"suite", suite},
                        {"git_revision", SourceRevision()},
                        {"date", UtcNow()},
                        {"machine", MachineDescription()},
                        {"command", options.command_line},
                        {"options", OptionsJson(options)}};
  nlohmann::json seeds = nlohmann::json::array();
  for (const auto& c : configs)
    seeds.push_back({{"config", c.name}, {"seed", c.seed}, {"drops", c.drops}});
  run["configs"] = seeds;
  const fs::path run_json = fs::path(run_dir) / "run.json";
  std::ofstream(run_json) << run.dump(2) << "\n";

  const std::string material_path =
      options.material.empty()
          ? (fs::path(CB_SOURCE_DIR) / "scenes" / "materials" / "cotton.yaml").string()
          : options.material;
  StateMaker maker(options.configs == "flatten8" ? sim::ClothMaterial{}
                                                 : sim::LoadMaterialYaml(material_path));

  std::vector<TrialJob> jobs;
  for (const auto& c : configs) {
    for (const auto method : options.methods) {
      const std::string mname = perception::ParseMethodName(method);
      TrialJob job;
      job.trial_id = c.name + "/" + mname;
      job.failure_fields = {{"suite", suite},          {"config", c.name},
                            {"config_index", c.index}, {"config_seed", c.seed},
                            {"method", mname},         {"max_iterations", options.loop.max_iterations}};
      job.run = [&, c, method, mname, suite]() {
        if (options.configs != "flatten8") maker.Ensure(c, options.cell.world);
        sim::SimCellOptions copt = options.cell;
        copt.render.render_rgb = false;  // perception reads depth and mask only: half the cost
        sim::SimCell cell(sim::LoadSnapshot(c.snapshot), copt);
        perception::ParseOptions popt = options.parse;
        popt.method = method;
        FlattenLoopOptions lopt = options.loop;
        lopt.keep_pictures = options.write_strips;
        FlattenTrialResult r = RunFlattenLoop(
            cell, [&popt](const Frame& f) { return PerceiveWithParse(f, popt); }, lopt);
        nlohmann::json rec = {{"suite", suite},          {"trial_id", c.name + "/" + mname},
                              {"config", c.name},        {"config_index", c.index},
                              {"config_seed", c.seed},   {"method", mname}};
        rec.update(r.record);
        if (options.write_strips && !r.pictures.empty())
          cv::imwrite((fs::path(run_dir) / "strips" / (c.name + "_" + mname + ".png")).string(),
                      PictureStrip(r.pictures));
        return rec;
      };
      jobs.push_back(std::move(job));
    }
  }
  RunnerOptions ropt = options.runner;
  ropt.label = suite;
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
  spdlog::info("{}: {} trials run ({} failed), {} skipped, {:.1f} s wall", suite, summary.run,
               summary.failed, summary.skipped, wall);
  if (options.write_report && !StopRequested()) {
    const report::WrittenReport w = report::WriteFlattenReport(run_dir);
    for (const auto& warning : w.warnings) spdlog::warn("report: {}", warning);
    spdlog::info("report: {} files written in {}", w.files.size(), run_dir);
  }
  return summary;
}

}  // namespace cb::bench
