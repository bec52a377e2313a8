// clothbench simulation commands: crumple, render, scene check, scenes flatten8.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "apps/clothbench/commands.h"
#include "benchmarks/states/crumpled_state.h"
#include "cell/error.h"
#include "cell/io/frame_io.h"
#include "sim/crumple.h"
#include "sim/sim_cell.h"
#include "sim/snapshot.h"

namespace cb::app {
namespace {

namespace fs = std::filesystem;

// The default material preset: scenes/materials/cotton.yaml in the source tree when present,
// else the built-in defaults (identical values, see ClothMaterial).
sim::ClothMaterial MaterialFrom(const std::string& path) {
  if (!path.empty()) return sim::LoadMaterialYaml(path);
  return sim::ClothMaterial{};
}

}  // namespace

void RegisterSimCommands(CLI::App& app) {
  // crumple
  {
    auto* cmd = app.add_subcommand("crumple", "Crumple a flat cloth with random grasp-lift-drops");
    auto seed = std::make_shared<uint64_t>(1);
    auto drops = std::make_shared<int>(3);
    auto out = std::make_shared<std::string>();
    auto material = std::make_shared<std::string>();
    cmd->add_option("--seed", *seed, "random seed (std::mt19937_64)")->capture_default_str();
    cmd->add_option("--drops", *drops, "number of grasp-lift-drops (thesis: 1-5)")
        ->capture_default_str()
        ->check(CLI::Range(0, 50));
    cmd->add_option("--out", *out, "snapshot file to write (.snap)")->required();
    cmd->add_option("--material", *material, "material preset YAML (default: built-in cotton)");
    cmd->callback([=] {
      const sim::ClothMaterial m = MaterialFrom(*material);
      spdlog::info("crumpling '{}' with seed {} and {} drops", m.name, *seed, *drops);
      const sim::Snapshot s = sim::MakeCrumpled(m, *seed, *drops);
      sim::SaveSnapshot(*out, s.material, s.state);
      spdlog::info("wrote {} (t = {:.2f} s simulated)", *out, s.state.time);
    });
  }
  // render
  {
    auto* cmd =
        app.add_subcommand("render", "Render a snapshot: depth PNG, mask, RGB, camera, PLY");
    auto snap = std::make_shared<std::string>();
    auto out = std::make_shared<std::string>();
    auto width = std::make_shared<int>(640);
    auto height = std::make_shared<int>(480);
    cmd->add_option("snapshot", *snap, "snapshot file (.snap)")->required();
    cmd->add_option("--out", *out, "output folder")->required();
    cmd->add_option("--width", *width, "image width [px]")
        ->capture_default_str()
        ->check(CLI::Range(16, 8192));
    cmd->add_option("--height", *height, "image height [px]")
        ->capture_default_str()
        ->check(CLI::Range(16, 8192));
    cmd->callback([=] {
      const sim::Snapshot s = sim::LoadSnapshot(*snap);
      sim::SimCellOptions o;
      o.camera = CameraModel::DefaultOverhead(*width, *height);
      sim::SimCell cell(s, o);
      const Frame f = cell.Sensor().Capture();
      io::SaveFrame(*out, f);
      spdlog::info("wrote {} ({} x {})", *out, *width, *height);
    });
  }
  // scene check
  {
    auto* scene = app.add_subcommand("scene", "Scene and material files");
    scene->require_subcommand(1);
    auto* check = scene->add_subcommand("check", "Validate a material YAML (line-numbered errors)");
    auto file = std::make_shared<std::string>();
    check->add_option("file", *file, "material YAML file")->required();
    check->callback([=] {
      const std::vector<std::string> errors = sim::CheckMaterialYaml(*file);
      for (const auto& e : errors) std::cout << e << "\n";
      if (!errors.empty())
        throw Error(*file + ": " + std::to_string(errors.size()) + " problem(s)");
      std::cout << *file << ": ok\n";
    });
  }
  // scenes flatten8
  {
    auto* scenes = app.add_subcommand("scenes", "Benchmark scene sets");
    scenes->require_subcommand(1);
    auto* f8 = scenes->add_subcommand(
        "flatten8", "Generate the eight crumpled states of the flattening benchmark (Fig. 3.10)");
    auto out = std::make_shared<std::string>();
    auto material = std::make_shared<std::string>();
    f8->add_option("--out", *out, "output folder")->required();
    f8->add_option("--material", *material, "material preset YAML (default: built-in cotton)");
    f8->callback([=] {
      const sim::ClothMaterial m = MaterialFrom(*material);
      fs::create_directories(*out);
      nlohmann::json manifest;
      manifest["format"] = "clothbench flatten8 manifest";
      manifest["version"] = 1;
      manifest["material"] = m.name;
      manifest["material_file"] = material->empty() ? "(built-in cotton)" : *material;
      manifest["snapshot_version"] = sim::kSnapshotVersion;
      const auto plan = sim::Flatten8Plan();
      for (size_t k = 0; k < plan.size(); ++k) {
        const auto& e = plan[k];
        int drops = 0;
        const sim::Snapshot s = bench::MakeCrumpledState(m, e.seed, e.drops, {}, &drops);
        spdlog::info("state {}/{}: seed {}, {} drops planned, {} done", k + 1, plan.size(), e.seed,
                     e.drops, drops);
        sim::SaveSnapshot((fs::path(*out) / e.file).string(), s.material, s.state);
        manifest["states"].push_back(
            {{"file", e.file}, {"seed", e.seed}, {"planned_drops", e.drops}, {"drops", drops}});
      }
      std::ofstream(fs::path(*out) / "manifest.json") << manifest.dump(2) << "\n";
      spdlog::info("wrote {}/manifest.json", *out);
    });
  }
}

}  // namespace cb::app
