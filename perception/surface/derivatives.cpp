// Stage 2 (Gaussian-derivative alternative) and stage 3 (pixel -> metric derivatives).
#include <algorithm>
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
  const int rows = image.rows, cols = image.cols;
  if (rows < 2 || cols < 2) {  // no slope to continue
    cv::Mat rep;
    cv::copyMakeBorder(image, rep, pad, pad, pad, pad, cv::BORDER_REPLICATE);
    return rep;
  }
  cv::Mat out(rows + 2 * pad, cols + 2 * pad, CV_32F);
  // Columns first (odd reflection about the first / last pixel of each row, indices mirrored
  // as in BORDER_REFLECT_101), then whole padded rows about the first / last row.
  std::vector<int> left(pad), right(pad);
  for (int i = 0; i < pad; ++i) {
    left[i] = cv::borderInterpolate(i - pad, cols, cv::BORDER_REFLECT_101);
    right[i] = cv::borderInterpolate(cols + i, cols, cv::BORDER_REFLECT_101);
  }
  for (int y = 0; y < rows; ++y) {
    const float* src = image.ptr<float>(y);
    float* row = out.ptr<float>(y + pad);
    std::copy(src, src + cols, row + pad);
    for (int i = 0; i < pad; ++i) {
      row[i] = 2 * src[0] - src[left[i]];
      row[pad + cols + i] = 2 * src[cols - 1] - src[right[i]];
    }
  }
  const int width = cols + 2 * pad;
  for (int i = 0; i < pad; ++i) {
    const float* first = out.ptr<float>(pad);
    const float* last = out.ptr<float>(pad + rows - 1);
    const float* mt =
        out.ptr<float>(pad + cv::borderInterpolate(i - pad, rows, cv::BORDER_REFLECT_101));
    const float* mb =
        out.ptr<float>(pad + cv::borderInterpolate(rows + i, rows, cv::BORDER_REFLECT_101));
    float* top = out.ptr<float>(i);
    float* bottom = out.ptr<float>(pad + rows + i);
    for (int x = 0; x < width; ++x) {
      top[x] = 2 * first[x] - mt[x];
      bottom[x] = 2 * last[x] - mb[x];
    }
  }
  return out;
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

PixelDerivatives GaussianDerivatives(const cv::Mat& depth,
                                     const GaussianDerivativeOptions& options) {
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
  maps->height = internal::Zeros(size, CV_32F);
  maps->fx = internal::Zeros(size, CV_32F);
  maps->fy = internal::Zeros(size, CV_32F);
  maps->fxx = internal::Zeros(size, CV_32F);
  maps->fyy = internal::Zeros(size, CV_32F);
  maps->fxy = internal::Zeros(size, CV_32F);
  maps->jacobian = internal::Zeros(size, CV_32FC4);
  const double ifx = 1.0 / camera.fx, ify = 1.0 / camera.fy;
  const cv::Rect box = internal::ValidBox(valid);
  for (int v = box.y; v < box.y + box.height; ++v) {
    const float *pz = d.z.ptr<float>(v), *pu = d.zu.ptr<float>(v), *pv = d.zv.ptr<float>(v);
    const float *puu = d.zuu.ptr<float>(v), *pvv = d.zvv.ptr<float>(v), *puv = d.zuv.ptr<float>(v);
    uint8_t* ok = maps->valid.ptr<uint8_t>(v);
    float *h = maps->height.ptr<float>(v), *hx = maps->fx.ptr<float>(v),
          *hy = maps->fy.ptr<float>(v);
    float *hxx = maps->fxx.ptr<float>(v), *hyy = maps->fyy.ptr<float>(v),
          *hxy = maps->fxy.ptr<float>(v);
    cv::Vec4f* jac = maps->jacobian.ptr<cv::Vec4f>(v);
    const double b = (v - camera.cy) * ify;
    for (int u = box.x; u < box.x + box.width; ++u) {
      if (!ok[u]) continue;
      const internal::MetricPoint m = internal::ToMetric(
          pz[u], pu[u], pv[u], puu[u], pvv[u], puv[u], (u - camera.cx) * ifx, b, ifx, ify);
      if (!m.ok) {
        ok[u] = 0;
        continue;
      }
      h[u] = -pz[u];
      hx[u] = static_cast<float>(m.hx);
      hy[u] = static_cast<float>(m.hy);
      hxx[u] = static_cast<float>(m.hxx);
      hyy[u] = static_cast<float>(m.hyy);
      hxy[u] = static_cast<float>(m.hxy);
      jac[u] = cv::Vec4f(static_cast<float>(m.xu), static_cast<float>(m.xv),
                         static_cast<float>(m.yu), static_cast<float>(m.yv));
    }
  }
}

}  // namespace cb::perception
