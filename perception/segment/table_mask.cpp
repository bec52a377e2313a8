// The cloth mask from depth alone (docs/sensors.md).
#include "perception/segment/table_mask.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "cell/error.h"

namespace cb::perception {
namespace {

struct Sample {
  Eigen::Vector3d p;
  double tolerance;  // [m] inlier distance at this point's depth
};

// Least-squares plane through points (smallest eigenvector of the covariance), normal towards
// the camera (the origin).
bool FitPlane(const std::vector<Eigen::Vector3d>& pts, TablePlane* plane) {
  if (pts.size() < 3) return false;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : pts) c += p;
  c /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) cov += (p - c) * (p - c).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  Eigen::Vector3d n = es.eigenvectors().col(0);
  double d = -n.dot(c);
  if (d < 0) n = -n, d = -d;  // the camera (origin) at positive height
  plane->normal = n;
  plane->offset = d;
  return std::isfinite(d) && n.allFinite();
}

cv::Mat Disk(int r) { return cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * r + 1, 2 * r + 1}); }

}  // namespace

bool TableMaskOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why) *why = "TableMaskOptions: " + m;
    return false;
  };
  const double v[] = {inlier_sigmas, inlier_margin, cloth_sigmas, cloth_margin};
  for (double x : v)
    if (!(std::isfinite(x) && x >= 0)) return fail("sigmas and margins must be finite and >= 0");
  if (inlier_margin <= 0 && inlier_sigmas <= 0) return fail("the inlier distance must be > 0");
  if (ransac_iterations < 1 || sample_stride < 1) return fail("iterations and stride must be >= 1");
  if (!(min_plane_fraction > 0 && min_plane_fraction <= 1))
    return fail("min_plane_fraction must be in (0, 1]");
  if (open_radius < 0 || close_radius < 0 || median_radius < 0 || median_radius > 20)
    return fail("radii must be >= 0 (median_radius <= 20)");
  if (!(min_component_fraction >= 0 && min_component_fraction <= 1) || max_components < 1)
    return fail("min_component_fraction in [0, 1], max_components >= 1");
  return true;
}

TableMask SegmentClothFromDepth(const cv::Mat& depth, const CameraModel& camera,
                                const DepthNoise& noise, const TableMaskOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw Error("SegmentClothFromDepth: " + why);
  if (!camera.IsValid(&why)) throw Error("SegmentClothFromDepth: camera: " + why);
  if (!noise.IsValid(&why)) throw Error("SegmentClothFromDepth: " + why);
  if (depth.type() != CV_32FC1 || depth.cols != camera.width || depth.rows != camera.height)
    throw Error("SegmentClothFromDepth: depth must be CV_32F of the camera's size");
  const int rows = depth.rows, cols = depth.cols;
  TableMask out;
  out.mask = cv::Mat::zeros(rows, cols, CV_8U);
  auto tolerance = [&](double z) { return o.inlier_sigmas * noise.TotalSigma(z) + o.inlier_margin; };

  std::vector<Sample> samples;
  for (int v = 0; v < rows; v += o.sample_stride)
    for (int u = 0; u < cols; u += o.sample_stride) {
      const float z = depth.at<float>(v, u);
      if (std::isfinite(z) && z > 0) samples.push_back({camera.Backproject(u, v, z), tolerance(z)});
    }
  for (int v = 0; v < rows; ++v)
    for (int u = 0; u < cols; ++u) {
      const float z = depth.at<float>(v, u);
      out.depth_pixels += std::isfinite(z) && z > 0;
    }
  if (samples.size() < 3) {
    out.reason = "no depth to find a table in (" + std::to_string(out.depth_pixels) +
                 " pixels with depth)";
    return out;
  }

  // RANSAC: the 3-point plane with the most inliers (ties: the first found).
  std::mt19937_64 rng(o.seed);
  std::uniform_int_distribution<size_t> pick(0, samples.size() - 1);
  size_t best = 0;
  TablePlane best_plane;
  for (int it = 0; it < o.ransac_iterations; ++it) {
    const Eigen::Vector3d &a = samples[pick(rng)].p, &b = samples[pick(rng)].p,
                          &c = samples[pick(rng)].p;
    Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() < 1e-12) continue;
    n.normalize();
    TablePlane pl;
    pl.normal = n;
    pl.offset = -n.dot(a);
    size_t count = 0;
    for (const Sample& s : samples) count += std::abs(pl.Height(s.p)) <= s.tolerance;
    if (count > best) best = count, best_plane = pl;
  }
  const double fraction = static_cast<double>(best) / samples.size();
  if (best < 3 || fraction < o.min_plane_fraction) {
    out.reason = "no table plane: the largest plane holds " + std::to_string(fraction * 100) +
                 " % of the pixels with depth (need " + std::to_string(o.min_plane_fraction * 100) +
                 " %)";
    return out;
  }
  // Refine twice by least squares on the inliers.
  TablePlane plane = best_plane;
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<Eigen::Vector3d> in;
    for (const Sample& s : samples)
      if (std::abs(plane.Height(s.p)) <= s.tolerance) in.push_back(s.p);
    TablePlane refined;
    if (!FitPlane(in, &refined)) break;
    plane = refined;
  }
  // The bend: least squares of the inliers' heights over the quadratic, twice.
  for (int pass = 0; o.fit_bend && pass < 2; ++pass) {
    Eigen::Matrix<double, 6, 6> ata = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> atb = Eigen::Matrix<double, 6, 1>::Zero();
    int n = 0;
    for (const Sample& s : samples) {
      const double h = plane.Height(s.p);
      if (std::abs(h) > s.tolerance) continue;
      const double a = s.p.x() / s.p.z(), b = s.p.y() / s.p.z();
      Eigen::Matrix<double, 6, 1> row;
      row << 1, a, b, a * a, a * b, b * b;
      // the residual to the plane alone, so the fit is of the whole bend
      const double r = plane.normal.dot(s.p) + plane.offset;
      ata += row * row.transpose();
      atb += row * r;
      ++n;
    }
    if (n < 12) break;
    const Eigen::Matrix<double, 6, 1> c = ata.ldlt().solve(atb);
    if (!c.allFinite()) break;
    plane.bend = c;
  }
  double ss = 0;
  int n_in = 0;
  for (const Sample& s : samples)
    if (std::abs(plane.Height(s.p)) <= s.tolerance) ss += plane.Height(s.p) * plane.Height(s.p), ++n_in;
  out.plane = plane;
  out.table_inliers = n_in;
  out.table_rms = n_in > 0 ? std::sqrt(ss / n_in) : 0;

  // Cloth: the median height is higher above the table than the noise explains.
  cv::Mat height(rows, cols, CV_32F, cv::Scalar(0)), nodata = cv::Mat::zeros(rows, cols, CV_8U);
  for (int v = 0; v < rows; ++v)
    for (int u = 0; u < cols; ++u) {
      const float z = depth.at<float>(v, u);
      if (!(std::isfinite(z) && z > 0)) {
        nodata.at<uint8_t>(v, u) = 255;
        continue;
      }
      height.at<float>(v, u) = static_cast<float>(plane.Height(camera.Backproject(u, v, z)));
    }
  const int r = o.median_radius;
  const double shrink = r > 0 ? 1.2533 / (2 * r + 1) : 1.0;
  cv::Mat raw = cv::Mat::zeros(rows, cols, CV_8U);
  std::vector<float> window;
  window.reserve(static_cast<size_t>((2 * r + 1) * (2 * r + 1)));
  for (int v = 0; v < rows; ++v)
    for (int u = 0; u < cols; ++u) {
      if (nodata.at<uint8_t>(v, u)) continue;
      window.clear();
      for (int y = std::max(0, v - r); y <= std::min(rows - 1, v + r); ++y)
        for (int x = std::max(0, u - r); x <= std::min(cols - 1, u + r); ++x)
          if (!nodata.at<uint8_t>(y, x)) window.push_back(height.at<float>(y, x));
      std::nth_element(window.begin(), window.begin() + window.size() / 2, window.end());
      const double h = window[window.size() / 2];
      const double z = depth.at<float>(v, u);
      if (h > o.cloth_sigmas * shrink * noise.TotalSigma(z) + o.cloth_margin)
        raw.at<uint8_t>(v, u) = 255;
    }
  // Dropouts enclosed by cloth count as cloth before the morphology (a band of missing data
  // along a fold would otherwise split it).
  {
    cv::Mat labels, stats, cent;
    const cv::Mat not_raw = ~raw;
    const int n = cv::connectedComponentsWithStats(not_raw, labels, stats, cent, 4, CV_32S);
    std::vector<int> nan_count(n, 0);
    std::vector<char> open(n, 0);
    for (int v = 0; v < rows; ++v)
      for (int u = 0; u < cols; ++u) {
        const int l = labels.at<int>(v, u);
        if (l == 0) continue;
        nan_count[l] += nodata.at<uint8_t>(v, u) != 0;
        if (u == 0 || v == 0 || u == cols - 1 || v == rows - 1) open[l] = 1;
      }
    for (int v = 0; v < rows; ++v)
      for (int u = 0; u < cols; ++u) {
        const int l = labels.at<int>(v, u);
        if (l != 0 && !open[l] && 2 * nan_count[l] >= stats.at<int>(l, cv::CC_STAT_AREA))
          raw.at<uint8_t>(v, u) = 255;
      }
  }
  cv::Mat m = raw;
  if (o.open_radius > 0) cv::morphologyEx(m, m, cv::MORPH_OPEN, Disk(o.open_radius));
  if (o.close_radius > 0) cv::morphologyEx(m, m, cv::MORPH_CLOSE, Disk(o.close_radius));
  // Keep the largest components.
  cv::Mat labels, stats, cent;
  const int n = cv::connectedComponentsWithStats(m, labels, stats, cent, 8, CV_32S);
  std::vector<std::pair<int, int>> comps;  // (area, label)
  for (int l = 1; l < n; ++l) comps.push_back({stats.at<int>(l, cv::CC_STAT_AREA), l});
  std::sort(comps.begin(), comps.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : a.second < b.second;
  });
  std::vector<char> keep(n, 0);
  for (size_t k = 0; k < comps.size() && static_cast<int>(k) < o.max_components; ++k)
    if (comps[k].first >= o.min_component_fraction * comps[0].first) keep[comps[k].second] = 1;
  for (int v = 0; v < rows; ++v)
    for (int u = 0; u < cols; ++u)
      if (keep[labels.at<int>(v, u)]) out.mask.at<uint8_t>(v, u) = 255;
  out.ok = true;
  return out;
}

}  // namespace cb::perception
