#include "benchmarks/dual_arm/dual_arm_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "benchmarks/flatten/flatten_loop.h"
#include "cell/error.h"

namespace cb::bench {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

nlohmann::json V2(const Eigen::Vector2d& v) { return {v.x(), v.y()}; }
nlohmann::json V3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
// NaN as null (JSON has no NaN)
nlohmann::json Num(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

nlohmann::json ExplorationJson(const policies::PoseExplorationResult& r) {
  return {{"ok", r.ok},
          {"ideal", r.ideal},
          {"left_deg", r.left * kRadToDeg},
          {"right_deg", r.right * kRadToDeg},
          {"error", r.error},
          {"evaluations", r.evaluations}};
}

}  // namespace

bool DualArmLoopOptions::IsValid(std::string* why) const {
  if (max_iterations < 0) {
    if (why) *why = "max_iterations must be >= 0";
    return false;
  }
  return policy.IsValid(why);
}

nlohmann::json DecisionJson(const policies::DualArmDecision& d,
                            const std::vector<perception::Wrinkle>& wrinkles) {
  nlohmann::json j = {{"kind", d.kind},
                      {"halt", d.halt},
                      {"why", d.why},
                      {"max_flattening_distance", d.max_distance},
                      {"planning_ms", d.planning_ms}};
  if (d.wrinkle_index >= 0 && d.wrinkle_index < static_cast<int>(wrinkles.size())) {
    const auto& w = wrinkles[d.wrinkle_index];
    j["wrinkle"] = {{"index", d.wrinkle_index},
                    {"volume", w.volume},
                    {"length", w.length},
                    {"mean_height", w.mean_height},
                    {"mean_width", w.mean_width},
                    {"flattening_distance", w.flattening_distance},
                    {"triplets", w.triplets.size()}};
  }
  if (d.geometry.ok) {
    const auto& a = d.geometry.axis;
    j["wrinkle"]["centre_px"] = V2(a.centre_px);
    j["wrinkle"]["direction_px"] = V2(a.axis_px);
    // the wrinkle's angle from the robot's view: image right = world +x, image up = world +y
    j["wrinkle"]["angle_deg"] = std::atan2(-a.axis_px.y(), a.axis_px.x()) * kRadToDeg;
    j["pull_dir_px"] = V2(d.geometry.pull_dir_px);
  }
  auto params = [](const policies::FlatteningParameters& p) {
    return nlohmann::json{{"grasp_px", V2(p.grasp_px)},
                          {"grasp_point", V3(p.grasp_point)},
                          {"grasp_dir", V2(p.grasp_dir)},
                          {"pull_dir", V2(p.pull_dir)},
                          {"distance", p.distance}};
  };
  nlohmann::json dual = nlohmann::json::array();
  for (const auto& p : d.dual_params) dual.push_back(p ? params(*p) : nlohmann::json());
  j["dual_params"] = dual;
  j["single_params"] = d.single_params ? params(*d.single_params) : nlohmann::json();
  j["single_arm"] = d.single_arm;
  j["dual_planned"] = d.dual_planned;
  j["dual_assignment"] = d.dual_assignment;
  j["exploration"] = ExplorationJson(d.exploration);
  j["single_exploration"] = ExplorationJson(d.single_exploration);
  j["arms"] = d.arms;
  nlohmann::json offs = nlohmann::json::array();
  for (double o : d.offsets) offs.push_back(o * kRadToDeg);
  j["offsets_deg"] = offs;
  nlohmann::json refusals = nlohmann::json::array();
  for (const auto& r : d.refusals) {
    nlohmann::json ro = nlohmann::json::array();
    for (double o : r.offsets) ro.push_back(o * kRadToDeg);
    refusals.push_back({{"arms", r.arms}, {"offsets_deg", ro}, {"why", r.why}});
  }
  j["refusals"] = refusals;
  nlohmann::json poses = nlohmann::json::array();
  for (const auto& arm_poses : d.poses) {
    nlohmann::json one = nlohmann::json::array();
    for (const auto& w : arm_poses) one.push_back(V3(w.pose.translation()));
    poses.push_back(one);
  }
  j["pose_positions"] = poses;
  return j;
}

DualArmTrialResult RunDualArmLoop(Cell& cell, const robot::RobotModel& model,
                                  const DualArmParseFn& parse, const DualArmLoopOptions& options) {
  DualArmTrialResult result;
  nlohmann::json& rec = result.record;
  std::string why;
  if (!options.IsValid(&why)) throw Error("dual-arm loop options: " + why);
  const auto trial_t0 = std::chrono::steady_clock::now();
  rec["status"] = "ok";
  rec["failure"] = "";
  rec["policy"] = policies::DualArmModeName(options.policy.mode);
  rec["max_iterations"] = options.max_iterations;
  rec["halt_distance"] = options.policy.halt_distance;
  rec["iterations"] = nlohmann::json::array();
  int actions = 0;
  int missed = 0;  // consecutive actions whose grasp missed (DualArmOptions::wrinkle_rank)

  for (int iter = 0;; ++iter) {
    nlohmann::json it;
    it["iter"] = iter;
    auto t = std::chrono::steady_clock::now();
    const Frame frame = cell.Sensor().Capture();
    const double capture_ms = MsSince(t);
    t = std::chrono::steady_clock::now();
    const perception::Parse p = parse(frame);
    const double parse_ms = MsSince(t);
    double max_d = 0;
    for (const auto& w : p.wrinkles) max_d = std::max(max_d, w.flattening_distance);
    it["wrinkle_count"] = p.wrinkles.size();
    it["max_flattening_distance"] = max_d;
    it["global_flatness"] = Num(p.flatness.global_percent);
    it["global_flatness_raw"] = Num(p.flatness.global_instability);
    it["local_flatness"] = Num(p.flatness.local_percent);
    it["coverage"] = Num(p.flatness.coverage);
    nlohmann::json timings = {{"capture", capture_ms}, {"parse", parse_ms}, {"decide", 0.0},
                              {"act", 0.0}};
    const int on_border = ClothPixelsOnImageBorder(frame);
    it["border_pixels"] = on_border;

    std::string halt;
    policies::DualArmDecision d;
    if (options.max_border_pixels >= 0 && on_border >= options.max_border_pixels) {
      halt = "out_of_view";
    } else if (p.wrinkles.empty()) {
      halt = "no_wrinkle";
    } else if (policies::IsFlat(p.wrinkles, options.policy.halt_distance)) {
      halt = "flat";
    } else if (iter >= options.max_iterations) {
      halt = "max_iterations";
    } else {
      t = std::chrono::steady_clock::now();
      policies::DualArmOptions policy = options.policy;
      policy.wrinkle_rank += missed;  // after missed grasps, the next wrinkle by volume
      it["wrinkle_rank"] = policy.wrinkle_rank;
      d = policies::DecideDualArm(frame, p.wrinkles, model, cell.Robot(), policy);
      timings["decide"] = MsSince(t);
      it["decision"] = DecisionJson(d, p.wrinkles);
      if (d.kind == "halt") halt = d.halt;
    }
    if (d.kind == "halt" && d.halt.empty()) d.halt = halt;  // the loop's own halt, for the picture
    if (options.keep_pictures) result.pictures.push_back(PlannedPosesPicture(frame, p.wrinkles, d));
    if (!halt.empty()) {
      it["timings_ms"] = timings;
      rec["iterations"].push_back(it);
      rec["halt"] = halt;
      break;
    }
    // execute: to the grasp (close), then pull, release, leave, home
    t = std::chrono::steady_clock::now();
    nlohmann::json motions = nlohmann::json::array();
    bool grasp_success = false, stopped = false;
    for (size_t m = 0; m < d.motions.size(); ++m) {
      const Outcome o = cell.Execute(d.motions[m]);
      nlohmann::json touch = nlohmann::json::array();
      for (bool b : o.touch) touch.push_back(b);
      motions.push_back({{"label", d.motions[m].label},
                         {"status", ToString(o.status)},
                         {"reason", o.reason},
                         {"touch", touch},
                         {"action_time", o.action_time},
                         {"settled", o.settle.settled},
                         {"wall_time", o.wall_time}});
      if (m == 0 && o.ok()) {
        // grasp success: every arm used feels cloth between its fingers after closing
        grasp_success = !d.arms.empty();
        for (int arm : d.arms)
          grasp_success = grasp_success && arm < static_cast<int>(o.touch.size()) && o.touch[arm];
      }
      if (!o.ok()) {
        const bool refused = o.status == OutcomeStatus::kRefused;
        rec["halt"] = refused ? "action_refused" : "action_failed";
        if (!refused) {
          rec["status"] = "failed";
          rec["failure"] = o.reason;
        }
        stopped = true;
        break;
      }
    }
    timings["act"] = MsSince(t);
    it["motions"] = motions;
    it["grasp_success"] = grasp_success;
    it["timings_ms"] = timings;
    rec["iterations"].push_back(it);
    if (stopped) break;
    ++actions;
    missed = grasp_success ? 0 : missed + 1;
  }
  rec["actions"] = actions;
  rec["flattened"] = rec["halt"] == "flat" || rec["halt"] == "no_wrinkle";
  rec["wall_time_s"] = MsSince(trial_t0) / 1000.0;
  return result;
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
