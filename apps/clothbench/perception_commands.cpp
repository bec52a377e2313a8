// clothbench parse: perceive one depth frame (thesis ch. 3-4) and write JSON and pictures.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <cmath>
#include <memory>

#include "apps/clothbench/commands.h"
#include "cell/cell_spec.h"
#include "cell/error.h"
#include "cell/io/frame_io.h"
#include "perception/parse.h"
#include "perception/viz/viz.h"
#include "sim/cloth_material.h"
#include "sim/crumple.h"
#include "sim/sim_cell.h"
#include "sim/snapshot.h"

namespace cb::app {
namespace {

struct ParseArgs {
  std::string input, camera, mask, method = "geometry", json, viz, calibration;
  std::string sensor = "ideal";
  std::uint64_t sensor_seed = 0;
};

void RunParse(const ParseArgs& a) {
  namespace fs = std::filesystem;
  using namespace cb::perception;
  const std::string ext = fs::path(a.input).extension().string();
  Frame frame;
  SensorKind sensor;
  try {
    sensor = SensorKindFromName(a.sensor);
  } catch (const Error& e) {
    throw Error(std::string("--sensor: ") + e.what());
  }
  if (sensor == SensorKind::kStereoHead)
    throw Error("--sensor stereo-head: not available to parse (the head renders its own pair in "
                "a cell: sensor: stereo-head in a cell YAML, docs/sensors.md); choose ideal or "
                "xtion");
  if (ext == ".snap") {
    // A cloth snapshot: the simulated cell's virtual camera renders it (default overhead), or
    // the xtion model on top of it (docs/sensors.md).
    sim::SimCellOptions so;
    so.sensor = sensor;
    so.sensor_seed = a.sensor_seed;
    if (sensor == SensorKind::kXtion) so.camera = sim::XtionCamera(so.camera.world_T_camera);
    sim::SimCell cell(sim::LoadSnapshot(a.input), so);
    frame = cell.Sensor().Capture();
  } else {
    if (a.camera.empty()) throw Error(a.input + ": --camera CAM.yaml is required for a depth PNG");
    frame = io::LoadFrame(a.input, a.camera, a.mask);
    // a depth map from a Kinect-class sensor: its noise model (docs/sensors.md)
    if (sensor == SensorKind::kXtion) frame.noise = DepthNoise::Kinect(frame.camera.fx);
  }
  // A frame without a pixel to perceive gives an empty parse with undefined (NaN) flatness
  // (docs/perception.md); it is most often a wrong file, so say which instead of only "nan %".
  int with_depth = 0, selected = 0;
  for (int r = 0; r < frame.depth.rows; ++r)
    for (int c = 0; c < frame.depth.cols; ++c)
      if (std::isfinite(frame.depth.at<float>(r, c))) {
        ++with_depth;
        if (frame.mask.empty() || frame.mask.at<uint8_t>(r, c) != 0) ++selected;
      }
  if (with_depth == 0) {
    spdlog::warn("{}{}; the parse is empty", a.input,
                 ext == ".snap" ? ": the rendered frame has no pixel with depth"
                                : ": no valid depth (every pixel is 0 = no data)");
  } else if (selected == 0) {
    spdlog::warn("{}: {} selects no pixel with depth; the parse is empty",
                 a.mask.empty() ? a.input : a.mask, a.mask.empty() ? "the cloth mask" : "the mask");
  }
  ParseOptions opt;
  opt.method = ParseMethodFromName(a.method);
  if (!a.calibration.empty()) opt.calibration = ReadFlatnessCalibration(a.calibration);
  const Parse p = ParseFrame(frame, opt);
  if (!frame.noise.None() && frame.mask.empty()) {
    if (p.depth_mask.ok)
      spdlog::info("cloth mask from depth: {} px above the table plane (table rms {:.1f} mm)",
                   cv::countNonZero(p.depth_mask.mask), p.depth_mask.table_rms * 1e3);
    else
      spdlog::warn("{}: cloth mask from depth: {}; the parse is empty", a.input,
                   p.depth_mask.reason);
  }
  if (!a.json.empty()) {
    std::ofstream out(a.json);
    if (!out) throw Error(a.json + ": cannot write the parse JSON");
    out << ParseToJson(p) << "\n";
    if (!out) throw Error(a.json + ": write failed");
    spdlog::info("wrote {}", a.json);
  }
  if (!a.viz.empty()) {
    Frame shown = frame;  // the pictures show the depth-only mask when the parse made one
    if (p.depth_mask.ok && frame.mask.empty()) shown.mask = p.depth_mask.mask;
    const auto files = viz::WriteParsePictures(a.viz, shown, p, opt.flatness);
    spdlog::info("wrote {} pictures to {}", files.size(), a.viz);
  }
  std::cout << p.Summary() << "\n";
}

struct CalibrateArgs {
  std::string material, out = "results/calibration/flatness.yaml";
  int drops = 20;
  uint64_t seed = 1;
};

// Thesis 3.7.2: 100 % = a flat cloth, 0 % = the worst state over 20 grasp-and-drops.
// Global: the instability of the flat cloth and the largest over the drops (the simulated
// camera's FlatnessOptions, ForDepthNoise(0)). Local: ln(Eq. 4.6 volume [mm^3]) of the largest
// wrinkle of the geometry parser, which measures the local flatness of both methods; its 100 %
// anchor is derived, not measured: ln(MinimumDetectableVolume) of the parser's options.
void RunCalibrateFlatness(const CalibrateArgs& a) {
  using namespace cb::perception;
  if (a.drops < 1) throw Error("calibrate flatness: --drops must be >= 1");
  const sim::ClothMaterial material =
      a.material.empty() ? sim::ClothMaterial{} : sim::LoadMaterialYaml(a.material);
  sim::SimCell cell(material);
  ParseOptions geo;
  geo.compute_flatness = false;
  geo.compute_grasps = false;
  geo.keep_maps = false;
  const FlatnessOptions fo = FlatnessOptions::ForDepthNoise(0);  // the noise-free sim camera
  const double log_min_volume = std::log(MinimumDetectableVolume(geo.wrinkles) * 1e9);
  auto largest_log_volume = [&](const Frame& f) {
    double v = 0;
    for (const Wrinkle& w : ParseFrame(f, geo).wrinkles) v = std::max(v, Eq46Volume(w));
    return v > 0 ? std::log(v * 1e9) : -1e300;  // [ln mm^3]
  };
  const Frame flat = cell.Sensor().Capture();
  FlatnessCalibration c;
  c.global_flat = GlobalInstability(flat, fo);
  // A wrinkle on the flat cloth would raise the anchor (and say the flat state is not flat).
  const double flat_local = largest_log_volume(flat);
  if (flat_local > log_min_volume)
    spdlog::warn("the flat cloth has a wrinkle of ln volume {:.2f} (> ln min {:.2f})", flat_local,
                 log_min_volume);
  c.local_flat = std::max(log_min_volume, flat_local);
  c.flat_area = VisibleArea(flat);
  c.global_worst = c.global_flat;
  c.local_worst = c.local_flat;
  for (int k = 1; k <= a.drops; ++k) {
    sim::CrumpleOptions co;
    // The scale was measured with lifts of 0.08-0.20 m and stays that scale: the benchmark's
    // harder states may read below its 0 % (clamped; docs/perception.md "Flatness scale").
    co.lift = sim::CrumpleLift::kRange;
    co.seed = a.seed + uint64_t(k - 1);
    co.drops = 1;
    const sim::CrumpleResult r = sim::Crumple(&cell.world(), co);
    if (!r.ok) throw Error("calibrate flatness: drop " + std::to_string(k) + ": " + r.reason);
    const Frame f = cell.Sensor().Capture();
    const double g = GlobalInstability(f, fo), l = largest_log_volume(f);
    if (std::isfinite(g)) c.global_worst = std::max(c.global_worst, g);
    c.local_worst = std::max(c.local_worst, l);
    spdlog::info("drop {}/{}: global instability {:.3f} nats, largest ln Eq. 4.6 volume {:.2f}",
                 k, a.drops, g, l);
  }
  c.provisional = false;
  c.source = "clothbench calibrate flatness: material '" + material.name + "', flat cloth, then " +
             std::to_string(a.drops) + " successive random grasp-lift-drops (sim::Crumple, one drop "
             "each, lifts of 0.08-0.20 m, seeds " + std::to_string(a.seed) + ".." +
             std::to_string(a.seed + uint64_t(a.drops) - 1) +
             "); worst = max over the drops; local = ln(Eq. 4.6 volume [mm^3]) of the geometry "
             "parser's largest wrinkle, 100 % at ln(its smallest admitted volume)";
  std::string why;
  if (!c.IsValid(&why)) throw Error("calibrate flatness: the measured constants are unusable: " + why);
  WriteFlatnessCalibration(a.out, c);
  std::cout << "global flat " << c.global_flat << " worst " << c.global_worst << "; local flat "
            << c.local_flat << " worst " << c.local_worst << "; flat area " << c.flat_area
            << " m^2 -> " << a.out << "\n";
}

}  // namespace

void RegisterPerceptionCommands(CLI::App& app) {
  auto cal = std::make_shared<CalibrateArgs>();
  CLI::App* calibrate = app.add_subcommand("calibrate", "Measure calibration constants");
  calibrate->require_subcommand(1);
  CLI::App* flat = calibrate->add_subcommand(
      "flatness", "Flatness 0-100 % constants from a flat cloth and 20 grasp-drops (thesis 3.7.2)");
  flat->add_option("--material", cal->material, "material preset YAML (default: built-in cotton)");
  flat->add_option("--drops", cal->drops, "grasp-lift-drops")->capture_default_str();
  flat->add_option("--seed", cal->seed, "seed of the first drop")->capture_default_str();
  flat->add_option("--out", cal->out, "calibration YAML to write")->capture_default_str();
  flat->callback([cal] { RunCalibrateFlatness(*cal); });

  auto args = std::make_shared<ParseArgs>();
  CLI::App* parse = app.add_subcommand(
      "parse", "Parse a depth frame: wrinkles, grasp candidates, flatness (JSON, pictures)");
  parse->add_option("input", args->input, "depth PNG16 [mm] (or a .snap cloth snapshot)")
      ->required();
  parse->add_option("--camera", args->camera, "camera YAML (K, D, width, height, world_T_camera)");
  parse->add_option("--mask", args->mask, "cloth mask PNG (default: every pixel with depth)");
  parse->add_option("--method", args->method, "geometry | clustering")->capture_default_str();
  parse->add_option("--sensor", args->sensor,
                    "ideal | xtion: the sensor the depth came from; xtion follows its noise "
                    "model and, without --mask, finds the cloth from depth (docs/sensors.md)")
      ->capture_default_str();
  parse->add_option("--sensor-seed", args->sensor_seed, "noise seed of --sensor xtion on a .snap")
      ->capture_default_str();
  parse->add_option("--json", args->json, "write the parse as JSON here");
  parse->add_option("--viz", args->viz, "write pictures (PNG) into this folder");
  parse->add_option("--calibration", args->calibration,
                    "flatness calibration YAML (default: the committed constants)");
  parse->callback([args] { RunParse(*args); });
}

}  // namespace cb::app
