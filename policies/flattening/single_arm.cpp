#include "policies/flattening/single_arm.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "policies/flattening/cloth_region.h"
#include "policies/flattening/table_geometry.h"

namespace cb::policies {

bool SingleArmOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(std::isfinite(metres_per_score) && metres_per_score > 0))
    return fail("metres_per_score must be positive");
  if (!(min_pull >= 0 && max_pull > 0 && min_pull <= max_pull))
    return fail("need 0 <= min_pull <= max_pull and max_pull > 0");
  if (!(speed > 0)) return fail("speed must be positive");
  if (!(grasp_radius > 0)) return fail("grasp_radius must be positive");
  if (!(border_inset >= 0)) return fail("border_inset must be >= 0");
  return true;
}

namespace {

// The height [m] of the surface seen at pixel px (its world z), or 0 (the table) when unknown.
double SurfaceHeight(const Frame& frame, const Eigen::Vector2d& px) {
  const int u = std::clamp(static_cast<int>(std::lround(px.x())), 0, frame.depth.cols - 1);
  const int v = std::clamp(static_cast<int>(std::lround(px.y())), 0, frame.depth.rows - 1);
  const float z = frame.depth.at<float>(v, u);
  if (!std::isfinite(z)) return 0.0;
  return (frame.camera.world_T_camera * frame.camera.Backproject(px.x(), px.y(), z)).z();
}

}  // namespace

SingleArmDecision DecideSingleArmPull(const Frame& frame,
                                      const std::vector<perception::Wrinkle>& wrinkles,
                                      const SingleArmOptions& options) {
  SingleArmDecision d;
  std::string why;
  if (!options.IsValid(&why)) {
    d.why_none = "invalid options: " + why;
    return d;
  }
  if (!frame.IsValid(&why)) {
    d.why_none = "invalid frame: " + why;
    return d;
  }
  if (wrinkles.empty()) {
    d.why_none = "no wrinkle";
    return d;
  }
  // The largest wrinkle as the method ranks it (thesis 3.6: ranked by Eq. 4.6, the top one
  // flattened; Alg. 1 takes the largest cluster): the parse lists wrinkles largest first.
  const int best = 0;
  const perception::Wrinkle& w = wrinkles[best];
  d.wrinkle_index = best;
  d.wrinkle_score = w.score;

  // Centre and principal direction by PCA (3.6). A ridge curve gives them itself; a wrinkle
  // known only by its end points (the clustering baseline's chord, Alg. 1 line 7) carries the
  // PCA of its pixels (centre_px, direction_px), and its end points are projected on that axis.
  std::vector<Eigen::Vector2d> pts = w.polyline_px;
  if (pts.size() < 2) pts = {w.end_a_px, w.end_b_px};
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Vector2d axis = w.direction_px.normalized();
  // (pixel_count > 0: the PCA was taken over counted pixels; without it the chord is all there is)
  const bool chord_only = pts.size() == 2 && w.pixel_count > 0 && w.direction_px.allFinite() &&
                          w.direction_px.norm() > 0.5 && w.centre_px.allFinite();
  if (chord_only) {
    mean = w.centre_px;
  } else {
    for (const auto& p : pts) mean += p;
    mean /= static_cast<double>(pts.size());
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (const auto& p : pts) cov += (p - mean) * (p - mean).transpose();
    if (cov.trace() > 1e-12) {
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
      axis = es.eigenvectors().col(1);  // largest eigenvalue last
    }
  }
  if (!axis.allFinite() || axis.norm() < 0.5) axis = Eigen::Vector2d::UnitX();
  double lo = 0, hi = 0;
  for (const auto& p : pts) {
    const double s = (p - mean).dot(axis);
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  d.end_a_px = mean + lo * axis;
  d.end_b_px = mean + hi * axis;
  d.centre_px = 0.5 * (d.end_a_px + d.end_b_px);  // midpoint of the end points: the bisector's foot

  // The perpendicular bisector meets the cloth outline on both sides; take the nearer one.
  const cv::Mat region = SolidClothRegion(frame);
  if (cv::countNonZero(region) == 0) {
    d.why_none = "no cloth in the mask";
    return d;
  }
  const Eigen::Vector2d start = NearestInside(region, d.centre_px);
  const Eigen::Vector2d normal(-axis.y(), axis.x());
  const double t_pos = MarchToBorder(region, start, normal);
  const double t_neg = MarchToBorder(region, start, -normal);
  d.pull_dir_px = t_pos <= t_neg ? normal : Eigen::Vector2d(-normal);
  d.border_px = start + std::min(t_pos, t_neg) * d.pull_dir_px;

  // Into the world: the border point on the cloth surface, the pull direction in the table plane.
  const double z_border = SurfaceHeight(frame, d.border_px);
  const auto b = PixelOnPlane(frame.camera, d.border_px, z_border);
  const auto b2 = PixelOnPlane(frame.camera, d.border_px + d.pull_dir_px, z_border);
  if (!b || !b2) {
    d.why_none = "border point does not meet the table plane through the camera";
    return d;
  }
  Eigen::Vector2d dir_w = (*b2 - *b).head<2>();
  if (dir_w.norm() < 1e-12) {
    d.why_none = "degenerate pull direction";
    return d;
  }
  dir_w.normalize();
  const double length =
      std::clamp(options.metres_per_score * std::max(w.score, 0.0), options.min_pull,
                 options.max_pull);
  PullAction pull;
  pull.grasp_point = *b;
  pull.grasp_point.head<2>() -= options.border_inset * dir_w;
  pull.displacement = length * dir_w;
  pull.speed = options.speed;
  pull.grasp_radius = options.grasp_radius;
  d.pull = pull;
  return d;
}

}  // namespace cb::policies
