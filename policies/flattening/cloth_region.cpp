#include "policies/flattening/cloth_region.h"

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace cb::policies {

cv::Mat SolidClothRegion(const Frame& frame) {
  cv::Mat region;
  if (!frame.mask.empty()) {
    region = frame.mask != 0;
  } else {
    region = frame.depth == frame.depth;  // NaN != NaN: finite pixels
  }
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(region.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  cv::Mat solid = cv::Mat::zeros(region.size(), CV_8U);
  cv::drawContours(solid, contours, -1, cv::Scalar(255), cv::FILLED);
  return solid;
}

bool InsideRegion(const cv::Mat& region, const Eigen::Vector2d& p) {
  const int u = static_cast<int>(std::lround(p.x())), v = static_cast<int>(std::lround(p.y()));
  return u >= 0 && v >= 0 && u < region.cols && v < region.rows && region.at<uint8_t>(v, u) != 0;
}

double MarchToBorder(const cv::Mat& region, const Eigen::Vector2d& start,
                     const Eigen::Vector2d& dir) {
  constexpr double kStep = 0.5;  // [px]
  const double limit = std::hypot(region.cols, region.rows);
  double t = 0;
  while (t + kStep < limit && InsideRegion(region, start + (t + kStep) * dir)) t += kStep;
  return t;
}

Eigen::Vector2d NearestInside(const cv::Mat& region, const Eigen::Vector2d& p) {
  if (InsideRegion(region, p)) return p;
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector2d q = p;
  for (int v = 0; v < region.rows; ++v) {
    const uint8_t* row = region.ptr<uint8_t>(v);
    for (int u = 0; u < region.cols; ++u) {
      if (!row[u]) continue;
      const double d = (Eigen::Vector2d(u, v) - p).squaredNorm();
      if (d < best) {
        best = d;
        q = {u, v};
      }
    }
  }
  return q;
}

}  // namespace cb::policies
