// Stage 2 (Gaussian-derivative alternative) and stage 3 (pixel -> metric derivatives).
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "cell/error.h"
#include "perception/surface/internal.h"
#include "perception/surface/surface.h"

namespace cb::perception {
namespace internal {

// Kernels for correlation (cv::sepFilter2D): g1 satisfies sum x g1(x) = 1, g2 satisfies
// sum g2 = 0 and sum x^2 g2(x) = 2.
void GaussianKernels(double sigma, int size, cv::Mat* g0, cv::Mat* g1, cv::Mat* g2) {
  const int r = size / 2;
  *g0 = cv::Mat(size, 1, CV_32F);
  *g1 = cv::Mat(size, 1, CV_32F);
  *g2 = cv::Mat(size, 1, CV_32F);
  double s0 = 0, m2 = 0;
  std::vector<double> g(size);
  for (int i = -r; i <= r; ++i) {
    g[i + r] = std::exp(-0.5 * i * i / (sigma * sigma));
    s0 += g[i + r];
    m2 += i * i * g[i + r];
  }
  const double mean_x2 = m2 / s0;
  double s1 = 0, s2 = 0;
  for (int i = -r; i <= r; ++i) {
    s1 += i * (i * g[i + r]);
    s2 += i * i * ((i * i - mean_x2) * g[i + r]);
  }
  for (int i = -r; i <= r; ++i) {
    g0->at<float>(i + r) = static_cast<float>(g[i + r] / s0);
    g1->at<float>(i + r) = static_cast<float>(i * g[i + r] / s1);
    g2->at<float>(i + r) = static_cast<float>(2.0 * (i * i - mean_x2) * g[i + r] / s2);
  }
}

cv::Mat PadOddReflect(const cv::Mat& image, int pad) {
  cv::Mat rep, ref;
  cv::copyMakeBorder(image, rep, pad, pad, pad, pad, cv::BORDER_REPLICATE);
  if (image.rows < 2 || image.cols < 2) return rep;  // no slope to continue
  cv::copyMakeBorder(image, ref, pad, pad, pad, pad, cv::BORDER_REFLECT_101);
  // 2 f(edge) - f(edge + k): inside the image both terms equal f, so f is unchanged.
  return 2 * rep - ref;
}

}  // namespace internal

bool GaussianDerivativeOptions::IsValid(std::string* why) const {
  if (!(sigma > 0 && std::isfinite(sigma)) || kernel_size < 3 || kernel_size % 2 == 0 ||
      kernel_size > 63) {
    if (why) *why = "GaussianDerivativeOptions: need sigma > 0 and an odd kernel_size in [3, 63]";
    return false;
  }
  return true;
}

PixelDerivatives GaussianDerivatives(const cv::Mat& depth, const GaussianDerivativeOptions& options) {
  if (depth.empty() || depth.type() != CV_32FC1)
    throw Error("GaussianDerivatives: depth must be a non-empty CV_32F map [m]");
  std::string why;
  if (!options.IsValid(&why)) throw Error("GaussianDerivatives: " + why);
  cv::Mat g0, g1, g2;
  internal::GaussianKernels(options.sigma, options.kernel_size, &g0, &g1, &g2);
  PixelDerivatives d;
  // Filter an odd-reflected copy and crop: planes stay exact up to the image border.
  const int r = options.kernel_size / 2;
  const cv::Mat padded = internal::PadOddReflect(depth, r);
  const cv::Rect roi(r, r, depth.cols, depth.rows);
  auto filter = [&](const cv::Mat& kx, const cv::Mat& ky) {
    cv::Mat out;
    // sepFilter2D(src, dst, depth, kernelX (along u), kernelY (along v)).
    cv::sepFilter2D(padded, out, CV_32F, kx, ky, {-1, -1}, 0, cv::BORDER_REPLICATE);
    return out(roi).clone();
  };
  d.z = filter(g0, g0);
  d.zu = filter(g1, g0);
  d.zv = filter(g0, g1);
  d.zuu = filter(g2, g0);
  d.zvv = filter(g0, g2);
  d.zuv = filter(g1, g1);
  return d;
}

void ToMetricDerivatives(const PixelDerivatives& d, const cv::Mat& valid, const CameraModel& camera,
                         SurfaceMaps* maps) {
  const cv::Size size = d.z.size();
  if (d.z.empty() || valid.size() != size || camera.width != size.width ||
      camera.height != size.height)
    throw Error("ToMetricDerivatives: derivative maps, valid map and camera sizes differ");
  maps->valid = valid.clone();
  maps->height = cv::Mat::zeros(size, CV_32F);
  maps->fx = cv::Mat::zeros(size, CV_32F);
  maps->fy = cv::Mat::zeros(size, CV_32F);
  maps->fxx = cv::Mat::zeros(size, CV_32F);
  maps->fyy = cv::Mat::zeros(size, CV_32F);
  maps->fxy = cv::Mat::zeros(size, CV_32F);
  maps->jacobian = cv::Mat::zeros(size, CV_32FC4);
  const double ifx = 1.0 / camera.fx, ify = 1.0 / camera.fy;
  for (int v = 0; v < size.height; ++v) {
    const float *pz = d.z.ptr<float>(v), *pu = d.zu.ptr<float>(v), *pv = d.zv.ptr<float>(v);
    const float *puu = d.zuu.ptr<float>(v), *pvv = d.zvv.ptr<float>(v), *puv = d.zuv.ptr<float>(v);
    uint8_t* ok = maps->valid.ptr<uint8_t>(v);
    const double b = (v - camera.cy) * ify;
    for (int u = 0; u < size.width; ++u) {
      if (!ok[u]) continue;
      const double z = pz[u], zu = pu[u], zv = pv[u], zuu = puu[u], zvv = pvv[u], zuv = puv[u];
      const double a = (u - camera.cx) * ifx;
      // x = a(u) Z, y = b(v) Z: first and second derivatives w.r.t. the pixel grid.
      const double xu = z * ifx + a * zu, xv = a * zv, yu = b * zu, yv = z * ify + b * zv;
      const double xuu = 2 * zu * ifx + a * zuu, xuv = zv * ifx + a * zuv, xvv = a * zvv;
      const double yuu = b * zuu, yuv = zu * ify + b * zuv, yvv = 2 * zv * ify + b * zvv;
      const double det = xu * yv - xv * yu;
      // A surface seen edge-on (|slope| > ~1000) has no usable height-field derivatives.
      if (!(z > 0) || !(det > 1e-6 * z * z * ifx * ify)) {
        ok[u] = 0;
        continue;
      }
      // h = -Z: [h_u h_v] = [h_x h_y] J  ->  [h_x h_y] = [h_u h_v] J^-1.
      const double hu = -zu, hv = -zv;
      const double i11 = yv / det, i12 = -xv / det, i21 = -yu / det, i22 = xu / det;  // J^-1
      const double hx = hu * i11 + hv * i21, hy = hu * i12 + hv * i22;
      // Second order: M = J^T H J with M_ab = h_ab - h_x x_ab - h_y y_ab, so H = J^-T M J^-1.
      const double m11 = -zuu - hx * xuu - hy * yuu;
      const double m12 = -zuv - hx * xuv - hy * yuv;
      const double m22 = -zvv - hx * xvv - hy * yvv;
      // T = M J^-1, H = J^-T T.
      const double t11 = m11 * i11 + m12 * i21, t12 = m11 * i12 + m12 * i22;
      const double t21 = m12 * i11 + m22 * i21, t22 = m12 * i12 + m22 * i22;
      const double hxx = i11 * t11 + i21 * t21;
      const double hxy = i11 * t12 + i21 * t22;
      const double hyy = i12 * t12 + i22 * t22;
      maps->height.at<float>(v, u) = static_cast<float>(-z);
      maps->fx.at<float>(v, u) = static_cast<float>(hx);
      maps->fy.at<float>(v, u) = static_cast<float>(hy);
      maps->fxx.at<float>(v, u) = static_cast<float>(hxx);
      maps->fyy.at<float>(v, u) = static_cast<float>(hyy);
      maps->fxy.at<float>(v, u) = static_cast<float>(hxy);
      maps->jacobian.at<cv::Vec4f>(v, u) = cv::Vec4f(static_cast<float>(xu), static_cast<float>(xv),
                                                    static_cast<float>(yu), static_cast<float>(yv));
    }
  }
}

}  // namespace cb::perception
