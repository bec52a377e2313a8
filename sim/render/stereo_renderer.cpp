// The simulated stereo head (thesis 2.1.2, 2.1.4; docs/stereo.md "Rendered stereo pairs").
#include "sim/render/stereo_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "cell/error.h"

namespace cb::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

CameraModel Intrinsics(const StereoHeadGeometry& g) {
  CameraModel c;
  c.width = g.width;
  c.height = g.height;
  c.fx = c.fy = g.focal;
  c.cx = 0.5 * (g.width - 1);
  c.cy = 0.5 * (g.height - 1);
  c.dist = {g.k1, g.k2, 0, 0, 0};
  return c;
}

bool Distorted(const CameraModel& c) { return c.dist[0] != 0.0 || c.dist[1] != 0.0; }

// [normalised] radius of the farthest image corner from the principal point.
double CornerRadius(const CameraModel& c) {
  const double x = std::max(c.cx, c.width - 1 - c.cx) / c.fx;
  const double y = std::max(c.cy, c.height - 1 - c.cy) / c.fy;
  return std::hypot(x, y);
}

}  // namespace

Eigen::Vector2d DistortPixel(const CameraModel& camera, double u, double v) {
  const double x = (u - camera.cx) / camera.fx, y = (v - camera.cy) / camera.fy;
  const double r2 = x * x + y * y;
  const double s = 1.0 + camera.dist[0] * r2 + camera.dist[1] * r2 * r2;
  return {camera.fx * x * s + camera.cx, camera.fy * y * s + camera.cy};
}

Eigen::Vector2d UndistortPixel(const CameraModel& camera, double u, double v) {
  const double xd = (u - camera.cx) / camera.fx, yd = (v - camera.cy) / camera.fy;
  const double rd = std::hypot(xd, yd);
  if (rd == 0.0) return {u, v};
  const double k1 = camera.dist[0], k2 = camera.dist[1];
  // Newton on g(r) = r (1 + k1 r^2 + k2 r^4) - rd, monotonic over the image (IsValid).
  double r = rd;
  for (int it = 0; it < 20; ++it) {
    const double r2 = r * r;
    const double g = r * (1.0 + k1 * r2 + k2 * r2 * r2) - rd;
    const double dg = 1.0 + 3.0 * k1 * r2 + 5.0 * k2 * r2 * r2;
    const double step = g / dg;
    r -= step;
    if (std::abs(step) < 1e-15) break;
  }
  const double s = r / rd;
  return {camera.fx * xd * s + camera.cx, camera.fy * yd * s + camera.cy};
}

bool StereoHeadGeometry::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (width < 16 || width > 8192 || height < 16 || height > 8192)
    return fail("resolution must be in [16, 8192] px each way");
  if (!(std::isfinite(focal) && focal > 0)) return fail("focal must be positive and finite");
  if (!(std::isfinite(baseline) && baseline > 0))
    return fail("baseline must be positive and finite");
  if (!(std::isfinite(vergence) && std::abs(vergence) < 60.0 * kPi / 180.0))
    return fail("vergence must be finite and within +-60 deg");
  if (!(std::isfinite(k1) && std::isfinite(k2))) return fail("distortion must be finite");
  // the radial map must be one to one over the image, with margin: g'(r) > 0 up to 1.5 x the
  // corner's radius
  const double rc = 1.5 * CornerRadius(Intrinsics(*this));
  for (int i = 0; i <= 200; ++i) {
    const double r2 = std::pow(rc * i / 200.0, 2);
    if (1.0 + 3.0 * k1 * r2 + 5.0 * k2 * r2 * r2 <= 0.05)
      return fail(
          "distortion (k1, k2) folds the image over (the radial map is not monotonic "
          "up to the image corner)");
  }
  const Eigen::Matrix3d R = world_T_head.linear();
  if (!world_T_head.matrix().allFinite() ||
      (R * R.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0)
    return fail("world_T_head is not a rigid pose");
  return true;
}

Eigen::Isometry3d StereoHeadGeometry::HeadTLeft() const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(-0.5 * baseline, 0, 0);
  // +vergence/2 about y turns the optical axis (0, 0, 1) to (sin, 0, cos): towards +x
  t.linear() = Eigen::AngleAxisd(0.5 * vergence, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return t;
}

Eigen::Isometry3d StereoHeadGeometry::HeadTRight() const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(0.5 * baseline, 0, 0);
  t.linear() = Eigen::AngleAxisd(-0.5 * vergence, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return t;
}

Eigen::Isometry3d StereoHeadGeometry::RightTLeft() const {
  return HeadTRight().inverse() * HeadTLeft();
}

CameraModel StereoHeadGeometry::Left() const {
  CameraModel c = Intrinsics(*this);
  c.world_T_camera = world_T_head * HeadTLeft();
  return c;
}

CameraModel StereoHeadGeometry::Right() const {
  CameraModel c = Intrinsics(*this);
  c.world_T_camera = world_T_head * HeadTRight();
  return c;
}

StereoHeadGeometry StereoHeadGeometry::ClopemaHead() {
  StereoHeadGeometry g;
  g.width = 4928;
  g.height = 3264;
  g.focal = 6000.0;
  g.baseline = 0.2;
  g.vergence = 2.0 * std::atan(0.1 / 1.0);
  return g;
}

StereoHeadGeometry StereoHeadGeometry::Scaled(int new_width) const {
  StereoHeadGeometry g = *this;
  const double f = static_cast<double>(new_width) / width;
  g.width = new_width;
  g.height = static_cast<int>(std::lround(height * f));
  g.focal = focal * f;
  return g;
}

bool StereoRendererOptions::IsValid(std::string* why) const {
  DepthRendererOptions o;
  o.near_clip = near_clip;
  o.far_clip = far_clip;
  o.texture = texture;
  return o.IsValid(why);
}

// One camera: a pinhole DepthRenderer over a canvas that covers every ray of the distorted
// image, and the per-pixel map from the distorted image into that canvas.
struct StereoRenderer::Camera {
  CameraModel model;  // the camera as frames report it (distortion included)
  Eigen::Isometry3d head_T_camera;
  std::unique_ptr<DepthRenderer> renderer;
  cv::Mat map_x, map_y;  // CV_32F: distorted pixel -> canvas pixel (empty: no distortion)

  Camera(const CameraModel& m, const Eigen::Isometry3d& head_T_cam,
         const DepthRendererOptions& options)
      : model(m), head_T_camera(head_T_cam) {
    CameraModel pinhole = m;
    pinhole.dist = {0, 0, 0, 0, 0};
    if (Distorted(m)) {
      map_x.create(m.height, m.width, CV_32F);
      map_y.create(m.height, m.width, CV_32F);
      double u_lo = 1e300, u_hi = -1e300, v_lo = 1e300, v_hi = -1e300;
      for (int v = 0; v < m.height; ++v) {
        float* mx = map_x.ptr<float>(v);
        float* my = map_y.ptr<float>(v);
        for (int u = 0; u < m.width; ++u) {
          const Eigen::Vector2d p = UndistortPixel(m, u, v);
          mx[u] = static_cast<float>(p.x());
          my[u] = static_cast<float>(p.y());
          u_lo = std::min(u_lo, p.x());
          u_hi = std::max(u_hi, p.x());
          v_lo = std::min(v_lo, p.y());
          v_hi = std::max(v_hi, p.y());
        }
      }
      // canvas pixel = pinhole pixel - (x0, y0), 2 px of margin for bilinear sampling
      const double x0 = std::floor(u_lo) - 2, y0 = std::floor(v_lo) - 2;
      pinhole.width = static_cast<int>(std::ceil(u_hi) - x0) + 3;
      pinhole.height = static_cast<int>(std::ceil(v_hi) - y0) + 3;
      pinhole.cx = m.cx - x0;
      pinhole.cy = m.cy - y0;
      map_x -= x0;
      map_y -= y0;
    }
    renderer = std::make_unique<DepthRenderer>(pinhole, options);
  }

  Frame Render(const std::vector<const TriangleMesh*>& meshes, double timestamp) {
    Frame f = renderer->Render(meshes, timestamp);
    CameraModel reported = model;
    reported.world_T_camera = renderer->camera().world_T_camera;
    if (map_x.empty()) {
      // (the renderer reuses an output buffer only once the caller has let go of it)
      f.camera = reported;
      return f;
    }
    Frame out;
    out.camera = reported;
    out.timestamp = f.timestamp;
    // depth and mask by the nearest canvas pixel (no blending across depth edges), colour
    // bilinearly; rays outside the canvas cannot occur (the canvas covers every ray)
    cv::remap(f.depth, out.depth, map_x, map_y, cv::INTER_NEAREST, cv::BORDER_CONSTANT,
              cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
    cv::remap(f.mask, out.mask, map_x, map_y, cv::INTER_NEAREST, cv::BORDER_CONSTANT, 0);
    cv::remap(f.rgb, out.rgb, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT,
              cv::Scalar(0, 0, 0));
    return out;
  }
};

StereoRenderer::StereoRenderer(const StereoHeadGeometry& geometry,
                               const StereoRendererOptions& options)
    : geometry_(geometry), options_(options) {
  std::string why;
  if (!geometry.IsValid(&why)) throw Error("StereoRenderer: invalid head geometry: " + why);
  if (!options.IsValid(&why)) throw Error("StereoRenderer: invalid options: " + why);
  DepthRendererOptions o;
  o.near_clip = options.near_clip;
  o.far_clip = options.far_clip;
  o.render_rgb = true;
  o.texture = options.texture;
  left_ = std::make_unique<Camera>(geometry.Left(), geometry.HeadTLeft(), o);
  right_ = std::make_unique<Camera>(geometry.Right(), geometry.HeadTRight(), o);
}

StereoRenderer::~StereoRenderer() = default;

StereoPair StereoRenderer::Render(const std::vector<const TriangleMesh*>& meshes,
                                  double timestamp) {
  StereoPair p;
  p.left = left_->Render(meshes, timestamp);
  p.right = right_->Render(meshes, timestamp);
  return p;
}

void StereoRenderer::SetHeadPose(const Eigen::Isometry3d& world_T_head) {
  StereoHeadGeometry g = geometry_;
  g.world_T_head = world_T_head;
  std::string why;
  if (!g.IsValid(&why)) throw Error("StereoRenderer: invalid head pose: " + why);
  geometry_ = g;
  left_->renderer->SetCameraPose(world_T_head * left_->head_T_camera);
  right_->renderer->SetCameraPose(world_T_head * right_->head_T_camera);
}

}  // namespace cb::sim
