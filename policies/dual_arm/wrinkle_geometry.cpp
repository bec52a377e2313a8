#include "policies/dual_arm/wrinkle_geometry.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "policies/flattening/table_geometry.h"

namespace cb::policies {

int WrinkleByVolumeRank(const std::vector<perception::Wrinkle>& wrinkles, double min_distance,
                        int rank) {
  std::vector<int> order;
  for (int i = 0; i < static_cast<int>(wrinkles.size()); ++i)
    if (wrinkles[i].flattening_distance >= min_distance) order.push_back(i);
  if (order.empty()) return -1;
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return wrinkles[a].volume > wrinkles[b].volume; });
  const int n = static_cast<int>(order.size());
  return order[((rank % n) + n) % n];
}

WrinkleAxis ComputeWrinkleAxis(const perception::Wrinkle& w) {
  WrinkleAxis a;
  std::vector<Eigen::Vector2d> pts = w.polyline_px;
  if (pts.size() < 2) pts = {w.end_a_px, w.end_b_px};
  for (const auto& p : pts) a.mean_px += p;
  a.mean_px /= static_cast<double>(pts.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& p : pts) cov += (p - a.mean_px) * (p - a.mean_px).transpose();
  Eigen::Vector2d axis = w.direction_px;
  if (cov.trace() > 1e-12) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
    axis = es.eigenvectors().col(1);  // largest eigenvalue last
  }
  if (!axis.allFinite() || axis.norm() < 0.5) axis = Eigen::Vector2d::UnitX();
  axis.normalize();
  // a canonical sign, so that the answer does not depend on the polyline's order
  if (axis.x() < 0 || (axis.x() == 0 && axis.y() < 0)) axis = -axis;
  a.axis_px = axis;
  double lo = 0, hi = 0;
  for (const auto& p : pts) {
    const double s = (p - a.mean_px).dot(axis);
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  a.end_a_px = a.mean_px + lo * axis;
  a.end_b_px = a.mean_px + hi * axis;
  a.centre_px = 0.5 * (a.end_a_px + a.end_b_px);
  a.half_centre_px = {0.5 * (a.end_a_px + a.centre_px), 0.5 * (a.centre_px + a.end_b_px)};
  return a;
}

std::vector<Eigen::Vector2d> OutlinePoints(const cv::Mat& region) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(region.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  std::vector<Eigen::Vector2d> out;
  for (const auto& c : contours)
    for (const auto& p : c) out.emplace_back(p.x, p.y);
  return out;
}

ContourHit MarchToContour(const cv::Mat& region, const std::vector<Eigen::Vector2d>& outline,
                          const Eigen::Vector2d& start, const Eigen::Vector2d& dir,
                          double normal_radius_px) {
  ContourHit h;
  if (!InsideRegion(region, start) || !(dir.norm() > 0.5)) return h;
  const double t = MarchToBorder(region, start, dir);
  h.ok = true;
  h.distance_px = t;
  h.px = start + t * dir;
  // the local contour: principal direction of the outline points near the hit
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  int n = 0;
  const double r2 = normal_radius_px * normal_radius_px;
  for (const auto& q : outline)
    if ((q - h.px).squaredNorm() <= r2) {
      mean += q;
      ++n;
    }
  h.inward_normal_px = -dir;
  if (n >= 3) {
    mean /= n;
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (const auto& q : outline)
      if ((q - h.px).squaredNorm() <= r2) cov += (q - mean) * (q - mean).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
    const Eigen::Vector2d tangent = es.eigenvectors().col(1);
    Eigen::Vector2d normal(-tangent.y(), tangent.x());
    if (normal.dot(dir) > 0) normal = -normal;
    if (normal.allFinite() && normal.norm() > 0.5) h.inward_normal_px = normal.normalized();
  }
  return h;
}

bool GraspGeometryOptions::IsValid(std::string* why) const {
  if (!(std::isfinite(contour_radius_px) && contour_radius_px >= 1.0)) {
    if (why) *why = "contour_radius_px must be >= 1";
    return false;
  }
  return true;
}

GraspGeometry ComputeGraspGeometry(const Frame& frame,
                                   const std::vector<perception::Wrinkle>& wrinkles, int index,
                                   const GraspGeometryOptions& options) {
  GraspGeometry g;
  std::string why;
  if (!options.IsValid(&why)) {
    g.why = "invalid options: " + why;
    return g;
  }
  if (index < 0 || index >= static_cast<int>(wrinkles.size())) {
    g.why = "no wrinkle";
    return g;
  }
  if (!frame.IsValid(&why)) {
    g.why = "invalid frame: " + why;
    return g;
  }
  g.wrinkle_index = index;
  g.axis = ComputeWrinkleAxis(wrinkles[index]);
  const cv::Mat region = SolidClothRegion(frame);
  if (cv::countNonZero(region) == 0) {
    g.why = "no cloth in the mask";
    return g;
  }
  const std::vector<Eigen::Vector2d> outline = OutlinePoints(region);
  const Eigen::Vector2d normal(-g.axis.axis_px.y(), g.axis.axis_px.x());
  const std::array<Eigen::Vector2d, 2> starts = {NearestInside(region, g.axis.half_centre_px[0]),
                                                 NearestInside(region, g.axis.half_centre_px[1])};
  const Eigen::Vector2d centre = NearestInside(region, g.axis.centre_px);
  // the side whose contour is nearer for both halves together (ties: +normal)
  double sum_pos = 0, sum_neg = 0;
  std::array<ContourHit, 2> pos, neg;
  for (int k = 0; k < 2; ++k) {
    pos[k] = MarchToContour(region, outline, starts[k], normal, options.contour_radius_px);
    neg[k] = MarchToContour(region, outline, starts[k], -normal, options.contour_radius_px);
    sum_pos += pos[k].distance_px;
    sum_neg += neg[k].distance_px;
  }
  const bool positive = sum_pos <= sum_neg;
  g.pull_dir_px = positive ? normal : Eigen::Vector2d(-normal);
  g.dual = positive ? pos : neg;
  g.single = MarchToContour(region, outline, centre, g.pull_dir_px, options.contour_radius_px);
  if (!g.dual[0].ok || !g.dual[1].ok || !g.single.ok) {
    g.why = "wrinkle is not over the cloth region";
    return g;
  }
  g.ok = true;
  return g;
}

std::optional<Eigen::Vector3d> SurfacePoint(const Frame& frame, const Eigen::Vector2d& px) {
  double z_world = 0.0;
  if (!frame.depth.empty()) {
    const int u = std::clamp(static_cast<int>(std::lround(px.x())), 0, frame.depth.cols - 1);
    const int v = std::clamp(static_cast<int>(std::lround(px.y())), 0, frame.depth.rows - 1);
    const float z = frame.depth.at<float>(v, u);
    if (std::isfinite(z))
      z_world = (frame.camera.world_T_camera * frame.camera.Backproject(px.x(), px.y(), z)).z();
  }
  return PixelOnPlane(frame.camera, px, std::max(0.0, z_world));
}

std::optional<Eigen::Vector2d> ImageDirToTable(const CameraModel& camera, const Eigen::Vector2d& px,
                                               const Eigen::Vector2d& dir_px, double z) {
  const auto a = PixelOnPlane(camera, px, z);
  const auto b = PixelOnPlane(camera, px + dir_px, z);
  if (!a || !b) return std::nullopt;
  const Eigen::Vector2d d = (*b - *a).head<2>();
  if (!(d.norm() > 1e-12)) return std::nullopt;
  return d.normalized();
}

std::optional<FlatteningParameters> ToWorld(const Frame& frame, const ContourHit& hit,
                                            const Eigen::Vector2d& pull_dir_px, double distance) {
  if (!hit.ok) return std::nullopt;
  const auto p = SurfacePoint(frame, hit.px);
  if (!p) return std::nullopt;
  const auto g = ImageDirToTable(frame.camera, hit.px, hit.inward_normal_px, p->z());
  const auto f = ImageDirToTable(frame.camera, hit.px, pull_dir_px, p->z());
  if (!g || !f) return std::nullopt;
  FlatteningParameters out;
  out.grasp_point = *p;
  out.grasp_dir = *g;
  out.pull_dir = *f;
  out.distance = distance;
  out.grasp_px = hit.px;
  return out;
}

int ArmForPullDirection(const Eigen::Vector2d& pull_dir_world) {
  return pull_dir_world.x() < 0 ? 0 : 1;
}

bool IsFlat(const std::vector<perception::Wrinkle>& wrinkles, double threshold) {
  for (const auto& w : wrinkles)
    if (!(w.flattening_distance < threshold)) return false;
  return true;
}

}  // namespace cb::policies
