// Downstream use of the clothbench library (docs/architecture.md, "Using the library"):
//   downstream OUT_DIR
// 1. makes the simulated cell on the committed flatten8 state 3 (the data folder: set
//    CLOTHBENCH_DATA_DIR to <prefix>/share/clothbench), captures a frame and writes it as a
//    depth PNG + camera YAML, as a robot's own sensor would;
// 2. reads that depth map back and parses it (geometry method);
// 3. runs one episode of the single-arm pull policy (at most 2 actions) and prints its record.
// Exit code 0 when all three worked.

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "benchmarks/episode/episode.h"
#include "cell/data_dir.h"
#include "cell/error.h"
#include "cell/io/camera_yaml.h"
#include "cell/io/depth_png.h"
#include "cell_factory/make_cell.h"
#include "perception/parse.h"
#include "policies/flattening/single_arm_policy.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: downstream OUT_DIR\n");
    return 2;
  }
  try {
    const std::filesystem::path out = argv[1];
    std::filesystem::create_directories(out);
    cb::CellSpec spec;
    spec.state.snapshot = cb::DataPath("scenes/flatten8/state3.snap");
    cb::MadeCell made = cb::MakeCell(spec);
    const cb::Frame frame = made.cell->Sensor().Capture();
    cb::io::WriteDepthPng16((out / "depth.png").string(), frame.depth);
    cb::io::WriteCameraYaml((out / "camera.yaml").string(), frame.camera);

    cb::Frame own;
    own.depth = cb::io::ReadDepthPng16((out / "depth.png").string());
    own.camera = cb::io::ReadCameraYaml((out / "camera.yaml").string());
    const cb::perception::Parse parse = cb::perception::ParseFrame(own);
    std::cout << "parsed " << (out / "depth.png").string() << ": " << parse.wrinkles.size()
              << " wrinkles, " << parse.grasps.size() << " grasp candidates\n";

    cb::policies::SingleArmPullPolicy policy;
    cb::bench::EpisodeOptions options;
    options.max_iterations = 2;
    const cb::bench::EpisodeResult r = cb::bench::RunEpisode(
        *made.cell, [](const cb::Frame& f) { return cb::perception::ParseFrame(f); }, policy,
        options);
    std::cout << "episode: " << r.record.actions << " actions, halt "
              << cb::policies::HaltName(r.record.halt) << "\n";
    std::cout << cb::bench::ToJson(r.record).dump().substr(0, 200) << "...\n";
    return r.record.status == "ok" ? 0 : 1;
  } catch (const cb::Error& e) {
    std::fprintf(stderr, "downstream: error: %s\n", e.what());
    return 1;
  }
}
