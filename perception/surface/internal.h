#pragma once
// Helpers shared by the surface stages' sources (not part of the public API).

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace cb::perception::internal {

/// A zero-filled map (plain memset: faster than cv::Mat::zeros' scalar fill).
inline cv::Mat Zeros(cv::Size size, int type) {
  cv::Mat m(size, type);
  if (m.isContinuous())
    std::memset(m.data, 0, m.total() * m.elemSize());
  else
    m.setTo(0);
  return m;
}

/// Bounding box of the non-zero pixels of a CV_8U map (empty rect if none).
inline cv::Rect ValidBox(const cv::Mat& valid) { return cv::boundingRect(valid); }

/// Metric first and second derivatives of h = -Z at one pixel (stage 3).
struct MetricPoint {
  double hx, hy, hxx, hxy, hyy;  ///< w.r.t. camera x, y [-], [1/m]
  double xu, xv, yu, yv;         ///< Jacobian d(x, y) / d(u, v) [m/px]
  bool ok;                       ///< false when the surface is seen edge-on or z <= 0
};

/// Chain rule from pixel derivatives of Z at pixel (u, v) to metric derivatives of h = -Z, with
/// x = a Z, y = b Z, a = (u - cx) / fx, b = (v - cy) / fy (ifx = 1 / fx, ify = 1 / fy).
inline MetricPoint ToMetric(double z, double zu, double zv, double zuu, double zvv, double zuv,
                            double a, double b, double ifx, double ify) {
  MetricPoint m{};
  const double xu = z * ifx + a * zu, xv = a * zv, yu = b * zu, yv = z * ify + b * zv;
  const double xuu = 2 * zu * ifx + a * zuu, xuv = zv * ifx + a * zuv, xvv = a * zvv;
  const double yuu = b * zuu, yuv = zu * ify + b * zuv, yvv = 2 * zv * ify + b * zvv;
  const double det = xu * yv - xv * yu;
  // A surface seen edge-on (|slope| > ~1000) has no usable height-field derivatives.
  m.ok = z > 0 && det > 1e-6 * z * z * ifx * ify;
  if (!m.ok) return m;
  // h = -Z: [h_u h_v] = [h_x h_y] J  ->  [h_x h_y] = [h_u h_v] J^-1.
  const double hu = -zu, hv = -zv;
  const double i11 = yv / det, i12 = -xv / det, i21 = -yu / det, i22 = xu / det;  // J^-1
  m.hx = hu * i11 + hv * i21;
  m.hy = hu * i12 + hv * i22;
  // Second order: M = J^T H J with M_ab = h_ab - h_x x_ab - h_y y_ab, so H = J^-T M J^-1.
  const double m11 = -zuu - m.hx * xuu - m.hy * yuu;
  const double m12 = -zuv - m.hx * xuv - m.hy * yuv;
  const double m22 = -zvv - m.hx * xvv - m.hy * yvv;
  const double t11 = m11 * i11 + m12 * i21, t12 = m11 * i12 + m12 * i22;
  const double t21 = m12 * i11 + m22 * i21, t22 = m12 * i12 + m22 * i22;
  m.hxx = i11 * t11 + i21 * t21;
  m.hxy = i11 * t12 + i21 * t22;
  m.hyy = i12 * t12 + i22 * t22;
  m.xu = xu, m.xv = xv, m.yu = yu, m.yv = yv;
  return m;
}

/// Mean, Gaussian and principal curvatures (Eq. 3.2-3.4), convex towards the camera positive,
/// i.e. the thesis's formulas applied to f = -h. A slightly negative discriminant is taken as 0.
struct Curvatures {
  double mean, gauss, kmax, kmin;
};
inline Curvatures CurvaturesOf(double hx, double hy, double hxx, double hxy, double hyy) {
  const double p = -hx, q = -hy, r = -hxx, s = -hxy, t = -hyy;
  const double w2 = 1 + p * p + q * q, w = std::sqrt(w2);
  Curvatures c;
  c.mean = ((1 + q * q) * r + (1 + p * p) * t - 2 * p * q * s) / (2 * w2 * w);  // Eq. 3.2
  c.gauss = (r * t - s * s) / (w2 * w2);                                        // Eq. 3.3
  const double root = std::sqrt(std::max(0.0, c.mean * c.mean - c.gauss));      // Eq. 3.4
  c.kmax = c.mean + root;
  c.kmin = c.mean - root;
  return c;
}

/// Sampled 1D correlation kernels (CV_32F, `size` x 1, size odd) of a Gaussian of `sigma` [px]:
/// smoothing g0 (sum 1), first derivative g1 (a unit ramp gives 1), second derivative g2 (a
/// parabola x^2 gives 2). The normalisation makes low-order polynomials exact despite truncation.
void GaussianKernels(double sigma, int size, cv::Mat* g0, cv::Mat* g1, cv::Mat* g2);

/// Pads a CV_32F map by `pad` pixels on each side with the odd (point) reflection
/// f(-k) = 2 f(0) - f(k) about the border pixels, so that planes continue exactly and the fits
/// near the image border see no artificial kink (replicate padding would flatten the surface).
cv::Mat PadOddReflect(const cv::Mat& image, int pad);

/// Thins a CV_8U binary map (non-zero = set) to one-pixel-wide 8-connected lines: Zhang-Suen
/// thinning, then removal of staircase elbows (a pixel whose two set 4-neighbours touch
/// diagonally and whose removal keeps its neighbours 8-connected). Deterministic (raster order).
cv::Mat ThinLines(const cv::Mat& binary);

}  // namespace cb::perception::internal
