// stereo_eval: our C3D-style matcher (perception/stereo) beside OpenCV's StereoSGBM on two
// Middlebury pairs with ground truth shipped by Debian (docs/stereo.md, "Evaluation"):
//   Aloe (2006, full size) from opencv-doc, Motorcycle (2014, quarter size) from python3-skimage.
// Writes <out>/middlebury.md and <out>/middlebury.json.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "benchmarks/stereo/disparity_metrics.h"
#include "cell/error.h"
#include "perception/stereo/calibration.h"
#include "perception/stereo/matcher.h"
#include "perception/stereo/npy.h"

namespace {

namespace ps = cb::perception::stereo;
using cb::benchmarks::stereo::CompareDisparity;
using cb::benchmarks::stereo::DisparityErrors;

struct Pair {
  std::string name, left, right, truth_file, truth_note;
  cv::Mat l, r, truth;  // truth CV_32F, NaN unknown
  int min_d = 0, num_d = 64;
  // Z = f B / (d + doffs), when known
  double f = 0, baseline = 0, doffs = 0;
};

// StereoSGBM with the parameters OpenCV's documentation suggests (calib3d.hpp, StereoSGBM::
// create: P1 = 8 cn b^2, P2 = 32 cn b^2; uniqueness 5-15; speckle window 50-200, range 1-2).
cv::Mat RunSgbm(const Pair& p, double* ms) {
  const int block = 5, cn = 1;
  auto sgbm = cv::StereoSGBM::create(p.min_d, p.num_d, block, 8 * cn * block * block,
                                     32 * cn * block * block, /*disp12MaxDiff=*/1,
                                     /*preFilterCap=*/63, /*uniquenessRatio=*/10,
                                     /*speckleWindowSize=*/100, /*speckleRange=*/2,
                                     cv::StereoSGBM::MODE_SGBM);
  cv::Mat gl, gr, raw;
  cv::cvtColor(p.l, gl, cv::COLOR_BGR2GRAY);
  cv::cvtColor(p.r, gr, cv::COLOR_BGR2GRAY);
  const auto t0 = std::chrono::steady_clock::now();
  sgbm->compute(gl, gr, raw);
  *ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  cv::Mat d(raw.size(), CV_32F);
  for (int y = 0; y < raw.rows; ++y)
    for (int x = 0; x < raw.cols; ++x) {
      const short v = raw.at<short>(y, x);
      d.at<float>(y, x) =
          v < p.min_d * 16 ? std::numeric_limits<float>::quiet_NaN() : v / 16.0f;
    }
  return d;
}

ps::StereoOptions g_base;  // the matcher's defaults unless changed on the command line

ps::StereoOptions OursFor(const Pair& p) {
  ps::StereoOptions o = g_base;  // defaults, with the pair's disparity range (the same as SGBM's)
  o.min_dx = p.min_d;
  o.max_dx = p.min_d + p.num_d - 1;
  o.max_dy = 0;  // both pairs are rectified
  return o;
}

nlohmann::json ToJson(const DisparityErrors& e, double ms) {
  return {{"known", e.known},           {"answered", e.answered},
          {"coverage", e.coverage},     {"bad1_all", e.bad1_all},
          {"bad2_all", e.bad2_all},     {"bad1_answered", e.bad1_answered},
          {"bad2_answered", e.bad2_answered}, {"mae_answered_px", e.mae_answered},
          {"wall_ms", ms}};
}

double Median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

void SaveColour(const cv::Mat& d, double lo, double hi, const std::string& path) {
  cv::Mat u8(d.size(), CV_8U, cv::Scalar(0));
  for (int y = 0; y < d.rows; ++y)
    for (int x = 0; x < d.cols; ++x) {
      const float v = d.at<float>(y, x);
      if (std::isfinite(v)) {
        u8.at<uchar>(y, x) = cv::saturate_cast<uchar>(1 + 254 * (v - lo) / (hi - lo));
      }
    }
  cv::imwrite(path, u8);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Stereo matcher vs StereoSGBM on Middlebury Aloe and Motorcycle"};
  std::string out = "results/stereo";
  std::string opencv_data = "/usr/share/doc/opencv-doc/examples/data";
  std::string skimage_data = "/usr/lib/python3/dist-packages/skimage/data";
  bool images = false;
  app.add_option("--out", out, "output folder (middlebury.md, middlebury.json)");
  app.add_option("--opencv-data", opencv_data, "folder of aloeL.jpg, aloeR.jpg, aloeGT.png");
  app.add_option("--skimage-data", skimage_data, "folder of motorcycle_*.png, motorcycle_disp.npz");
  app.add_flag("--images", images, "also write the disparity maps as 8-bit PNGs");
  app.add_option("--levels", g_base.levels, "ours: pyramid levels (0 = automatic)");
  app.add_option("--window-sigma", g_base.window_sigma, "ours: window sigma [px]");
  app.add_option("--band", g_base.band_x, "ours: horizontal band [px]");
  app.add_option("--min-correlation", g_base.min_correlation, "ours: smallest NCC");
  app.add_option("--lr-tolerance", g_base.lr_tolerance, "ours: left-right tolerance [px]");
  app.add_option("--hypotheses", g_base.neighbour_hypotheses, "ours: neighbour hypotheses (0/1)");
  app.add_option("--speckle-size", g_base.speckle_size, "ours: speckle region size [px]");
  CLI11_PARSE(app, argc, argv);

  try {
    std::vector<Pair> pairs(2);
    Pair& aloe = pairs[0];
    aloe.name = "Aloe (Middlebury 2006, full size)";
    aloe.left = opencv_data + "/aloeL.jpg";
    aloe.right = opencv_data + "/aloeR.jpg";
    aloe.truth_file = opencv_data + "/aloeGT.png";
    aloe.min_d = 0;
    aloe.num_d = 256;
    Pair& moto = pairs[1];
    moto.name = "Motorcycle (Middlebury 2014, quarter size)";
    moto.left = skimage_data + "/motorcycle_left.png";
    moto.right = skimage_data + "/motorcycle_right.png";
    moto.truth_file = skimage_data + "/motorcycle_disp.npz";
    moto.min_d = 0;
    moto.num_d = 64;
    moto.f = 994.978;
    moto.baseline = 0.193001;
    moto.doffs = 31.086;

    for (Pair& p : pairs) {
      p.l = ps::ReadStereoImage(p.left);
      p.r = ps::ReadStereoImage(p.right);
      if (p.l.channels() == 1) cv::cvtColor(p.l, p.l, cv::COLOR_GRAY2BGR);
      if (p.r.channels() == 1) cv::cvtColor(p.r, p.r, cv::COLOR_GRAY2BGR);
      if (p.truth_file.ends_with(".png")) {
        const cv::Mat gt = cv::imread(p.truth_file, cv::IMREAD_GRAYSCALE);
        if (gt.empty()) throw cb::Error("stereo_eval: cannot read '" + p.truth_file + "'");
        gt.convertTo(p.truth, CV_32F);
        p.truth.setTo(std::numeric_limits<float>::quiet_NaN(), gt == 0);
      } else {
        p.truth = ps::ReadNpz(p.truth_file);
      }
      if (p.truth.size() != p.l.size()) {
        throw cb::Error("stereo_eval: ground truth '" + p.truth_file + "' is " +
                        std::to_string(p.truth.cols) + "x" + std::to_string(p.truth.rows) +
                        ", the images " + std::to_string(p.l.cols) + "x" +
                        std::to_string(p.l.rows));
      }
    }

    nlohmann::json js;
    std::string command = "stereo_eval";
    for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
    js["command"] = command;
    js["ours_options"] = {{"levels", g_base.levels}, {"window_sigma", g_base.window_sigma},
                          {"band_x", g_base.band_x},
                          {"neighbour_hypotheses", g_base.neighbour_hypotheses}, {"min_correlation", g_base.min_correlation},
                          {"min_texture", g_base.min_texture},
                          {"lr_tolerance", g_base.lr_tolerance},
                          {"speckle_size", g_base.speckle_size},
                          {"speckle_range", g_base.speckle_range}};
    js["threshold_note"] = "bad = |d - d_gt| > t px; *_all counts missing answers as bad";
    std::string md =
        "# Stereo matcher vs OpenCV StereoSGBM on Middlebury pairs\n\n"
        "Made by `build/benchmarks/stereo/" + command +
        "` (docs/stereo.md). Ours: perception/stereo/MatchStereo with options " +
        js["ours_options"].dump() + " and the pair's disparity range (max_dy = 0, the pairs are rectified). SGBM: "
        "cv::StereoSGBM, block 5, P1 = 8 b^2, P2 = 32 b^2, disp12MaxDiff 1, preFilterCap 63, "
        "uniqueness 10, speckle window 100 / range 2, MODE_SGBM, on grey images, same range.\n"
        "bad t = share of pixels with |d - d_gt| > t px. \"all known\" counts a pixel with no "
        "answer as bad; \"answered\" uses only the pixels the method answered. MAE over "
        "answered pixels. Wall times on a shared 2-core machine (indicative only).\n\n";
    for (Pair& p : pairs) {
      std::fprintf(stderr, "stereo_eval: %s ...\n", p.name.c_str());
      const auto t0 = std::chrono::steady_clock::now();
      const ps::StereoResult ours = ps::MatchStereo(p.l, p.r, OursFor(p));
      const double ours_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
              .count();
      double sgbm_ms = 0;
      const cv::Mat sgbm = RunSgbm(p, &sgbm_ms);
      const DisparityErrors eo = CompareDisparity(ours.dx, p.truth);
      const DisparityErrors es = CompareDisparity(sgbm, p.truth);

      // scale check of the ground truth: median ratio of each method's answer to it
      std::vector<double> ro, rs;
      for (int y = 0; y < p.truth.rows; ++y)
        for (int x = 0; x < p.truth.cols; ++x) {
          const float t = p.truth.at<float>(y, x);
          if (!std::isfinite(t) || t <= 0) continue;
          if (std::isfinite(ours.dx.at<float>(y, x))) ro.push_back(ours.dx.at<float>(y, x) / t);
          if (std::isfinite(sgbm.at<float>(y, x))) rs.push_back(sgbm.at<float>(y, x) / t);
        }
      const double ratio_ours = Median(ro), ratio_sgbm = Median(rs);
      double gmin = 1e9, gmax = -1e9;
      for (int y = 0; y < p.truth.rows; ++y)
        for (int x = 0; x < p.truth.cols; ++x) {
          const float t = p.truth.at<float>(y, x);
          if (std::isfinite(t)) gmin = std::min<double>(gmin, t), gmax = std::max<double>(gmax, t);
        }

      nlohmann::json jp;
      jp["name"] = p.name;
      jp["files"] = {p.left, p.right, p.truth_file};
      jp["size"] = {p.l.cols, p.l.rows};
      jp["disparity_range"] = {p.min_d, p.min_d + p.num_d - 1};
      jp["truth_range"] = {gmin, gmax};
      jp["median_ratio_to_truth"] = {{"ours", ratio_ours}, {"sgbm", ratio_sgbm}};
      jp["ours"] = ToJson(eo, ours_ms);
      jp["ours"]["levels"] = ours.levels;
      // why our pixels have no answer (share of all pixels), Invalid codes of matcher.h
      std::string reasons;
      for (int code = 0; code <= 5; ++code) {
        const double share = static_cast<double>(cv::countNonZero(ours.reason == code)) /
                             static_cast<double>(ours.reason.total());
        const char* name = ps::InvalidName(static_cast<ps::Invalid>(code));
        jp["ours"]["reasons"][name] = share;
        char item[64];
        std::snprintf(item, sizeof item, "%s%s %.1f %%", reasons.empty() ? "" : ", ", name,
                      100 * share);
        reasons += item;
      }
      jp["sgbm"] = ToJson(es, sgbm_ms);
      if (p.f > 0) {
        // depth error at the known pixels answered, through Z = f B / (d + doffs)
        const cv::Mat zt = ps::DepthFromDisparity(p.truth, p.f, p.baseline, p.doffs);
        for (const auto& [key, d] : {std::pair<std::string, cv::Mat>{"ours", ours.dx},
                                     std::pair<std::string, cv::Mat>{"sgbm", sgbm}}) {
          const cv::Mat z = ps::DepthFromDisparity(d, p.f, p.baseline, p.doffs);
          std::vector<double> rel;
          for (int y = 0; y < z.rows; ++y)
            for (int x = 0; x < z.cols; ++x) {
              const float a = z.at<float>(y, x), b = zt.at<float>(y, x);
              if (std::isfinite(a) && std::isfinite(b)) rel.push_back(std::abs(a - b) / b);
            }
          jp[key]["median_relative_depth_error"] = Median(rel);
        }
      }
      js["pairs"].push_back(jp);

      char buf[4096];
      std::snprintf(
          buf, sizeof buf,
          "## %s\n\n%dx%d, disparity range [%d, %d], ground truth %s, known pixels %ld "
          "(truth range %.1f-%.1f px; median answer/truth: ours %.3f, SGBM %.3f).\n\n"
          "| method | coverage | bad 1 px (all known) | bad 2 px (all known) | bad 1 px "
          "(answered) | bad 2 px (answered) | MAE answered [px] | wall [ms] |\n"
          "|---|---|---|---|---|---|---|---|\n"
          "| ours (C3D-style) | %.1f %% | %.1f %% | %.1f %% | %.1f %% | %.1f %% | %.3f | %.0f |\n"
          "| StereoSGBM | %.1f %% | %.1f %% | %.1f %% | %.1f %% | %.1f %% | %.3f | %.0f |\n\n",
          p.name.c_str(), p.l.cols, p.l.rows, p.min_d, p.min_d + p.num_d - 1,
          std::filesystem::path(p.truth_file).filename().c_str(), eo.known, gmin, gmax,
          ratio_ours, ratio_sgbm, 100 * eo.coverage, 100 * eo.bad1_all, 100 * eo.bad2_all,
          100 * eo.bad1_answered, 100 * eo.bad2_answered, eo.mae_answered, ours_ms,
          100 * es.coverage, 100 * es.bad1_all, 100 * es.bad2_all, 100 * es.bad1_answered,
          100 * es.bad2_answered, es.mae_answered, sgbm_ms);
      md += buf;
      if (p.f > 0) {
        std::snprintf(buf, sizeof buf,
                      "Median relative depth error (Z = f B / (d + doffs), f = %.3f px, B = "
                      "%.6f m, doffs = %.3f px) over answered known pixels: ours %.2f %%, "
                      "SGBM %.2f %%.\n\n",
                      p.f, p.baseline, p.doffs,
                      100 * jp["ours"]["median_relative_depth_error"].get<double>(),
                      100 * jp["sgbm"]["median_relative_depth_error"].get<double>());
        md += buf;
      }
      md += "Our pixels by outcome (share of the image): " + reasons + ".\n\n";
      if (images) {
        const std::string stem = out + "/" + (p.f > 0 ? "motorcycle" : "aloe");
        std::filesystem::create_directories(out);
        SaveColour(ours.dx, p.min_d, p.min_d + p.num_d, stem + "_ours.png");
        SaveColour(sgbm, p.min_d, p.min_d + p.num_d, stem + "_sgbm.png");
        SaveColour(p.truth, p.min_d, p.min_d + p.num_d, stem + "_truth.png");
      }
      std::cout << p.name << ": ours bad1 " << eo.bad1_all << " (answered " << eo.bad1_answered
                << ", coverage " << eo.coverage << "), sgbm bad1 " << es.bad1_all
                << " (answered " << es.bad1_answered << ", coverage " << es.coverage << ")\n";
    }
    std::filesystem::create_directories(out);
    std::ofstream(out + "/middlebury.md") << md;
    std::ofstream(out + "/middlebury.json") << js.dump(2) << "\n";
  } catch (const std::exception& e) {
    std::cerr << "stereo_eval: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
