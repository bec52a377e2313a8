// Stage 7: wrinkle contours, the boundary of the concave surface around convex ridges
// (thesis 3.5 Def. 2) or the zero crossings of a 16 x 16 Laplacian (thesis 4.4.3).
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "cell/error.h"
#include "perception/surface/internal.h"
#include "perception/surface/surface.h"

namespace cb::perception {

bool ContourOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = "ContourOptions: " + m;
    return false;
  };
  if (method != ContourMethod::kShapeIndexBoundary &&
      method != ContourMethod::kLaplacianZeroCrossing)
    return fail("unknown method");
  if (laplacian_window < 4 || laplacian_window > 64)
    return fail("laplacian_window must be in [4, 64] px");
  if (!(laplacian_min_step >= 0 && std::isfinite(laplacian_min_step)))
    return fail("laplacian_min_step must be finite and >= 0 [1/m]");
  return true;
}

void DetectContours(const ContourOptions& options, SurfaceMaps* maps) {
  std::string why;
  if (!options.IsValid(&why)) throw Error("DetectContours: " + why);
  const cv::Size size = maps->valid.size();
  maps->contours = internal::Zeros(size, CV_8U);
  if (size.area() == 0 || cv::countNonZero(maps->valid) == 0) return;
  cv::Mat raw = internal::Zeros(size, CV_8U);
  static constexpr int kDu[4] = {1, -1, 0, 0}, kDv[4] = {0, 0, 1, -1};

  if (options.method == ContourMethod::kShapeIndexBoundary) {
    if (maps->shape_type.size() != size) throw Error("DetectContours: run ComputeShapeIndex first");
    for (int v = 0; v < size.height; ++v) {
      for (int u = 0; u < size.width; ++u) {
        if (!maps->valid.at<uint8_t>(v, u)) continue;
        const auto t = static_cast<ShapeType>(maps->shape_type.at<uint8_t>(v, u));
        if (t == ShapeType::kNone || !IsConcave(t)) continue;
        for (int k = 0; k < 4; ++k) {
          const int x = u + kDu[k], y = v + kDv[k];
          if (x < 0 || y < 0 || x >= size.width || y >= size.height ||
              !maps->valid.at<uint8_t>(y, x))
            continue;
          if (IsConvex(static_cast<ShapeType>(maps->shape_type.at<uint8_t>(y, x)))) {
            raw.at<uint8_t>(v, u) = 255;
            break;
          }
        }
      }
    }
  } else {
    if (maps->depth.size() != size || maps->jacobian.size() != size)
      throw Error("DetectContours: run ToMetricDerivatives first (depth or jacobian missing)");
    // Laplacian of Gaussian of h = -Z over the window (+-3 sigma), converted to metric units
    // with the local pixel area |det J| [m^2/px^2].
    const double sigma = options.laplacian_window / 6.0;
    cv::Mat g0, g1, g2, lxx, lyy;
    internal::GaussianKernels(sigma, options.laplacian_window + 1, &g0, &g1, &g2);
    cv::sepFilter2D(maps->depth, lxx, CV_32F, g2, g0, {-1, -1}, 0, cv::BORDER_REPLICATE);
    cv::sepFilter2D(maps->depth, lyy, CV_32F, g0, g2, {-1, -1}, 0, cv::BORDER_REPLICATE);
    cv::Mat lap(size, CV_32F, cv::Scalar(0));
    for (int v = 0; v < size.height; ++v) {
      for (int u = 0; u < size.width; ++u) {
        if (!maps->valid.at<uint8_t>(v, u)) continue;
        const cv::Vec4f j = maps->jacobian.at<cv::Vec4f>(v, u);
        const double area =
            std::abs(static_cast<double>(j[0]) * j[3] - static_cast<double>(j[1]) * j[2]);
        if (area > 0)
          lap.at<float>(v, u) =
              static_cast<float>(-(lxx.at<float>(v, u) + lyy.at<float>(v, u)) / area);
      }
    }
    // Contour on the concave side (Laplacian of h > 0) next to the convex side (< 0).
    for (int v = 0; v < size.height; ++v) {
      for (int u = 0; u < size.width; ++u) {
        if (!maps->valid.at<uint8_t>(v, u)) continue;
        const float c = lap.at<float>(v, u);
        if (!(c > 0)) continue;
        for (int k = 0; k < 4; ++k) {
          const int x = u + kDu[k], y = v + kDv[k];
          if (x < 0 || y < 0 || x >= size.width || y >= size.height ||
              !maps->valid.at<uint8_t>(y, x))
            continue;
          const float n = lap.at<float>(y, x);
          if (n < 0 && c - n >= options.laplacian_min_step) {
            raw.at<uint8_t>(v, u) = 255;
            break;
          }
        }
      }
    }
  }
  maps->contours = internal::ThinLines(raw);
}

}  // namespace cb::perception
