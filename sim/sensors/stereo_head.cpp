// The simulated stereo head as a depth sensor (thesis 2.1.4-2.1.5; docs/sensors.md).
#include "sim/sensors/stereo_head.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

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
  st::StereoOptions ranged = options_.matcher;
  const st::DisparityRange r = st::DisparityRangeFor(HeadCalibration(options_.geometry),
                                                     options_.min_depth, options_.max_depth);
  ranged.min_dx = r.min_dx;
  ranged.max_dx = r.max_dx;
  ranged.max_dy = r.max_dy;
  if (!ranged.IsValid(&why)) throw Error("stereo head: matcher range: " + why);
}

cv::Mat ToUndistortedGrid(const CameraModel& camera, const cv::Mat& image) {
  if (std::all_of(camera.dist.begin(), camera.dist.end(), [](double d) { return d == 0.0; }))
    return image;
  const cv::Mat K =
      (cv::Mat_<double>(3, 3) << camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  cv::Mat map_x, map_y, out;
  cv::initUndistortRectifyMap(K, cv::Mat(1, 5, CV_64F, const_cast<double*>(camera.dist.data())),
                              cv::Mat(), K, image.size(), CV_32FC1, map_x, map_y);
  const cv::Scalar outside = image.depth() == CV_32F ? cv::Scalar::all(kNaN) : cv::Scalar::all(0);
  cv::remap(image, out, map_x, map_y, cv::INTER_NEAREST, cv::BORDER_CONSTANT, outside);
  return out;
}

const StereoHeadGeometry& StereoHeadSensor::geometry() const {
  return renderer_ ? renderer_->geometry() : options_.geometry;
}

StereoPair StereoHeadSensor::RenderPair() {
  if (!renderer_) renderer_ = std::make_unique<StereoRenderer>(options_.geometry, options_.render);
  StereoScene scene = scene_();
  if (scene.world_T_head) renderer_->SetHeadPose(*scene.world_T_head);
  std::vector<const TriangleMesh*> meshes;
  for (const TriangleMesh& m : scene.meshes) meshes.push_back(&m);
  StereoPair pair = renderer_->Render(meshes, scene.time);
  if (options_.image_noise > 0) {
    // the renderer's buffers are its own: noise goes on copies
    pair.left.rgb = pair.left.rgb.clone();
    pair.right.rgb = pair.right.rgb.clone();
    AddImageNoise(&pair.left.rgb, options_.image_noise, options_.seed, capture_, 0);
    AddImageNoise(&pair.right.rgb, options_.image_noise, options_.seed, capture_, 1);
  }
  ++capture_;
  return pair;
}

CameraModel StereoHeadSensor::Camera() const {
  CameraModel c = geometry().Left();
  c.dist = {0, 0, 0, 0, 0};  // frames are on the undistorted grid
  return c;
}

Frame StereoHeadSensor::DoCapture() {
  last_pair_ = RenderPair();
  st::StereoFrameOptions o;
  o.matcher = options_.matcher;
  o.z_min = options_.min_depth;
  o.z_max = options_.max_depth;
  o.disparity_sigma = options_.disparity_sigma;
  o.min_valid_fraction = options_.min_valid_fraction;
  const StereoHeadGeometry& g = renderer_->geometry();
  const CameraModel left = g.Left();
  last_depth_ = st::DepthFrameFromPair(last_pair_.left.rgb, last_pair_.right.rgb,
                                       HeadCalibration(g), left.world_T_camera, o,
                                       last_pair_.left.timestamp);
  Frame f = last_depth_.frame;
  f.mask = ToUndistortedGrid(left, last_pair_.left.mask);
  return f;
}

}  // namespace cb::sim
