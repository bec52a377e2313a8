#include "benchmarks/stereo/disparity_metrics.h"

#include <cmath>
#include <limits>

#include "cell/error.h"

namespace cb::benchmarks::stereo {

DisparityErrors CompareDisparity(const cv::Mat& est, const cv::Mat& truth, const cv::Mat& mask) {
  if (est.type() != CV_32F || truth.type() != CV_32F) {
    throw Error("disparity metrics: estimate and truth must be CV_32F");
  }
  if (est.size() != truth.size() || (!mask.empty() && mask.size() != est.size())) {
    throw Error("disparity metrics: estimate " + std::to_string(est.cols) + "x" +
                std::to_string(est.rows) + " and truth " + std::to_string(truth.cols) + "x" +
                std::to_string(truth.rows) + " differ in size");
  }
  DisparityErrors e;
  long bad1 = 0, bad2 = 0;
  double abs_sum = 0;
  for (int y = 0; y < est.rows; ++y) {
    for (int x = 0; x < est.cols; ++x) {
      if (!mask.empty() && !mask.at<uchar>(y, x)) continue;
      const float t = truth.at<float>(y, x);
      if (!std::isfinite(t)) continue;
      ++e.known;
      const float d = est.at<float>(y, x);
      if (!std::isfinite(d)) continue;
      ++e.answered;
      const double err = std::abs(static_cast<double>(d) - t);
      abs_sum += err;
      bad1 += err > 1.0;
      bad2 += err > 2.0;
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double k = static_cast<double>(e.known), a = static_cast<double>(e.answered);
  const long missing = e.known - e.answered;
  e.coverage = e.known ? a / k : nan;
  e.bad1_all = e.known ? (bad1 + missing) / k : nan;
  e.bad2_all = e.known ? (bad2 + missing) / k : nan;
  e.bad1_answered = e.answered ? bad1 / a : nan;
  e.bad2_answered = e.answered ? bad2 / a : nan;
  e.mae_answered = e.answered ? abs_sum / a : nan;
  return e;
}

}  // namespace cb::benchmarks::stereo
