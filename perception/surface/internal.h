#pragma once
// Helpers shared by the surface stages' sources (not part of the public API).

#include <opencv2/core.hpp>

namespace cb::perception::internal {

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
