#include "benchmarks/episode/pictures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <opencv2/imgproc.hpp>

namespace cb::bench {
namespace {
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
}  // namespace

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

cv::Mat PlannedPosesPicture(const Frame& frame, const std::vector<perception::Wrinkle>& wrinkles,
                            const policies::DualArmDecision& d) {
  // the depth map in grey (near = light), cloth only
  const cv::Mat grey = ClothDepthGrey(frame, 0.8, 40.0);
  cv::Mat img;
  cv::applyColorMap(grey, img, cv::COLORMAP_BONE);  // light = high; leaves red/blue readable
  img.setTo(cv::Scalar(30, 30, 30), grey == 0);
  auto pt = [](const Eigen::Vector2d& q) {
    return cv::Point(static_cast<int>(std::lround(q.x())), static_cast<int>(std::lround(q.y())));
  };
  // the chosen wrinkle (the largest by volume worth flattening) red, then the next two largest
  // by volume orange and yellow (BGR), as Fig. 4.8 draws its three
  std::vector<int> order(wrinkles.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return wrinkles[a].volume > wrinkles[b].volume; });
  if (d.wrinkle_index >= 0 && d.wrinkle_index < static_cast<int>(wrinkles.size())) {
    order.erase(std::find(order.begin(), order.end(), d.wrinkle_index));
    order.insert(order.begin(), d.wrinkle_index);
  }
  const cv::Scalar colours[3] = {{0, 0, 255}, {0, 140, 255}, {0, 230, 255}};
  for (int k = std::min<int>(3, order.size()) - 1; k >= 0; --k) {
    const auto& w = wrinkles[order[k]];
    for (size_t i = 1; i < w.polyline_px.size(); ++i)
      cv::line(img, pt(w.polyline_px[i - 1]), pt(w.polyline_px[i]), colours[k], 3, cv::LINE_AA);
  }
  // grasp points, grasping (red) and pulling (blue) arrows of the arms used
  const double pitch = frame.camera.world_T_camera.translation().z() / frame.camera.fx;  // m/px
  std::vector<const policies::FlatteningParameters*> used;
  if (d.kind == "dual") {
    for (const auto& p : d.dual_params)
      if (p) used.push_back(&*p);
  } else if (d.kind == "single" && d.single_params) {
    used.push_back(&*d.single_params);
  }
  for (const auto* p : used) {
    // image directions: world +x = image right, world +y = image up
    const Eigen::Vector2d g(p->grasp_dir.x(), -p->grasp_dir.y());
    const Eigen::Vector2d f(p->pull_dir.x(), -p->pull_dir.y());
    // pulls are ~1 cm (a few pixels): drawn 3x, at least 20 px
    const double pull_px = std::max(20.0, 3.0 * p->distance / pitch);
    cv::arrowedLine(img, pt(p->grasp_px), pt(p->grasp_px + 30.0 * g), cv::Scalar(0, 0, 255), 2,
                    cv::LINE_AA, 0, 0.3);
    cv::arrowedLine(img, pt(p->grasp_px), pt(p->grasp_px + pull_px * f), cv::Scalar(255, 80, 0),
                    2, cv::LINE_AA, 0, 0.3);
    cv::circle(img, pt(p->grasp_px), 6, cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
  }
  std::string text = d.kind;
  if (d.kind == "halt") text += ": " + d.halt;
  if (!d.arms.empty()) {
    text += d.kind == "dual" ? " (both arms" : (d.arms[0] == 0 ? " (left arm" : " (right arm");
    char buf[64];
    for (double o : d.offsets) {
      std::snprintf(buf, sizeof(buf), ", %+.0f deg", o * kRadToDeg);
      text += buf;
    }
    std::snprintf(buf, sizeof(buf), "), d = %.1f cm", 100.0 * d.wrinkle_distance);
    text += buf;
  }
  cv::putText(img, text, {10, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(255, 255, 255), 1,
              cv::LINE_AA);
  return img;
}

}  // namespace cb::bench
