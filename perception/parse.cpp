#include "perception/parse.h"

#include <chrono>
#include <cmath>
#include <algorithm>
#include <cstdio>
#include <vector>
#include <nlohmann/json.hpp>

#include "cell/error.h"

namespace cb::perception {
namespace {

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

nlohmann::json Num(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

nlohmann::json Vec(const Eigen::Vector2d& p) { return {Num(p.x()), Num(p.y())}; }
nlohmann::json Vec(const Eigen::Vector3d& p) { return {Num(p.x()), Num(p.y()), Num(p.z())}; }

}  // namespace

const char* ParseMethodName(ParseMethod m) {
  return m == ParseMethod::kGeometry ? "geometry" : "clustering";
}

ParseMethod ParseMethodFromName(std::string_view name) {
  if (name == "geometry") return ParseMethod::kGeometry;
  if (name == "clustering") return ParseMethod::kClustering;
  throw Error("unknown perception method '" + std::string(name) +
              "' (expected geometry or clustering)");
}

bool ParseOptions::IsValid(std::string* why) const {
  std::string w;
  auto fail = [&](const std::string& part) {
    if (why) *why = part + ": " + w;
    return false;
  };
  if (method == ParseMethod::kGeometry) {
    if (!surface.IsValid(&w)) return fail("surface");
    if (!wrinkles.IsValid(&w)) return fail("wrinkles");
    if (compute_grasps && !grasps.IsValid(&w)) return fail("grasps");
  } else {
    if (!clustering.IsValid(&w)) return fail("clustering");
    // The local flatness runs the geometry wrinkle extraction for either method.
    if (compute_flatness && !surface.IsValid(&w)) return fail("surface");
    if (compute_flatness && !wrinkles.IsValid(&w)) return fail("wrinkles");
  }
  if (follow_noise_model && !table_mask.IsValid(&w)) return fail("table_mask");
  if (compute_flatness) {
    if (!flatness.IsValid(&w)) return fail("flatness");
    if (!calibration.IsValid(&w)) return fail("calibration");
  }
  return true;
}

std::string ParseTimings::Summary() const {
  char buf[160];
  std::snprintf(buf, sizeof(buf), "surface %.1f wrinkles %.1f grasps %.1f flatness %.1f total %.1f ms",
                surface_ms, wrinkles_ms, grasps_ms, flatness_ms, total_ms);
  return buf;
}

std::string Parse::Summary() const {
  std::string s = std::string("method ") + ParseMethodName(method) + ": " +
                  std::to_string(wrinkles.size()) + " wrinkle(s)";
  if (!wrinkles.empty()) {
    const Wrinkle& w = wrinkles.front();
    char buf[160];
    std::snprintf(buf, sizeof(buf), "; largest: length %.1f mm, height %.1f mm, score %.2f",
                  w.length * 1e3, w.mean_height * 1e3, w.score);
    s += buf;
  }
  s += "; " + std::to_string(grasps.size()) + " grasp candidate(s)\n";
  s += "flatness: " + flatness.Summary() + "\n";
  s += "timings: " + timings.Summary();
  return s;
}

ParseOptions NoiseAwareOptions(const ParseOptions& options, const DepthNoise& noise, double z,
                               double height_sigmas) {
  ParseOptions o = options;
  if (noise.None() || !(z > 0) || !std::isfinite(z)) return o;
  double& h = o.wrinkles.measure.min_mean_height;
  h = std::max(h, height_sigmas * noise.TotalSigma(z));
  if (noise.QuantisationStep(z) > 0) {
    int& patch = o.surface.bspline.patch_size;
    patch = std::max(patch, SurfaceOptions::KinectVga().bspline.patch_size);
  }
  // the clustering baseline's wrinkle-pixel threshold above the noise's own feature
  o.clustering.sigma1 =
      std::max(o.clustering.sigma1, ClusteringOptions::ForDepthNoise(noise.TotalSigma(z)).sigma1);
  // the global flatness's smoothing and normal baseline for this sensor (flatness.h)
  o.flatness = FlatnessOptions::ForDepthNoise(noise.TotalSigma(z));
  return o;
}

namespace {

// Median depth over the mask's pixels with depth (0 when there are none).
double MedianDepth(const Frame& f) {
  std::vector<float> z;
  for (int r = 0; r < f.depth.rows; r += 2)
    for (int c = 0; c < f.depth.cols; c += 2) {
      const float d = f.depth.at<float>(r, c);
      if (std::isfinite(d) && d > 0 && (f.mask.empty() || f.mask.at<uint8_t>(r, c))) z.push_back(d);
    }
  if (z.empty()) return 0;
  std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
  return z[z.size() / 2];
}

}  // namespace

Parse ParseFrame(const Frame& input, const ParseOptions& input_options) {
  const auto t_start = std::chrono::steady_clock::now();
  std::string why;
  if (!input.IsValid(&why)) throw Error("parse: invalid frame: " + why);
  if (!input_options.IsValid(&why)) throw Error("parse: invalid options: " + why);
  Parse p;
  // docs/sensors.md: a noisy frame without a mask gets one from depth, and noise-aware options.
  const bool noisy = input_options.follow_noise_model && !input.noise.None();
  Frame masked;
  if (noisy && input.mask.empty()) {
    masked = input;
    p.depth_mask =
        SegmentClothFromDepth(input.depth, input.camera, input.noise, input_options.table_mask);
    masked.mask = p.depth_mask.mask;  // all 0 when no table was found: an empty parse
  }
  const Frame& frame = masked.depth.empty() ? input : masked;
  const ParseOptions options =
      noisy ? NoiseAwareOptions(input_options, input.noise, MedianDepth(frame)) : input_options;
  if (!options.IsValid(&why)) throw Error("parse: invalid noise-aware options: " + why);
  p.method = options.method;
  if (options.method == ParseMethod::kGeometry) {
    auto t = std::chrono::steady_clock::now();
    SurfaceMaps maps = ComputeSurfaceMaps(frame, options.surface);
    p.timings.surface_ms = MsSince(t);
    t = std::chrono::steady_clock::now();
    p.wrinkles = ExtractWrinkles(frame, maps, options.wrinkles, &p.wrinkle_timings,
                                 options.keep_maps ? &p.splits : nullptr);
    p.timings.wrinkles_ms = MsSince(t);
    if (options.compute_grasps) {
      t = std::chrono::steady_clock::now();
      p.grasps = ComputeGraspCandidates(frame, maps, p.wrinkles, options.grasps);
      p.timings.grasps_ms = MsSince(t);
    }
    if (options.keep_maps) p.surface = std::move(maps);
  } else {
    const auto t = std::chrono::steady_clock::now();
    p.wrinkles = DetectWrinklesClustering(frame, options.clustering,
                                          options.keep_maps ? &p.clustering : nullptr);
    p.timings.wrinkles_ms = MsSince(t);
  }
  if (options.compute_flatness) {
    const auto t = std::chrono::steady_clock::now();
    if (options.method == ParseMethod::kGeometry) {
      p.flatness = ComputeFlatness(frame, p.wrinkles, options.calibration, options.flatness);
    } else {
      // One local flatness for both methods (thesis 3.7.2, Eq. 4.6 needs triplets): the
      // geometry parser's wrinkles measure it; the parse keeps the clustering wrinkles.
      const SurfaceMaps maps = ComputeSurfaceMaps(frame, options.surface);
      const std::vector<Wrinkle> geometry = ExtractWrinkles(frame, maps, options.wrinkles);
      p.flatness = ComputeFlatness(frame, geometry, options.calibration, options.flatness);
    }
    p.timings.flatness_ms = MsSince(t);
  }
  p.timings.total_ms = MsSince(t_start);
  return p;
}

std::string ParseToJson(const Parse& p, int indent) {
  using nlohmann::json;
  json j;
  j["method"] = ParseMethodName(p.method);
  json ws = json::array();
  for (size_t i = 0; i < p.wrinkles.size(); ++i) {
    const Wrinkle& w = p.wrinkles[i];
    json pl_px = json::array(), pl = json::array();
    for (const auto& q : w.polyline_px) pl_px.push_back(Vec(q));
    for (const auto& q : w.polyline) pl.push_back(Vec(q));
    ws.push_back({{"index", i},
                  {"polyline_px", pl_px},
                  {"polyline_m", pl},
                  {"end_a_px", Vec(w.end_a_px)},
                  {"end_b_px", Vec(w.end_b_px)},
                  {"centre_px", Vec(w.centre_px)},
                  {"direction_px", Vec(w.direction_px)},
                  {"length_m", Num(w.length)},
                  {"width_m", Num(w.mean_width)},
                  {"height_m", Num(w.mean_height)},
                  {"volume_m3", Num(w.volume)},
                  {"score", Num(w.score)},
                  {"flattening_distance_m", Num(w.flattening_distance)},
                  {"triplet_count", w.triplets.size()},
                  {"pixel_count", w.pixel_count}});
  }
  j["wrinkles"] = ws;
  json gs = json::array();
  for (const GraspCandidate& g : p.grasps)
    gs.push_back({{"px", Vec(g.px)},
                  {"position_m", Vec(g.position)},
                  {"normal", Vec(g.normal)},
                  {"gripper_rotation_rad", Num(g.gripper_rotation)},
                  {"height_m", Num(g.height)},
                  {"width_m", Num(g.width)},
                  {"flatness", Num(g.flatness)},
                  {"wrinkle_index", g.wrinkle_index},
                  {"height_rank", g.height_rank},
                  {"flatness_rank", g.flatness_rank}});
  j["grasp_candidates"] = gs;
  const Flatness& f = p.flatness;
  j["flatness"] = {{"global_instability_nats", Num(f.global_instability)},
                   {"global_percent", Num(f.global_percent)},
                   {"local_volume_m3", Num(f.local_volume)},
                   {"local_log_volume", Num(f.local_log_volume)},
                   {"local_score", Num(f.local_score)},
                   {"local_percent", Num(f.local_percent)},
                   {"visible_area_m2", Num(f.visible_area)},
                   {"coverage", Num(f.coverage)},
                   {"windows", f.windows},
                   {"cloth_pixels", f.cloth_pixels}};
  const ParseTimings& t = p.timings;
  j["timings_ms"] = {{"surface", t.surface_ms},   {"wrinkles", t.wrinkles_ms},
                     {"grasps", t.grasps_ms},     {"flatness", t.flatness_ms},
                     {"total", t.total_ms}};
  return j.dump(indent);
}

}  // namespace cb::perception
