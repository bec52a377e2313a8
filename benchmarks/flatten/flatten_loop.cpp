#include "benchmarks/flatten/flatten_loop.h"

#include <chrono>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "cell/error.h"

namespace cb::bench {
namespace {

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

nlohmann::json PullJson(const PullAction& p, const policies::SingleArmDecision& d) {
  return {{"kind", "pull"},
          {"grasp_point", {p.grasp_point.x(), p.grasp_point.y(), p.grasp_point.z()}},
          {"displacement", {p.displacement.x(), p.displacement.y()}},
          {"speed", p.speed},
          {"wrinkle_score", d.wrinkle_score},
          {"grasp_px", {d.border_px.x(), d.border_px.y()}},
          {"wrinkle_centre_px", {d.centre_px.x(), d.centre_px.y()}}};
}

nlohmann::json OutcomeJson(const Outcome& o) {
  return {{"status", ToString(o.status)},   {"reason", o.reason},
          {"settled", o.settle.settled},    {"settle_time", o.settle.time},
          {"action_time", o.action_time}};
}

}  // namespace

bool FlattenLoopOptions::IsValid(std::string* why) const {
  if (max_iterations < 0) {
    if (why) *why = "max_iterations must be >= 0";
    return false;
  }
  if (flatness_target && !std::isfinite(*flatness_target)) {
    if (why) *why = "flatness_target must be finite";
    return false;
  }
  return policy.IsValid(why);
}

FlattenTrialResult RunFlattenLoop(Cell& cell, const PerceiveFn& perceive,
                                  const FlattenLoopOptions& options) {
  FlattenTrialResult result;
  nlohmann::json& rec = result.record;
  std::string why;
  if (!options.IsValid(&why)) throw Error("flatten loop options: " + why);
  const auto trial_t0 = std::chrono::steady_clock::now();
  rec["status"] = "ok";
  rec["failure"] = "";
  rec["max_iterations"] = options.max_iterations;
  rec["flatness_target"] = options.flatness_target ? *options.flatness_target : 100.0;
  rec["iterations"] = nlohmann::json::array();

  for (int iter = 0;; ++iter) {
    nlohmann::json it;
    it["iter"] = iter;
    auto t = std::chrono::steady_clock::now();
    const Frame frame = cell.Sensor().Capture();
    const double capture_ms = MsSince(t);
    t = std::chrono::steady_clock::now();
    const Perceived p = perceive(frame);
    const double perceive_ms = MsSince(t);
    it["global_flatness_raw"] = p.global_flatness_raw;
    it["global_flatness"] = p.global_flatness;
    it["local_flatness_raw"] = p.local_flatness_raw;
    it["local_flatness"] = p.local_flatness;
    it["coverage"] = p.coverage;
    it["wrinkle_count"] = p.wrinkles.size();
    it["action"] = nullptr;
    it["outcome"] = nullptr;
    nlohmann::json timings = {{"capture", capture_ms},
                              {"parse", perceive_ms - p.flatness_ms},
                              {"flatness", p.flatness_ms},
                              {"decide", 0.0},
                              {"act", 0.0},
                              {"stages", p.stage_ms}};

    std::string halt;
    const int on_border = ClothPixelsOnImageBorder(frame);
    it["border_pixels"] = on_border;
    if (options.max_border_pixels >= 0 && on_border >= options.max_border_pixels) {
      halt = "out_of_view";
    } else if (p.wrinkles.empty()) {
      halt = "no_wrinkle";
    } else if (options.flatness_target && p.global_flatness >= *options.flatness_target) {
      halt = "target";
    } else if (iter >= options.max_iterations) {
      halt = "max_iterations";
    }
    policies::SingleArmDecision decision;
    if (halt.empty()) {
      t = std::chrono::steady_clock::now();
      decision = policies::DecideSingleArmPull(frame, p.wrinkles, options.policy);
      timings["decide"] = MsSince(t);
      if (!decision.pull) halt = "no_action";
    }
    if (options.keep_pictures)
      result.pictures.push_back(DepthPicture(frame, decision.pull ? &decision : nullptr));
    if (!halt.empty()) {
      it["timings_ms"] = timings;
      if (halt == "no_action") it["no_action_reason"] = decision.why_none;
      rec["iterations"].push_back(it);
      rec["halt"] = halt;
      break;
    }
    it["action"] = PullJson(*decision.pull, decision);
    t = std::chrono::steady_clock::now();
    const Outcome o = cell.Execute(*decision.pull);
    timings["act"] = MsSince(t);
    it["outcome"] = OutcomeJson(o);
    it["timings_ms"] = timings;
    rec["iterations"].push_back(it);
    if (!o.ok()) {
      const bool refused = o.status == OutcomeStatus::kRefused;
      rec["halt"] = refused ? "action_refused" : "action_failed";
      if (!refused) {
        rec["status"] = "failed";
        rec["failure"] = o.reason;
      }
      break;
    }
  }
  rec["wall_time_s"] = MsSince(trial_t0) / 1000.0;
  return result;
}

int ClothPixelsOnImageBorder(const Frame& frame) {
  auto cloth = [&](int v, int u) {
    if (!frame.mask.empty()) return frame.mask.at<uint8_t>(v, u) != 0;
    return std::isfinite(frame.depth.at<float>(v, u));
  };
  const int w = frame.depth.cols, h = frame.depth.rows;
  int n = 0;
  for (int u = 0; u < w; ++u) n += cloth(0, u) + (h > 1 ? cloth(h - 1, u) : 0);
  for (int v = 1; v + 1 < h; ++v) n += cloth(v, 0) + (w > 1 ? cloth(v, w - 1) : 0);
  return n;
}

cv::Mat ClothDepthGrey(const Frame& frame, double gain, double offset) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int v = 0; v < frame.depth.rows; ++v)
    for (int u = 0; u < frame.depth.cols; ++u) {
      const float z = frame.depth.at<float>(v, u);
      if (!std::isfinite(z) || (!frame.mask.empty() && !frame.mask.at<uint8_t>(v, u))) continue;
      lo = std::min(lo, static_cast<double>(z));
      hi = std::max(hi, static_cast<double>(z));
    }
  if (!(hi > lo)) hi = lo + 1e-3;
  cv::Mat grey(frame.depth.size(), CV_8U, cv::Scalar(0));
  for (int v = 0; v < frame.depth.rows; ++v)
    for (int u = 0; u < frame.depth.cols; ++u) {
      const float z = frame.depth.at<float>(v, u);
      const bool cloth = frame.mask.empty() || frame.mask.at<uint8_t>(v, u);
      if (!std::isfinite(z) || !cloth) continue;
      grey.at<uint8_t>(v, u) = static_cast<uint8_t>(
          std::clamp(255.0 * (hi - z) / (hi - lo) * gain + offset, 0.0, 255.0));
    }
  return grey;
}

cv::Mat DepthPicture(const Frame& frame, const policies::SingleArmDecision* decision) {
  // Stretch the cloth's depth range to the colour map: near (high) = warm.
  const cv::Mat grey = ClothDepthGrey(frame, 0.9, 25.0);
  cv::Mat colour;
  cv::applyColorMap(grey, colour, cv::COLORMAP_JET);
  colour.setTo(cv::Scalar(40, 40, 40), grey == 0);
  if (decision && decision->pull) {
    // The pull in pixels: from the border point along the image direction, scaled by the pull
    // length over the pixel pitch at the table (approximate, for the picture only).
    const double pitch = frame.camera.world_T_camera.translation().z() / frame.camera.fx;
    const double len_px = decision->pull->displacement.norm() / pitch;
    const cv::Point a(static_cast<int>(std::lround(decision->border_px.x())),
                      static_cast<int>(std::lround(decision->border_px.y())));
    const Eigen::Vector2d e = decision->border_px + len_px * decision->pull_dir_px;
    auto pt = [](const Eigen::Vector2d& q) {
      return cv::Point(static_cast<int>(std::lround(q.x())), static_cast<int>(std::lround(q.y())));
    };
    // The chosen wrinkle (magenta), its centre, the grasp point (white ring) and the pull.
    cv::line(colour, pt(decision->end_a_px), pt(decision->end_b_px), cv::Scalar(255, 0, 255), 3,
             cv::LINE_AA);
    cv::circle(colour, pt(decision->centre_px), 4, cv::Scalar(255, 0, 255), cv::FILLED);
    cv::circle(colour, a, 6, cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
    cv::arrowedLine(colour, a, pt(e), cv::Scalar(255, 255, 255), 2, cv::LINE_AA, 0, 0.2);
  }
  cv::Mat small;
  cv::resize(colour, small, cv::Size(320, 320 * colour.rows / std::max(1, colour.cols)), 0, 0,
             cv::INTER_AREA);
  return small;
}

cv::Mat PictureStrip(const std::vector<cv::Mat>& pictures) {
  if (pictures.empty()) return {};
  std::vector<size_t> picks = {0};
  if (pictures.size() > 2) picks.push_back(pictures.size() / 2);
  if (pictures.size() > 1) picks.push_back(pictures.size() - 1);
  std::vector<cv::Mat> tiles;
  for (size_t k : picks) {
    cv::Mat tile = pictures[k].clone();
    cv::putText(tile, "iter " + std::to_string(k), {8, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.6,
                cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    tiles.push_back(tile);
  }
  cv::Mat strip;
  cv::hconcat(tiles, strip);
  return strip;
}

}  // namespace cb::bench
