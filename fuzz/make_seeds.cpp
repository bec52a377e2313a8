// Writes the generated part of the seed corpora of fuzz/corpus/ (docs/fuzzing.md): small
// snapshots (the committed scene states are ~60 kB, too slow to mutate), camera files, depth +
// mask PNG pairs and coarse garment patterns. The rest of the corpus is copied from scenes/,
// urdf/ and results/. Usage: cb_fuzz_make_seeds CORPUS_DIR [SHARED_DATA_DIR]

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "cell/camera_model.h"
#include "cell/io/camera_yaml.h"
#include "cell/io/depth_png.h"
#include "sim/cloth_material.h"
#include "sim/cloth_world.h"
#include "sim/garment_pattern.h"
#include "sim/snapshot.h"

namespace fs = std::filesystem;

namespace {

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// depth PNG followed by mask PNG: the input format of depth_png_fuzz
void WritePair(const fs::path& dir, const std::string& name, const cv::Mat& depth_m) {
  const fs::path tmp = dir / "tmp";
  fs::create_directories(tmp);
  cb::io::WriteDepthPng16((tmp / "d.png").string(), depth_m);
  cv::Mat mask = depth_m < 0.99f;  // cloth above the table at 1 m
  cb::io::WriteMaskPng((tmp / "m.png").string(), mask);
  std::ofstream(dir / name, std::ios::binary) << Read(tmp / "d.png") << Read(tmp / "m.png");
  std::ofstream(dir / ("depth_only_" + name), std::ios::binary) << Read(tmp / "d.png");
  fs::remove_all(tmp);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR [SHARED_DATA_DIR]\n", argv[0]);
    return 2;
  }
  const fs::path root(argv[1]);
  for (const char* d : {"snapshot", "camera_yaml", "depth_png", "garment_pattern"})
    fs::create_directories(root / d);

  // snapshots: a 3 x 3 grid in mid-fall, and a two-triangle pattern
  cb::sim::ClothMaterial grid;
  grid.name = "tiny";
  grid.nodes_x = grid.nodes_y = 3;
  {
    cb::sim::ClothWorld w(grid, cb::sim::ClothWorldOptions{}, 0.05);
    w.Step(5);
    cb::sim::SaveSnapshot((root / "snapshot" / "grid3x3.snap").string(), w);
  }
  auto strip = std::make_shared<cb::sim::GarmentPattern>();
  strip->vertices = {{0, 0}, {0.2, 0}, {0.2, 0.1}, {0, 0.1}};
  strip->triangles = {{0, 1, 2}, {0, 2, 3}};
  cb::sim::ClothMaterial garment;
  garment.name = "strip";
  garment.layers = 2;
  garment.pattern = "strip.obj";
  garment.pattern_mesh = strip;
  {
    cb::sim::ClothWorld w(garment);
    cb::sim::SaveSnapshot((root / "snapshot" / "strip_pattern.snap").string(), w);
  }

  // camera files as the simulator writes them
  cb::io::WriteCameraYaml((root / "camera_yaml" / "overhead.yaml").string(),
                          cb::CameraModel::DefaultOverhead());
  cb::CameraModel cam = cb::CameraModel::LookAt(64, 48, 1.0, {0.3, -0.2, 1.1}, {0, 0, 0},
                                                {0, 1, 0});
  cam.dist = {0.1, -0.05, 0.001, 0.002, 0.01};
  cb::io::WriteCameraYaml((root / "camera_yaml" / "look_at_distorted.yaml").string(), cam);

  // depth + mask: a synthetic bump on a table 1 m away, and a crop of a real depth map
  cv::Mat bump(24, 32, CV_32F);
  for (int r = 0; r < bump.rows; ++r)
    for (int c = 0; c < bump.cols; ++c)
      bump.at<float>(r, c) = 1.0f - 0.03f * std::exp(-0.02f * ((r - 12) * (r - 12) +
                                                                  (c - 16) * (c - 16)));
  bump.at<float>(0, 0) = std::nanf("");  // one pixel without data
  WritePair(root / "depth_png", "bump32x24.png", bump);
  if (argc > 2) {
    const fs::path real = fs::path(argv[2]) / "ctu-spread-garments" / "cloD00023.png";
    if (fs::exists(real)) {
      cv::Mat d = cb::io::ReadDepthPng16(real.string());
      cv::Mat small;
      cv::resize(d(cv::Rect(160, 120, 320, 240)), small, cv::Size(40, 30), 0, 0,
                 cv::INTER_NEAREST);
      WritePair(root / "depth_png", "ctu_cloD00023_40x30.png", small);
    }
  }

  // garment patterns: the committed outlines meshed coarsely (the committed OBJs are ~160 kB)
  cb::sim::MeshOutlineOptions mo;
  mo.spacing = 0.1;  // the coarsest the mesher allows
  for (const auto& o : cb::sim::GarmentOutlines())
    cb::sim::WritePatternObj((root / "garment_pattern" / (o.name + "_coarse.obj")).string(),
                             cb::sim::MeshOutline(o.polygon, mo), o.description);
  cb::sim::WritePatternObj((root / "garment_pattern" / "strip.obj").string(), *strip);
  return 0;
}
