// Accuracy of the simulated stereo head against the renderer's ground truth (docs/stereo.md,
// "Rendered stereo pairs"): cloth states (flat and crumpled) seen from ~1 m, the pair rendered
// by StereoRenderer, matched and triangulated by StereoHeadSensor, the depth compared per pixel
// with the left camera's exact depth. Writes results/stereo/rendered.{md,json} and pictures.
//
//   build/benchmarks/stereo/rendered_stereo_eval [--widths 640,1232] [--out results/stereo]

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cell/error.h"
#include "sim/cloth_material.h"
#include "sim/sim_cell.h"
#include "sim/snapshot.h"

namespace {

namespace fs = std::filesystem;
using cb::Frame;

struct State {
  std::string name;
  std::string what;
  std::optional<cb::sim::Snapshot> snapshot;  // empty: the flat cotton cloth
};

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

struct Errors {
  int known = 0, answered = 0;
  double median_mm = NAN, p95_mm = NAN;
  double valid_fraction() const { return known ? answered / double(known) : 0.0; }
};

// |depth - truth| over the pixels with truth inside `where` (empty: all).
Errors Compare(const cv::Mat& depth, const cv::Mat& truth, const cv::Mat& where) {
  Errors e;
  std::vector<double> err;
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      const float t = truth.at<float>(v, u);
      if (std::isnan(t) || (!where.empty() && !where.at<uint8_t>(v, u))) continue;
      ++e.known;
      const float z = depth.at<float>(v, u);
      if (std::isnan(z)) continue;
      ++e.answered;
      err.push_back(1e3 * std::abs(z - t));
    }
  e.median_mm = Quantile(err, 0.5);
  e.p95_mm = Quantile(err, 0.95);
  return e;
}

nlohmann::json ToJson(const Errors& e) {
  return {{"pixels_with_truth", e.known},
          {"answered", e.answered},
          {"valid_fraction", e.valid_fraction()},
          {"median_mm", e.median_mm},
          {"p95_mm", e.p95_mm}};
}

// Depth as a grey picture, near = bright, over [lo, hi] m; no data = red.
cv::Mat DepthPicture(const cv::Mat& depth, double lo, double hi) {
  cv::Mat out(depth.size(), CV_8UC3);
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      const float z = depth.at<float>(v, u);
      if (std::isnan(z)) {
        out.at<cv::Vec3b>(v, u) = {0, 0, 160};
        continue;
      }
      const int g = static_cast<int>(std::clamp(255.0 * (hi - z) / (hi - lo), 0.0, 255.0));
      out.at<cv::Vec3b>(v, u) = {uint8_t(g), uint8_t(g), uint8_t(g)};
    }
  return out;
}

// Horizontal disparity, colour-mapped over its range; no match = black.
cv::Mat DisparityPicture(const cv::Mat& dx) {
  double lo = 0, hi = 1;
  cv::Mat finite = dx == dx;
  cv::minMaxLoc(dx, &lo, &hi, nullptr, nullptr, finite);
  cv::Mat scaled;
  cv::Mat d = dx.clone();
  cv::patchNaNs(d, lo);
  d.convertTo(scaled, CV_8U, 255.0 / std::max(1e-6, hi - lo),
              -255.0 * lo / std::max(1e-6, hi - lo));
  cv::Mat colour;
  cv::applyColorMap(scaled, colour, cv::COLORMAP_JET);
  colour.setTo(cv::Scalar(0, 0, 0), ~finite);
  return colour;
}

cv::Mat SideBySide(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat out;
  cv::hconcat(a, b, out);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    CLI::App app{"Simulated stereo head vs the renderer's ground truth (docs/stereo.md)"};
    std::string widths_arg = "640,1232";
    std::string out_dir = std::string(CB_SOURCE_DIR) + "/results/stereo";
    std::string pictures = "state1";
    app.add_option("--widths", widths_arg,
                   "image widths of the scaled CloPeMa head, comma-separated");
    app.add_option("--out", out_dir, "where rendered.{md,json} and the pictures go");
    app.add_option("--pictures", pictures, "state whose pair, disparity and depths are saved");
    bool render_full = false;
    app.add_flag("--render-full", render_full,
                 "also time the full 4928 x 3264 head's rendering of the flat cloth (no matching)");
    CLI11_PARSE(app, argc, argv);
    std::vector<int> widths;
    {
      std::stringstream ss(widths_arg);
      std::string w;
      while (std::getline(ss, w, ',')) widths.push_back(std::stoi(w));
    }
    fs::create_directories(out_dir);
    const std::string scenes = std::string(CB_SOURCE_DIR) + "/scenes";

    std::vector<State> states;
    states.push_back(
        {"flat", "flat cotton 0.5 x 0.4 m at rest (scenes/materials/cotton.yaml)", {}});
    for (const char* s : {"state1", "state2", "state3"})
      states.push_back({s, std::string("crumpled, scenes/flatten8/") + s + ".snap",
                        cb::sim::LoadSnapshot(scenes + "/flatten8/" + s + ".snap")});
    const cb::sim::ClothMaterial cotton =
        cb::sim::LoadMaterialYaml(scenes + "/materials/cotton.yaml");

    struct Variant {
      std::string name;
      double k1, k2, noise;
    };
    const std::vector<Variant> variants = {
        {"pinhole", 0, 0, 0}, {"distorted", -0.08, 0.02, 0}, {"noise 2", 0, 0, 2.0}};

    nlohmann::json js;
    std::string command = "rendered_stereo_eval";
    for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
    js["command"] = command;
    std::string md =
        "# Simulated stereo head: depth against the renderer's ground truth\n\n"
        "Made by `build/benchmarks/stereo/" +
        command +
        "` (docs/stereo.md, \"Rendered stereo "
        "pairs\"). The CloPeMa head (StereoHeadGeometry::ClopemaHead: f 6000 px at 4928 px, "
        "baseline 0.2 m, axes crossing at 1 m; focal, baseline and vergence are assumptions) "
        "scaled to each width, its centre 1 m above the table, moved over the cloth's bounding-box "
        "centre (camera_framing follow_cloth), looking down; depth range "
        "searched 0.6-1.4 m; matcher defaults (docs/stereo.md). Error = |z - z_true| in the left "
        "camera over pixels with ground truth; valid = answered / with truth. \"cloth\" = the "
        "simulator's cloth mask of the left camera. \"distorted\": k1 = -0.08, k2 = 0.02 on both "
        "lenses; \"noise 2\": Gaussian noise of 2 grey levels on every channel of both images "
        "(seed 1); the other rows are noise-free renderings. Capture = render both + match + "
        "triangulate, wall time on a shared 2-core "
        "machine (indicative only).\n\n"
        "| state | width x height | lenses | valid (all) | median / p95 (all) [mm] | valid (cloth) "
        "| "
        "median / p95 (cloth) [mm] | capture [ms] |\n"
        "|---|---|---|---|---|---|---|---|\n";
    js["rows"] = nlohmann::json::array();
    for (int width : widths)
      for (const Variant& var : variants) {
        if (var.name != "pinhole" && width != widths.front()) continue;
        for (const State& st : states) {
          cb::sim::SimCellOptions o;
          o.sensor = cb::SensorKind::kStereoHead;
          o.framing = cb::CameraFraming::kFollowCloth;  // the head's centre over the cloth
          o.stereo.geometry = cb::sim::StereoHeadGeometry::ClopemaHead().Scaled(width);
          o.stereo.geometry.k1 = var.k1;
          o.stereo.geometry.k2 = var.k2;
          o.stereo.image_noise = var.noise;
          o.stereo.seed = 1;
          auto make = [&](const cb::sim::SimCellOptions& opt) {
            return st.snapshot ? std::make_unique<cb::sim::SimCell>(*st.snapshot, opt)
                               : std::make_unique<cb::sim::SimCell>(cotton, opt);
          };
          std::unique_ptr<cb::sim::SimCell> cell = make(o);
          std::fprintf(stderr, "rendered_stereo_eval: %s %d px %s ...\n", st.name.c_str(), width,
                       var.name.c_str());
          auto& head = dynamic_cast<cb::sim::StereoHeadSensor&>(cell->Sensor());
          const auto t0 = std::chrono::steady_clock::now();
          const Frame f = head.Capture();
          const double ms =
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                  .count();
          const cv::Mat& truth = head.last_pair().left.depth;
          const Errors all = Compare(f.depth, truth, {});
          const Errors cloth = Compare(f.depth, truth, f.mask);
          char row[512];
          std::snprintf(
              row, sizeof(row),
              "| %s | %d x %d | %s | %.1f %% | %.2f / %.2f | %.1f %% | %.2f / %.2f | %.0f |\n",
              st.name.c_str(), f.depth.cols, f.depth.rows, var.name.c_str(),
              100 * all.valid_fraction(), all.median_mm, all.p95_mm, 100 * cloth.valid_fraction(),
              cloth.median_mm, cloth.p95_mm, ms);
          md += row;
          std::fputs(row, stdout);
          nlohmann::json jr;
          jr["state"] = st.name;
          jr["state_source"] = st.what;
          jr["size"] = {f.depth.cols, f.depth.rows};
          jr["lenses"] = var.name;
          jr["k1_k2"] = {var.k1, var.k2};
          jr["image_noise_grey_levels"] = var.noise;
          jr["focal_px"] = o.stereo.geometry.focal;
          jr["baseline_m"] = o.stereo.geometry.baseline;
          jr["vergence_rad"] = o.stereo.geometry.vergence;
          jr["all"] = ToJson(all);
          jr["cloth"] = ToJson(cloth);
          jr["capture_ms"] = ms;
          jr["fault"] = f.fault;
          jr["matcher_levels"] = head.last_depth().match.levels;
          js["rows"].push_back(jr);

          if (st.name == pictures && width == widths.front() && var.name == "pinhole") {
            // the pair, the disparity, the stereo depth beside the truth, and the xtion model's
            // depth of the same cloth (its own VGA camera at the head's centre)
            cv::imwrite(out_dir + "/rendered_pair.png",
                        SideBySide(head.last_pair().left.rgb, head.last_pair().right.rgb));
            cv::imwrite(out_dir + "/rendered_disparity.png",
                        DisparityPicture(head.last_depth().match.dx));
            double lo = 0.9, hi = 1.1;
            cv::imwrite(out_dir + "/rendered_stereo_depth.png",
                        SideBySide(DepthPicture(f.depth, lo, hi), DepthPicture(truth, lo, hi)));
            cb::sim::SimCellOptions xo;
            xo.sensor = cb::SensorKind::kXtion;
            xo.framing = cb::CameraFraming::kFollowCloth;
            xo.camera = cb::sim::XtionCamera(xo.camera.world_T_camera);
            const Frame xf = make(xo)->Sensor().Capture();
            cv::imwrite(out_dir + "/rendered_xtion_depth.png", DepthPicture(xf.depth, lo, hi));
            const Errors xe = Compare(
                xf.depth,
                [&] {
                  cb::sim::SimCellOptions io;
                  io.camera = xo.camera;
                  io.framing = xo.framing;
                  return make(io)->Sensor().Capture().depth.clone();
                }(),
                xf.mask);
            char xrow[256];
            std::snprintf(xrow, sizeof(xrow),
                          "\nFor comparison, the Xtion model (docs/sensors.md, 640 x 480, fx 570.3 "
                          "px, at the head's centre) on %s, cloth pixels: valid %.1f %%, median / "
                          "p95 %.2f / %.2f mm.\n",
                          st.name.c_str(), 100 * xe.valid_fraction(), xe.median_mm, xe.p95_mm);
            js["xtion_same_cloth"] = {{"state", st.name}, {"cloth", ToJson(xe)}};
            js["pictures"] = {"rendered_pair.png (left | right)",
                              "rendered_disparity.png (horizontal disparity, jet; black = none)",
                              "rendered_stereo_depth.png (stereo | truth, 0.9-1.1 m, near "
                              "bright, red = no data)",
                              "rendered_xtion_depth.png (Xtion model, same scale)"};
            js["xtion_note"] = xrow;
          }
        }
      }
    if (js.contains("xtion_note")) md += js["xtion_note"].get<std::string>();
    if (render_full) {
      // the full head renders (both cameras, texture, no distortion); matching it is not timed
      cb::sim::SimCellOptions o;  // only for the world's meshes
      cb::sim::SimCell cell(cotton, o);
      const cb::sim::TriangleMesh table = cell.world().TableMesh(),
                                  cloth = cell.world().ClothMesh();
      cb::sim::StereoHeadGeometry g = cb::sim::StereoHeadGeometry::ClopemaHead();
      g.world_T_head = o.camera.world_T_camera;
      cb::sim::StereoRendererOptions ro;
      ro.texture.scale = 3.0 / g.focal;
      ro.texture.weave_period = 2 * ro.texture.scale;
      cb::sim::StereoRenderer r(g, ro);
      r.Render({&table, &cloth});  // the first call also builds the GL objects
      const auto t0 = std::chrono::steady_clock::now();
      const cb::sim::StereoPair pair = r.Render({&table, &cloth});
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      const Errors e = Compare(pair.left.depth, pair.left.depth, pair.left.mask);
      char line[256];
      std::snprintf(line, sizeof(line),
                    "\nThe full head (4928 x 3264) renders the flat cloth pair in %.0f ms (second "
                    "call; %d cloth pixels in the left image); matching it is not timed here.\n",
                    ms, e.known);
      md += line;
      std::fputs(line, stdout);
      js["full_head_render_ms"] = ms;
    }
    md += "\nPictures (" + pictures + ", " + std::to_string(widths.front()) +
          " px): rendered_pair.png (left | right), rendered_disparity.png, "
          "rendered_stereo_depth.png (stereo | truth, 0.9-1.1 m, near = bright, red = no data), "
          "rendered_xtion_depth.png.\n";
    std::ofstream(out_dir + "/rendered.md") << md;
    std::ofstream(out_dir + "/rendered.json") << js.dump(2) << "\n";
    std::fprintf(stderr, "rendered_stereo_eval: wrote %s/rendered.{md,json}\n", out_dir.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rendered_stereo_eval: %s\n", e.what());
    return 1;
  }
}
