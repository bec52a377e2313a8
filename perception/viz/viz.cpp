#include "perception/viz/viz.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cell/error.h"

namespace cb::perception::viz {
namespace {

const cv::Scalar kRed(0, 0, 255), kGreen(0, 200, 0), kYellow(0, 255, 255), kWhite(255, 255, 255);
const cv::Scalar kOrange(0, 140, 255), kCyan(255, 255, 0);

// Distinct colours for wrinkles 1.. (wrinkle 0, the largest, is always red).
cv::Scalar WrinkleColour(size_t i) {
  static const cv::Scalar kPalette[] = {
      {255, 128, 0}, {0, 200, 0},   {255, 0, 255}, {0, 255, 255}, {255, 255, 0},
      {128, 0, 255}, {0, 128, 255}, {255, 0, 128}, {128, 255, 0}, {200, 200, 200}};
  return i == 0 ? kRed : kPalette[(i - 1) % 10];
}

cv::Point Px(const Eigen::Vector2d& p) {
  return cv::Point(int(std::lround(p.x())), int(std::lround(p.y())));
}

std::pair<double, double> Percentiles(const cv::Mat& map, const cv::Mat& valid) {
  std::vector<float> v;
  for (int r = 0; r < map.rows; ++r)
    for (int c = 0; c < map.cols; ++c)
      if (valid.at<uint8_t>(r, c) && std::isfinite(map.at<float>(r, c)))
        v.push_back(map.at<float>(r, c));
  if (v.empty()) return {0, 1};
  std::sort(v.begin(), v.end());
  return {v[v.size() / 100], v[v.size() - 1 - v.size() / 100]};
}

void Save(const std::string& dir, const std::string& name, const cv::Mat& img,
          std::vector<std::string>* written) {
  const std::string path = (std::filesystem::path(dir) / name).string();
  bool ok = false;
  try {
    ok = cv::imwrite(path, img);
  } catch (const cv::Exception& e) {
    throw Error(path + ": cannot write picture: " + e.what());
  }
  if (!ok) throw Error(path + ": cannot write picture");
  written->push_back(name);
}

void Caption(cv::Mat* img, const std::string& text) {
  cv::putText(*img, text, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 0, 0),
              3, cv::LINE_AA);
  cv::putText(*img, text, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.55, kWhite, 1,
              cv::LINE_AA);
}

cv::Mat Support(const Frame& f) { return ClothSupport(f); }

}  // namespace

cv::Mat DrawDepth(const Frame& frame) {
  const cv::Mat sup = Support(frame);
  cv::Mat out(frame.depth.size(), CV_8UC3, cv::Scalar(60, 40, 40));
  if (cv::countNonZero(sup) == 0) return out;
  const auto [lo, hi] = Percentiles(frame.depth, sup);
  const double span = std::max(hi - lo, 1e-6);
  for (int r = 0; r < out.rows; ++r)
    for (int c = 0; c < out.cols; ++c)
      if (sup.at<uint8_t>(r, c)) {
        const double t = std::clamp((hi - frame.depth.at<float>(r, c)) / span, 0.0, 1.0);
        const uint8_t g = uint8_t(40 + 215 * t);
        out.at<cv::Vec3b>(r, c) = cv::Vec3b(g, g, g);
      }
  return out;
}

cv::Mat DrawScalarMap(const cv::Mat& map, const cv::Mat& valid, double lo, double hi) {
  if (!(hi > lo)) std::tie(lo, hi) = Percentiles(map, valid);
  if (!(hi > lo)) hi = lo + 1e-9;
  cv::Mat grey(map.size(), CV_8U, cv::Scalar(0));
  for (int r = 0; r < map.rows; ++r)
    for (int c = 0; c < map.cols; ++c) {
      const float x = map.at<float>(r, c);
      if (valid.at<uint8_t>(r, c) && std::isfinite(x))
        grey.at<uint8_t>(r, c) = uint8_t(std::clamp((x - lo) / (hi - lo), 0.0, 1.0) * 255);
    }
  cv::Mat out;
  cv::applyColorMap(grey, out, cv::COLORMAP_JET);
  out.setTo(cv::Scalar::all(0), valid == 0);
  return out;
}

cv::Scalar ShapeTypeColour(ShapeType t) {
  switch (t) {
    case ShapeType::kCup: return {128, 0, 0};
    case ShapeType::kTrough: return {255, 64, 0};
    case ShapeType::kRut: return {0, 0, 220};
    case ShapeType::kSaddleRut: return {255, 255, 0};
    case ShapeType::kSaddle: return {0, 140, 0};
    case ShapeType::kSaddleRidge: return {128, 255, 128};
    case ShapeType::kRidge: return {0, 255, 255};
    case ShapeType::kDome: return {19, 69, 139};
    case ShapeType::kCap: return {255, 0, 255};
    default: return {90, 90, 90};
  }
}

cv::Mat DrawShapeTypes(const SurfaceMaps& maps) {
  cv::Mat out(maps.shape_type.size(), CV_8UC3, cv::Scalar(0, 0, 0));
  for (int r = 0; r < out.rows; ++r)
    for (int c = 0; c < out.cols; ++c) {
      if (!maps.valid.empty() && !maps.valid.at<uint8_t>(r, c)) continue;
      const cv::Scalar s = ShapeTypeColour(ShapeType(maps.shape_type.at<uint8_t>(r, c)));
      out.at<cv::Vec3b>(r, c) = cv::Vec3b(uint8_t(s[0]), uint8_t(s[1]), uint8_t(s[2]));
    }
  static const char* kNames[] = {"cup", "trough", "rut", "saddle rut", "saddle",
                                 "saddle ridge", "ridge", "dome", "cap", "planar"};
  for (int i = 0; i < 10; ++i) {
    const ShapeType t = i < 9 ? ShapeType(i) : ShapeType::kNone;
    const cv::Point p(8, 38 + 16 * i);
    cv::rectangle(out, cv::Rect(p.x, p.y - 10, 12, 12), ShapeTypeColour(t), cv::FILLED);
    cv::putText(out, kNames[i], p + cv::Point(16, 0), cv::FONT_HERSHEY_SIMPLEX, 0.4, kWhite, 1,
                cv::LINE_AA);
  }
  Caption(&out, "shape index types (majority filtered)");
  return out;
}

cv::Mat DrawRidgesAndContours(const Frame& frame, const SurfaceMaps& maps) {
  cv::Mat out = DrawDepth(frame);
  if (!maps.contours.empty()) out.setTo(kGreen, maps.contours);
  if (!maps.ridges.empty()) out.setTo(kRed, maps.ridges);
  Caption(&out, "ridges (red), wrinkle contours (green)");
  return out;
}

cv::Mat DrawWrinkles(const Frame& frame, const std::vector<Wrinkle>& wrinkles, bool triplets) {
  cv::Mat out = DrawDepth(frame);
  // Draw the smaller ones first so that the largest lies on top.
  for (size_t k = wrinkles.size(); k-- > 0;) {
    const Wrinkle& w = wrinkles[k];
    const cv::Scalar col = WrinkleColour(k);
    if (triplets) {
      for (const Triplet& t : w.triplets) {
        cv::line(out, Px(t.contour_a_px), Px(t.ridge_px), kYellow, 1, cv::LINE_AA);
        cv::line(out, Px(t.ridge_px), Px(t.contour_b_px), kYellow, 1, cv::LINE_AA);
        cv::circle(out, Px(t.contour_a_px), 1, kGreen, cv::FILLED);
        cv::circle(out, Px(t.contour_b_px), 1, kGreen, cv::FILLED);
        cv::circle(out, Px(t.ridge_px), 1, kRed, cv::FILLED);
      }
    }
    std::vector<cv::Point> pl;
    for (const auto& p : w.polyline_px) pl.push_back(Px(p));
    if (pl.size() >= 2) cv::polylines(out, pl, false, col, k == 0 ? 3 : 2, cv::LINE_AA);
    cv::circle(out, Px(w.end_a_px), 4, col, 2, cv::LINE_AA);
    cv::circle(out, Px(w.end_b_px), 4, col, 2, cv::LINE_AA);
    cv::drawMarker(out, Px(w.centre_px), col, cv::MARKER_CROSS, 10, 2);
  }
  char buf[160];
  if (wrinkles.empty()) {
    std::snprintf(buf, sizeof(buf), "no wrinkle");
  } else {
    std::snprintf(buf, sizeof(buf), "%zu wrinkle(s); largest (red): %.0f mm long, %.1f mm high",
                  wrinkles.size(), wrinkles[0].length * 1e3, wrinkles[0].mean_height * 1e3);
  }
  Caption(&out, buf);
  return out;
}

cv::Mat DrawGrasps(const Frame& frame, const std::vector<GraspCandidate>& grasps, int top) {
  cv::Mat out = DrawDepth(frame);
  for (const GraspCandidate& g : grasps) cv::circle(out, Px(g.px), 1, cv::Scalar(0, 90, 0));
  for (const GraspCandidate& g : grasps) {
    // Closing direction in the image: the gripper rotation is about the normal from camera x.
    const Eigen::Vector2d d(std::cos(g.gripper_rotation), std::sin(g.gripper_rotation));
    if (g.height_rank >= 0 && g.height_rank < top) {
      cv::rectangle(out, cv::Rect(Px(g.px) - cv::Point(5, 5), cv::Size(11, 11)), kOrange, 2);
      cv::line(out, Px(g.px - 9 * d), Px(g.px + 9 * d), kOrange, 1, cv::LINE_AA);
      cv::putText(out, std::to_string(g.height_rank + 1), Px(g.px) + cv::Point(7, -7),
                  cv::FONT_HERSHEY_SIMPLEX, 0.4, kOrange, 1, cv::LINE_AA);
    }
    if (g.flatness_rank >= 0 && g.flatness_rank < top) {
      cv::circle(out, Px(g.px), 7, kCyan, 2, cv::LINE_AA);
      cv::line(out, Px(g.px - 9 * d), Px(g.px + 9 * d), kCyan, 1, cv::LINE_AA);
      cv::putText(out, std::to_string(g.flatness_rank + 1), Px(g.px) + cv::Point(7, 12),
                  cv::FONT_HERSHEY_SIMPLEX, 0.4, kCyan, 1, cv::LINE_AA);
    }
  }
  Caption(&out, "top " + std::to_string(top) + " grasps: height (orange), flatness (cyan) of " +
                    std::to_string(grasps.size()));
  return out;
}

cv::Mat DrawClusterCentres(const ClusteringDebug& debug) {
  if (debug.wrinkle_pixels.empty()) return {};
  cv::Mat out;
  cv::cvtColor(debug.wrinkle_pixels / 2, out, cv::COLOR_GRAY2BGR);
  for (size_t i = 0; i < debug.centres.size(); ++i) {
    const int w = i < debug.centre_wrinkle.size() ? debug.centre_wrinkle[i] : -1;
    const cv::Scalar col = w >= 0 ? WrinkleColour(size_t(w)) : cv::Scalar(128, 128, 128);
    cv::circle(out, Px(debug.centres[i]), 4, col, cv::FILLED, cv::LINE_AA);
  }
  Caption(&out, std::to_string(debug.centres.size()) + " k-means centres, merged at sigma_2");
  return out;
}

cv::Mat DrawClusterWrinkles(const Frame& frame, const ClusteringDebug& debug,
                            const std::vector<Wrinkle>& wrinkles) {
  cv::Mat out = DrawDepth(frame);
  if (!debug.labels.empty()) {
    for (int r = 0; r < out.rows; ++r)
      for (int c = 0; c < out.cols; ++c) {
        const int w = debug.labels.at<int>(r, c);
        if (w < 0) continue;
        const cv::Scalar s = WrinkleColour(size_t(w));
        cv::Vec3b& px = out.at<cv::Vec3b>(r, c);
        for (int ch = 0; ch < 3; ++ch) px[ch] = uint8_t((px[ch] + s[ch]) / 2);
      }
  }
  for (size_t k = wrinkles.size(); k-- > 0;) {
    const Wrinkle& w = wrinkles[k];
    cv::line(out, Px(w.end_a_px), Px(w.end_b_px), WrinkleColour(k), k == 0 ? 3 : 1, cv::LINE_AA);
    cv::drawMarker(out, Px(w.centre_px), WrinkleColour(k), cv::MARKER_CROSS, 10, 2);
  }
  char buf[160];
  if (wrinkles.empty()) {
    std::snprintf(buf, sizeof(buf), "clustering: no wrinkle");
  } else {
    std::snprintf(buf, sizeof(buf), "clustering: %zu wrinkle(s); largest (red) %.0f mm, %.1f mm",
                  wrinkles.size(), wrinkles[0].length * 1e3, wrinkles[0].mean_height * 1e3);
  }
  Caption(&out, buf);
  return out;
}

cv::Mat DrawHoughSplit(const HoughSplit& split) {
  constexpr int kPanel = 360;  // [px] height of both panels
  // (a) accumulator: jet over the votes, scaled so that theta (rows) spans the panel height
  cv::Mat left;
  if (!split.accumulator.empty()) {
    const cv::Mat all(split.accumulator.size(), CV_8U, cv::Scalar(255));
    double hi = 0;
    cv::minMaxLoc(split.accumulator, nullptr, &hi);
    const cv::Mat map = DrawScalarMap(split.accumulator, all, 0, std::max(hi, 1e-9));
    const double sx = static_cast<double>(kPanel) / map.cols, sy = static_cast<double>(kPanel) /
                                                                  map.rows;
    cv::resize(map, left, cv::Size(kPanel, kPanel), 0, 0, cv::INTER_NEAREST);
    for (const cv::Point& pk : {split.peak1, split.peak2})
      cv::circle(left, cv::Point(static_cast<int>((pk.x + 0.5) * sx),
                                 static_cast<int>((pk.y + 0.5) * sy)),
                 10, kWhite, 2, cv::LINE_AA);
    Caption(&left, "(a) Hough votes: theta down, rho right");
  } else {
    left = cv::Mat(kPanel, kPanel, CV_8UC3, cv::Scalar(40, 40, 40));
  }
  // (b) points by side and the two lines, in a square crop around the points
  cv::Mat right(kPanel, kPanel, CV_8UC3, cv::Scalar(30, 30, 30));
  if (!split.points.empty()) {
    Eigen::Vector2d lo = split.points.front(), hi = split.points.front();
    for (const Eigen::Vector2d& p : split.points) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const Eigen::Vector2d centre = (lo + hi) / 2;
    const double half = std::max((hi - lo).maxCoeff() / 2, 5.0) + 8;  // [px] crop half-size
    const double scale = kPanel / (2 * half);
    auto to_panel = [&](const Eigen::Vector2d& p) {
      const Eigen::Vector2d q = (p - centre) * scale + Eigen::Vector2d(kPanel / 2.0, kPanel / 2.0);
      return cv::Point(static_cast<int>(std::lround(q.x())), static_cast<int>(std::lround(q.y())));
    };
    for (const Eigen::Vector2d& line : {split.line1, split.line2}) {
      // x cos(t) + y sin(t) = rho: the foot of the perpendicular, then +- along the line
      const Eigen::Vector2d n(std::cos(line.x()), std::sin(line.x()));
      const Eigen::Vector2d foot = centre + (line.y() - centre.dot(n)) * n;
      const Eigen::Vector2d dir(-n.y(), n.x());
      cv::line(right, to_panel(foot - 3 * half * dir), to_panel(foot + 3 * half * dir),
               cv::Scalar(255, 120, 0), 2, cv::LINE_AA);
    }
    const int r = std::max(2, static_cast<int>(scale / 2));
    for (size_t i = 0; i < split.points.size(); ++i) {
      const bool second = i < split.side.size() && split.side[i] == 1;
      cv::circle(right, to_panel(split.points[i]), r, second ? kGreen : kRed, cv::FILLED);
    }
    char buf[96];
    std::snprintf(buf, sizeof(buf), "(b) %zu points, fit RMSE %.1f px", split.points.size(),
                  split.rmse_px);
    Caption(&right, buf);
  }
  cv::Mat out;
  cv::hconcat(left, right, out);
  return out;
}

std::vector<std::string> WriteParsePictures(const std::string& dir, const Frame& frame,
                                            const Parse& parse, const FlatnessOptions& flatness) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(dir + ": cannot create picture folder: " + ec.message());
  std::vector<std::string> written;
  Save(dir, "depth.png", DrawDepth(frame), &written);
  const cv::Mat sup = ClothSupport(frame);
  if (parse.method == ParseMethod::kClustering) {
    const ClusteringDebug& d = parse.clustering;
    static const char* kAmd[] = {"clustering_amd_5px.png", "clustering_amd_10px.png",
                                 "clustering_amd_20px.png"};
    for (int i = 0; i < 3; ++i)
      if (!d.amd[i].empty()) {
        cv::Mat img = DrawScalarMap(d.amd[i], sup);
        Caption(&img, "absolute mean deviation, patch " + std::string(kAmd[i] + 15, 0));
        Save(dir, kAmd[i], img, &written);
      }
    if (!d.feature.empty()) {
      cv::Mat img = DrawScalarMap(d.feature, sup);
      Caption(&img, "merged, smoothed feature D");
      Save(dir, "clustering_feature.png", img, &written);
      Save(dir, "clustering_centres.png", DrawClusterCentres(d), &written);
      Save(dir, "clustering_wrinkles.png", DrawClusterWrinkles(frame, d, parse.wrinkles),
           &written);
    }
  } else {
    const SurfaceMaps& m = parse.surface;
    if (!m.k_max.empty() && !m.valid.empty()) {
      cv::Mat img = DrawScalarMap(m.k_max, m.valid);
      Caption(&img, "maximal curvature k_max");
      Save(dir, "kmax.png", img, &written);
    }
    if (!m.shape_index.empty() && !m.valid.empty()) {
      cv::Mat img = DrawScalarMap(m.shape_index, m.valid, -1, 1);
      Caption(&img, "shape index [-1, 1]");
      Save(dir, "shape_index.png", img, &written);
    }
    if (!m.shape_type.empty()) Save(dir, "shape_types.png", DrawShapeTypes(m), &written);
    if (!m.ridges.empty()) Save(dir, "ridges.png", DrawRidgesAndContours(frame, m), &written);
    Save(dir, "wrinkles.png", DrawWrinkles(frame, parse.wrinkles, false), &written);
    Save(dir, "triplets.png", DrawWrinkles(frame, parse.wrinkles, true), &written);
    Save(dir, "grasps.png", DrawGrasps(frame, parse.grasps), &written);
    // Fig. 4.6: the split with the most points (the clearest example), when the parse split any
    if (!parse.splits.empty()) {
      const auto largest = std::max_element(
          parse.splits.begin(), parse.splits.end(),
          [](const HoughSplit& a, const HoughSplit& b) { return a.points.size() < b.points.size(); });
      Save(dir, "hough_split.png", DrawHoughSplit(*largest), &written);
    }
  }
  cv::Mat entropy;
  if (cv::countNonZero(sup) > 0) {
    GlobalInstability(frame, flatness, &entropy);
    if (!entropy.empty()) {
      cv::Mat has = entropy == entropy;  // not NaN
      cv::Mat img = DrawScalarMap(entropy, has, 0, std::log(65.0) / 2);
      char buf[128];
      std::snprintf(buf, sizeof(buf), "window entropy 0..2.1 nats; global %.1f %%",
                    parse.flatness.global_percent);
      Caption(&img, buf);
      Save(dir, "global_flatness.png", img, &written);
    }
  }
  return written;
}

}  // namespace cb::perception::viz
