// Topology spatial distances (thesis 5.3.3, Eq. 5.2-5.3): for each ridge pixel the distance to
// the nearest wrinkle-contour pixel and the height difference between the two, binned 10 x 10.
#include <cmath>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "cell/error.h"
#include "perception/recognition/features/features.h"

namespace cb::perception::recognition {

bool TsdOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = "TsdOptions: " + m;
    return false;
  };
  if (bins < 1 || bins > 100) return fail("bins must be in [1, 100]");
  if (!(range_max > range_min)) return fail("range_max must exceed range_min");
  if (!(min_width >= 0 && max_width >= min_width)) return fail("need 0 <= min_width <= max_width");
  return true;
}

std::vector<TsdPoint> TsdPoints(const SurfaceMaps& maps) {
  std::vector<TsdPoint> out;
  if (maps.ridges.empty() || maps.contours.empty() || maps.height.empty()) return out;
  if (maps.ridges.type() != CV_8UC1 || maps.contours.type() != CV_8UC1 ||
      maps.ridges.size() != maps.contours.size() || maps.height.size() != maps.ridges.size())
    throw Error("TsdPoints: ridges, contours (CV_8U) and height must be of one size (run the "
                "surface chain up to kContours)");
  // Nearest contour pixel of every pixel: distance transform to the zero (contour) pixels, with
  // the label of the nearest one; labels -> coordinates from the contour pixels themselves.
  cv::Mat src = (maps.contours == 0);
  if (cv::countNonZero(src) == src.rows * src.cols) return out;  // no contour
  cv::Mat dist, labels;
  cv::distanceTransform(src, dist, labels, cv::DIST_L2, cv::DIST_MASK_5, cv::DIST_LABEL_PIXEL);
  std::vector<cv::Point> where(1);
  for (int v = 0; v < src.rows; ++v)
    for (int u = 0; u < src.cols; ++u)
      if (!src.at<uint8_t>(v, u)) {
        const int l = labels.at<int>(v, u);
        if (l >= static_cast<int>(where.size())) where.resize(l + 1, cv::Point(-1, -1));
        where[l] = {u, v};
      }
  for (int v = 0; v < src.rows; ++v) {
    const uint8_t* r = maps.ridges.ptr<uint8_t>(v);
    for (int u = 0; u < src.cols; ++u) {
      if (!r[u]) continue;
      const int l = labels.at<int>(v, u);
      if (l <= 0 || l >= static_cast<int>(where.size()) || where[l].x < 0) continue;
      const cv::Point w = where[l];
      TsdPoint p;
      p.u = u;
      p.v = v;
      p.width_px = std::hypot(double(u - w.x), double(v - w.y));  // Eq. 5.2
      p.height_mm = 1e3 * (double(maps.height.at<float>(v, u)) -
                           double(maps.height.at<float>(w.y, w.x)));  // Eq. 5.3, h = -depth
      out.push_back(p);
    }
  }
  return out;
}

Eigen::VectorXd TsdCounts(const std::vector<TsdPoint>& points, const TsdOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(why);
  const int n = options.bins;
  Eigen::VectorXd h = Eigen::VectorXd::Zero(n * n);
  const double step = (options.range_max - options.range_min) / n;
  auto bin = [&](double x) {
    const int b = static_cast<int>(std::floor((x - options.range_min) / step));
    return std::min(n - 1, std::max(0, b));
  };
  for (const TsdPoint& p : points) {
    if (!(p.width_px >= options.min_width && p.width_px <= options.max_width)) continue;
    if (!std::isfinite(p.height_mm)) continue;
    h[bin(p.width_px) * n + bin(p.height_mm)] += 1;
  }
  return h;
}

Eigen::VectorXd TsdHistogram(const SurfaceMaps& maps, const TsdOptions& options) {
  Eigen::VectorXd h = TsdCounts(TsdPoints(maps), options);
  const double norm = h.norm();
  if (norm > 0) h /= norm;
  return h;
}

}  // namespace cb::perception::recognition
