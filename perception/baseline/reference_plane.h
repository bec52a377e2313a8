#pragma once
// The cloth's reference depth surface d_c of thesis Eq. 3.1, shared by the clustering baseline and
// the flatness measures.

#include <opencv2/core.hpp>

namespace cb::perception {

/// Depth as an affine function of the pixel: z(u, v) = a + b u + c v [m]. The thesis (Eq. 3.1)
/// uses one constant, the cloth's mean depth; the affine fit equals it for a cloth parallel to
/// the image plane and keeps a tilted camera (unknown pose, e.g. the CTU data) from turning the
/// whole cloth into a "deviation".
struct ReferencePlane {
  double a = 0, b = 0, c = 0;
  bool valid = false;  ///< false when there were fewer than 3 usable pixels
  /// Reference depth [m] at pixel (u, v).
  double At(double u, double v) const { return a + b * u + c * v; }
};

/// Fits the reference plane to the depth over `support` (CV_8U, non-zero = use; depth finite
/// there) by least squares, then refits once without the pixels whose residual exceeds
/// max(3 x median |residual|, 1 mm), so that tall wrinkles do not pull the plane up. Uses every
/// (stride^2)-th usable pixel in scan order (speed; the plane has three unknowns).
ReferencePlane FitReferencePlane(const cv::Mat& depth, const cv::Mat& support, int stride = 2);

}  // namespace cb::perception
