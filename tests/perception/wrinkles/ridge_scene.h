#pragma once
// A Gaussian ridge on a rectangular cloth seen by the overhead camera, with its analytic truth:
//
//   h(s) = base + A exp(-s^2 / (2 sigma^2)),  s = signed distance across the ridge [m].
//
// The contours (convex/concave boundary) are where h'' = 0: s = +-sigma, at height
// base + A e^{-1/2}. So the triplet of the crest (s = 0) and the two contour points is a
// triangle with base c = 2 sigma (both contour points at the same height) and height
// A (1 - e^{-1/2}) (the crest above the chord): true width = 2 sigma, true triplet height
// = A (1 - e^{-1/2}) ~ 0.3935 A. The surface path between the contours has length
// G = 2 int_0^sigma sqrt(1 + h'(s)^2) ds, h'(s) = -A s / sigma^2 e^{-s^2 / (2 sigma^2)}, so the
// flattening distance of Eq. 4.7 is 1.10 (G - 2 sigma).

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <utility>

#include "perception/surface/surface_maps.h"
#include "tests/support/synthetic_depth.h"

namespace cb::perception::testing {

struct RidgeScene {
  double height = 0.03;               ///< A [m]
  double sigma = 0.02;                ///< [m]
  double angle = 0.0;                 ///< [rad] ridge direction from world +x
  double base = 0.005;                ///< [m] base plane height (synthetic_depth.h default)
  double size_x = 0.5, size_y = 0.4;  ///< [m] cloth rectangle

  Eigen::Vector2d Dir() const { return {std::cos(angle), std::sin(angle)}; }
  Eigen::Vector2d Normal() const { return {-std::sin(angle), std::cos(angle)}; }
  double TrueTripletHeight() const { return height * (1 - std::exp(-0.5)); }
  double TrueWidth() const { return 2 * sigma; }
  /// Arc length of the cross-section between the contours (Simpson, 2000 intervals).
  double TrueContourGeodesic() const {
    const int n = 2000;
    auto f = [&](double s) {
      const double d = -height * s / (sigma * sigma) * std::exp(-0.5 * s * s / (sigma * sigma));
      return std::sqrt(1 + d * d);
    };
    double sum = f(0) + f(sigma);
    for (int i = 1; i < n; ++i) sum += (i % 2 ? 4 : 2) * f(sigma * i / n);
    return 2 * sum * (sigma / n) / 3;
  }
  /// Unit surface normal (camera frame) at the surface point above `p_camera`'s world x-y:
  /// world (-grad h, 1) normalised, grad h = h'(s) Normal(),
  /// h'(s) = -A s / sigma^2 e^{-s^2 / (2 sigma^2)}.
  Eigen::Vector3d TrueNormalCamera(const CameraModel& cam, const Eigen::Vector3d& p_camera) const {
    const Eigen::Vector3d pw = cam.world_T_camera * p_camera;
    const double s = pw.head<2>().dot(Normal());
    const double dh = -height * s / (sigma * sigma) * std::exp(-0.5 * s * s / (sigma * sigma));
    const Eigen::Vector3d nw = Eigen::Vector3d(-dh * Normal().x(), -dh * Normal().y(), 1.0);
    return cam.world_T_camera.linear().transpose() * nw.normalized();
  }
  /// Image direction of the ridge (image right = world +x, image up = world +y).
  Eigen::Vector2d ImageDir() const { return {std::cos(angle), -std::sin(angle)}; }

  /// Parameter range [t0, t1] of the line offset + t Dir() inside the rectangle shrunk by
  /// `inset` [m] on every side.
  std::pair<double, double> Clip(double offset, double inset) const {
    const Eigen::Vector2d o = offset * Normal(), d = Dir();
    double t0 = -1e9, t1 = 1e9;
    const double half[2] = {0.5 * size_x - inset, 0.5 * size_y - inset};
    for (int k = 0; k < 2; ++k) {
      if (std::abs(d[k]) < 1e-12) continue;
      double a = (-half[k] - o[k]) / d[k], b = (half[k] - o[k]) / d[k];
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a);
      t1 = std::min(t1, b);
    }
    return {t0, t1};
  }
  /// True length of the crest inside the rectangle shrunk by `inset` [m].
  double TrueLength(double inset) const {
    const auto [t0, t1] = Clip(0, inset);
    return std::max(0.0, t1 - t0);
  }

  Frame Render(const CameraModel& camera, const cb::testing::SyntheticOptions& opt = {}) const {
    return cb::testing::RenderHeightField(
        camera, cb::testing::GaussianRidge(height, sigma, angle, 0, 0, base),
        cb::testing::Rectangle(size_x, size_y), opt);
  }
};

/// Image pixel of a world point.
inline cv::Point2d ToImage(const CameraModel& cam, const Eigen::Vector3d& world) {
  const Eigen::Vector2d p = cam.Project(cam.world_T_camera.inverse() * world);
  return {p.x(), p.y()};
}

/// Draws the line {offset Normal + t Dir, z} clipped with `inset` into `img` (sub-pixel ends).
inline void DrawWorldLine(const RidgeScene& sc, const CameraModel& cam, double offset, double z,
                          double inset, cv::Mat* img) {
  const auto [t0, t1] = sc.Clip(offset, inset);
  if (!(t1 > t0)) return;
  auto at = [&](double t) {
    const Eigen::Vector2d q = offset * sc.Normal() + t * sc.Dir();
    return ToImage(cam, {q.x(), q.y(), z});
  };
  const cv::Point2d a = at(t0), b = at(t1);
  constexpr int kShift = 4;
  cv::line(*img, cv::Point(cvRound(a.x * 16), cvRound(a.y * 16)),
           cv::Point(cvRound(b.x * 16), cvRound(b.y * 16)), cv::Scalar(255), 1, cv::LINE_8, kShift);
}

/// Surface maps drawn from the analytic truth (no surface stage): valid = mask, height = -depth,
/// type 'ridge' where |s| < sigma, ridge line on the crest, contours at s = +-sigma, all clipped
/// `inset` [m] inside the cloth.
inline SurfaceMaps AnalyticMaps(const RidgeScene& sc, const Frame& f, double inset = 0.01) {
  SurfaceMaps m;
  m.valid = f.mask.clone();
  m.height = -f.depth;
  m.height.setTo(0, f.mask == 0);
  double zsum = 0;
  int zn = 0;
  m.shape_type = cv::Mat(f.depth.size(), CV_8U, cv::Scalar(static_cast<int>(ShapeType::kNone)));
  for (int v = 0; v < f.depth.rows; ++v) {
    for (int u = 0; u < f.depth.cols; ++u) {
      if (!f.mask.at<uint8_t>(v, u)) continue;
      const double z = f.depth.at<float>(v, u);
      zsum += z;
      ++zn;
      const Eigen::Vector3d w = f.camera.world_T_camera * f.camera.Backproject(u, v, z);
      const double s = w.head<2>().dot(sc.Normal());
      if (std::abs(s) < sc.sigma) m.shape_type.at<uint8_t>(v, u) = uint8_t(ShapeType::kRidge);
    }
  }
  m.pixel_pitch = zn ? (zsum / zn) / f.camera.fx : 0;
  m.ridges = cv::Mat::zeros(f.depth.size(), CV_8U);
  m.contours = cv::Mat::zeros(f.depth.size(), CV_8U);
  DrawWorldLine(sc, f.camera, 0, sc.base + sc.height, inset, &m.ridges);
  const double zc = sc.base + sc.height * std::exp(-0.5);
  DrawWorldLine(sc, f.camera, sc.sigma, zc, inset, &m.contours);
  DrawWorldLine(sc, f.camera, -sc.sigma, zc, inset, &m.contours);
  return m;
}

}  // namespace cb::perception::testing
