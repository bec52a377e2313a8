// Stage 4: mean, Gaussian and principal curvatures, direction of maximal curvature (Eq. 3.2-3.5).
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "cell/error.h"
#include "perception/surface/internal.h"
#include "perception/surface/surface.h"

namespace cb::perception {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Folds an image angle of an undirected line into (-pi/2, pi/2].
double FoldAngle(double a) {
  while (a > kPi / 2) a -= kPi;
  while (a <= -kPi / 2) a += kPi;
  return a;
}

}  // namespace

bool CurvatureOptions::IsValid(std::string* why) const {
  if (direction != DirectionMethod::kPrincipal && direction != DirectionMethod::kKmaxGradient) {
    if (why) *why = "CurvatureOptions: unknown direction method";
    return false;
  }
  return true;
}

void ComputeCurvatures(const CurvatureOptions& options, const CameraModel& camera,
                       SurfaceMaps* maps) {
  std::string why;
  if (!options.IsValid(&why)) throw Error("ComputeCurvatures: " + why);
  const cv::Size size = maps->valid.size();
  if (maps->fx.size() != size || maps->jacobian.size() != size)
    throw Error("ComputeCurvatures: run ToMetricDerivatives first (derivative maps missing)");
  (void)camera;  // the metric stage has already folded the camera into the jacobian
  maps->mean_curvature = internal::Zeros(size, CV_32F);
  maps->gaussian_curvature = internal::Zeros(size, CV_32F);
  maps->k_max = internal::Zeros(size, CV_32F);
  maps->k_min = internal::Zeros(size, CV_32F);
  maps->k_max_direction = internal::Zeros(size, CV_32F);
  const cv::Rect box = internal::ValidBox(maps->valid);
  for (int v = box.y; v < box.y + box.height; ++v) {
    const uint8_t* ok = maps->valid.ptr<uint8_t>(v);
    for (int u = box.x; u < box.x + box.width; ++u) {
      if (!ok[u]) continue;
      // Convex-towards-the-camera positive (surface_maps.h): Eq. 3.2-3.4 on f = -h.
      const double p = -maps->fx.at<float>(v, u), q = -maps->fy.at<float>(v, u);
      const double r = -maps->fxx.at<float>(v, u), s = -maps->fxy.at<float>(v, u);
      const double t = -maps->fyy.at<float>(v, u);
      const internal::Curvatures c = internal::CurvaturesOf(-p, -q, -r, -s, -t);
      const double w = std::sqrt(1 + p * p + q * q), kmax = c.kmax;
      maps->mean_curvature.at<float>(v, u) = static_cast<float>(c.mean);
      maps->gaussian_curvature.at<float>(v, u) = static_cast<float>(c.gauss);
      maps->k_max.at<float>(v, u) = static_cast<float>(c.kmax);
      maps->k_min.at<float>(v, u) = static_cast<float>(c.kmin);
      if (options.direction != DirectionMethod::kPrincipal) continue;
      // Principal direction of k_max in the metric (x, y) parameter plane: (II - k I) w = 0 with
      // I = [[1+p^2, pq], [pq, 1+q^2]], II = [[r, s], [s, t]] / w. Use the better-conditioned row.
      const double a11 = r / w - kmax * (1 + p * p), a12 = s / w - kmax * p * q;
      const double a22 = t / w - kmax * (1 + q * q);
      double dx = -a12, dy = a11;
      if (a22 * a22 + a12 * a12 > a11 * a11 + a12 * a12) {
        dx = a22;
        dy = -a12;
      }
      if (dx * dx + dy * dy < 1e-30) continue;  // umbilic: every direction is principal
      // Metric direction -> image direction: (du, dv) = J^-1 (dx, dy).
      const cv::Vec4f j = maps->jacobian.at<cv::Vec4f>(v, u);
      const double det = static_cast<double>(j[0]) * j[3] - static_cast<double>(j[1]) * j[2];
      const double du = (j[3] * dx - j[1] * dy) / det, dv = (-j[2] * dx + j[0] * dy) / det;
      maps->k_max_direction.at<float>(v, u) = static_cast<float>(FoldAngle(std::atan2(dv, du)));
    }
  }
  if (options.direction == DirectionMethod::kKmaxGradient) {
    // Eq. 3.5: theta = atan(grad_y k_max / grad_x k_max), gradients by Gaussian derivative
    // (sigma 0.8, 7 x 7, thesis 3.5 footnote).
    const PixelDerivatives g = GaussianDerivatives(maps->k_max, GaussianDerivativeOptions{});
    for (int v = box.y; v < box.y + box.height; ++v) {
      const uint8_t* ok = maps->valid.ptr<uint8_t>(v);
      for (int u = box.x; u < box.x + box.width; ++u) {
        if (!ok[u]) continue;
        const double gu = g.zu.at<float>(v, u), gv = g.zv.at<float>(v, u);
        maps->k_max_direction.at<float>(v, u) =
            (gu == 0 && gv == 0) ? 0.0f : static_cast<float>(FoldAngle(std::atan2(gv, gu)));
      }
    }
  }
}

}  // namespace cb::perception
