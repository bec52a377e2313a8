// clothbench parse: perceive one depth frame (thesis ch. 3-4) and write JSON and pictures.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "apps/clothbench/commands.h"
#include "cell/error.h"
#include "cell/io/frame_io.h"
#include "perception/parse.h"
#include "perception/viz/viz.h"

namespace cb::app {
namespace {

struct ParseArgs {
  std::string input, camera, mask, method = "geometry", json, viz, calibration;
};

void RunParse(const ParseArgs& a) {
  namespace fs = std::filesystem;
  using namespace cb::perception;
  const std::string ext = fs::path(a.input).extension().string();
  if (ext == ".snap")
    throw Error(a.input + ": parsing a snapshot needs the simulator's SimCell, which this build "
                          "does not have yet; render it to depth.png + camera.yaml first");
  if (a.camera.empty()) throw Error(a.input + ": --camera CAM.yaml is required for a depth PNG");
  const Frame frame = io::LoadFrame(a.input, a.camera, a.mask);
  ParseOptions opt;
  opt.method = ParseMethodFromName(a.method);
  if (!a.calibration.empty()) opt.calibration = ReadFlatnessCalibration(a.calibration);
  const Parse p = ParseFrame(frame, opt);
  if (!a.json.empty()) {
    std::ofstream out(a.json);
    if (!out) throw Error(a.json + ": cannot write the parse JSON");
    out << ParseToJson(p) << "\n";
    if (!out) throw Error(a.json + ": write failed");
    spdlog::info("wrote {}", a.json);
  }
  if (!a.viz.empty()) {
    const auto files = viz::WriteParsePictures(a.viz, frame, p, opt.flatness);
    spdlog::info("wrote {} pictures to {}", files.size(), a.viz);
  }
  std::cout << p.Summary() << "\n";
}

}  // namespace

void RegisterPerceptionCommands(CLI::App& app) {
  auto args = std::make_shared<ParseArgs>();
  CLI::App* parse = app.add_subcommand(
      "parse", "Parse a depth frame: wrinkles, grasp candidates, flatness (JSON, pictures)");
  parse->add_option("input", args->input, "depth PNG16 [mm] (or a .snap cloth snapshot)")
      ->required();
  parse->add_option("--camera", args->camera, "camera YAML (K, D, width, height, world_T_camera)");
  parse->add_option("--mask", args->mask, "cloth mask PNG (default: every pixel with depth)");
  parse->add_option("--method", args->method, "geometry | clustering")->capture_default_str();
  parse->add_option("--json", args->json, "write the parse as JSON here");
  parse->add_option("--viz", args->viz, "write pictures (PNG) into this folder");
  parse->add_option("--calibration", args->calibration,
                    "flatness calibration YAML (default: the committed constants)");
  parse->callback([args] { RunParse(*args); });
}

}  // namespace cb::app
