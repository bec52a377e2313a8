// The simulated stereo head as a depth sensor (thesis 2.1.4-2.1.5; docs/sensors.md).
#include "sim/sensors/stereo_head.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

#include "cell/error.h"

namespace cb::sim {
namespace {

namespace st = perception::stereo;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// SplitMix64's finaliser (Steele, Lea and Flood 2014) as a counter-based generator.
std::uint64_t Mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}
double Unit(std::uint64_t bits) { return (static_cast<double>(bits >> 11) + 0.5) * 0x1.0p-53; }

std::string Size(const cv::Mat& m) {
  return std::to_string(m.cols) + " x " + std::to_string(m.rows);
}

}  // namespace

bool StereoHeadOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!geometry.IsValid(why) || !render.IsValid(why) || !matcher.IsValid(why)) return false;
  if (!(std::isfinite(min_depth) && std::isfinite(max_depth) && min_depth > 0 &&
        max_depth > min_depth))
    return fail("depth range must satisfy 0 < min_depth < max_depth (finite)");
  if (!(min_valid_fraction >= 0 && min_valid_fraction <= 1))
    return fail("min_valid_fraction must be in [0, 1]");
  if (!(image_noise >= 0 && image_noise <= 64))
    return fail("image_noise must be in [0, 64] grey levels");
  return true;
}

st::StereoCalibration HeadCalibration(const StereoHeadGeometry& g) {
  st::StereoCalibration c;
  const CameraModel L = g.Left(), R = g.Right();
  c.width = g.width;
  c.height = g.height;
  c.K_left << L.fx, 0, L.cx, 0, L.fy, L.cy, 0, 0, 1;
  c.K_right << R.fx, 0, R.cx, 0, R.fy, R.cy, 0, 0, 1;
  c.dist_left = L.dist;
  c.dist_right = R.dist;
  const Eigen::Isometry3d rl = g.RightTLeft();
  c.R = rl.linear();
  c.T = rl.translation();
  return c;
}

void SetSearchRange(const StereoHeadGeometry& g, double min_depth, double max_depth,
                    st::StereoOptions* o) {
  const CameraModel L = g.Left(), R = g.Right();
  const Eigen::Isometry3d rl = g.RightTLeft();
  double dx_lo = 1e300, dx_hi = -1e300, dy_abs = 0;
  constexpr int kN = 16;
  for (int i = 0; i <= kN; ++i)
    for (int j = 0; j <= kN; ++j) {
      const double u = (g.width - 1) * i / double(kN), v = (g.height - 1) * j / double(kN);
      const Eigen::Vector2d pu = UndistortPixel(L, u, v);
      for (double z : {min_depth, max_depth}) {
        const Eigen::Vector3d xr = rl * L.Backproject(pu.x(), pu.y(), z);
        if (xr.z() <= 0) continue;
        const Eigen::Vector2d qu = R.Project(xr);
        const Eigen::Vector2d q = DistortPixel(R, qu.x(), qu.y());
        dx_lo = std::min(dx_lo, u - q.x());
        dx_hi = std::max(dx_hi, u - q.x());
        dy_abs = std::max(dy_abs, std::abs(v - q.y()));
      }
    }
  o->min_dx = static_cast<int>(std::floor(dx_lo)) - 2;
  o->max_dx = static_cast<int>(std::ceil(dx_hi)) + 2;
  o->max_dy = dy_abs < 0.25 ? 0 : static_cast<int>(std::ceil(dy_abs)) + 1;
}

void AddImageNoise(cv::Mat* bgr, double sigma, std::uint64_t seed, std::uint64_t capture,
                   int camera) {
  if (bgr->depth() != CV_8U) throw Error("stereo head: image noise needs an 8-bit image");
  if (sigma <= 0) return;
  constexpr double kTwoPi = 6.283185307179586;
  const std::uint64_t stream =
      Mix64(Mix64(Mix64(seed) ^ capture) ^ static_cast<std::uint64_t>(camera));
  const int ch = bgr->channels();
  for (int y = 0; y < bgr->rows; ++y) {
    uint8_t* row = bgr->ptr<uint8_t>(y);
    for (int x = 0; x < bgr->cols * ch; ++x) {
      const std::uint64_t c = static_cast<std::uint64_t>(y) * bgr->cols * ch + x;
      // one Box-Muller normal per counter (the cosine branch)
      const double r = std::sqrt(-2.0 * std::log(Unit(Mix64(stream ^ Mix64(2 * c)))));
      const double t = kTwoPi * Unit(Mix64(stream ^ Mix64(2 * c + 1)));
      const double v = row[x] + sigma * r * std::cos(t);
      row[x] = static_cast<uint8_t>(std::clamp(std::lround(v), 0l, 255l));
    }
  }
}

StereoDepth DepthFromStereoPair(const cv::Mat& left, const cv::Mat& right,
                                const st::StereoCalibration& calibration,
                                const st::StereoOptions& matcher, double min_depth,
                                double max_depth, double min_valid_fraction) {
  if (left.empty() || right.empty()) throw Error("stereo head: an image of the pair is empty");
  if (left.size() != right.size())
    throw Error("stereo head: the left image is " + Size(left) + " px but the right one is " +
                Size(right) + " px (a pair must have one size)");
  if (left.type() != right.type())
    throw Error("stereo head: the left and right images have different pixel types");
  if (left.cols != calibration.width || left.rows != calibration.height)
    throw Error("stereo head: the pair is " + Size(left) + " px but the calibration is for " +
                std::to_string(calibration.width) + " x " + std::to_string(calibration.height) +
                " px");
  StereoDepth out;
  out.match = st::MatchStereo(left, right, matcher);
  out.depth = st::Triangulate(out.match, calibration);
  const float lo = static_cast<float>(0.5 * min_depth), hi = static_cast<float>(2.0 * max_depth);
  int valid = 0;
  for (int y = 0; y < out.depth.rows; ++y) {
    float* z = out.depth.ptr<float>(y);
    for (int x = 0; x < out.depth.cols; ++x) {
      if (!(z[x] >= lo && z[x] <= hi)) z[x] = kNaN;
      if (!std::isnan(z[x])) ++valid;
    }
  }
  const double total = static_cast<double>(out.depth.total());
  out.valid_fraction = valid / total;
  if (out.valid_fraction < min_valid_fraction) {
    // say why: the share of each reason the matcher gave
    std::array<int, 6> count{};
    for (int y = 0; y < out.match.reason.rows; ++y) {
      const uint8_t* r = out.match.reason.ptr<uint8_t>(y);
      for (int x = 0; x < out.match.reason.cols; ++x)
        if (r[x] < count.size()) ++count[r[x]];
    }
    char buf[160];
    std::snprintf(buf, sizeof(buf),
                  "stereo head: only %.2f %% of the pixels matched (below %.2f %%)",
                  100.0 * out.valid_fraction, 100.0 * min_valid_fraction);
    std::string why = buf;
    std::string reasons;
    for (int k = 1; k < 6; ++k) {
      if (count[k] == 0) continue;
      std::snprintf(buf, sizeof(buf), "%s%s %.1f %%", reasons.empty() ? "" : ", ",
                    st::InvalidName(static_cast<st::Invalid>(k)), 100.0 * count[k] / total);
      reasons += buf;
    }
    if (!reasons.empty()) why += "; no match: " + reasons;
    if (count[static_cast<int>(st::Invalid::kTextureless)] > 0.5 * total)
      why += " (the scene has no texture to match)";
    out.fault = why;
    out.depth.setTo(cv::Scalar(kNaN));
  }
  return out;
}

StereoHeadSensor::StereoHeadSensor(const StereoHeadOptions& options,
                                   const Eigen::Isometry3d& world_T_head, SceneFn scene)
    : options_(options), scene_(std::move(scene)) {
  options_.geometry.world_T_head = world_T_head;
  if (options_.auto_texture_scale && options_.geometry.focal > 0) {
    const double z = 0.5 * (options_.min_depth + options_.max_depth);
    options_.render.texture.scale = 3.0 * z / options_.geometry.focal;
    options_.render.texture.weave_period = 2.0 * options_.render.texture.scale;
  }
  std::string why;
  if (!options_.IsValid(&why)) throw Error("stereo head: " + why);
  if (!scene_) throw Error("stereo head: no scene function");
  matcher_ = options_.matcher;
  SetSearchRange(options_.geometry, options_.min_depth, options_.max_depth, &matcher_);
  if (!matcher_.IsValid(&why)) throw Error("stereo head: matcher range: " + why);
}

CameraModel StereoHeadSensor::Camera() const {
  return renderer_ ? renderer_->geometry().Left() : options_.geometry.Left();
}

Frame StereoHeadSensor::DoCapture() {
  if (!renderer_) renderer_ = std::make_unique<StereoRenderer>(options_.geometry, options_.render);
  StereoScene scene = scene_();
  if (scene.world_T_head) renderer_->SetHeadPose(*scene.world_T_head);
  std::vector<const TriangleMesh*> meshes;
  for (const TriangleMesh& m : scene.meshes) meshes.push_back(&m);
  last_pair_ = renderer_->Render(meshes, scene.time);
  if (options_.image_noise > 0) {
    // the renderer's buffers are its own: noise goes on copies
    last_pair_.left.rgb = last_pair_.left.rgb.clone();
    last_pair_.right.rgb = last_pair_.right.rgb.clone();
    AddImageNoise(&last_pair_.left.rgb, options_.image_noise, options_.seed, capture_, 0);
    AddImageNoise(&last_pair_.right.rgb, options_.image_noise, options_.seed, capture_, 1);
  }
  ++capture_;
  last_depth_ = DepthFromStereoPair(
      last_pair_.left.rgb, last_pair_.right.rgb, HeadCalibration(renderer_->geometry()), matcher_,
      options_.min_depth, options_.max_depth, options_.min_valid_fraction);
  Frame f;
  f.depth = last_depth_.depth;
  f.mask = last_pair_.left.mask;
  f.rgb = last_pair_.left.rgb;
  f.camera = last_pair_.left.camera;
  f.timestamp = scene.time;
  f.fault = last_depth_.fault;
  return f;
}

}  // namespace cb::sim
