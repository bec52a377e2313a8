#pragma once
// The cloth's reference depth surface d_c of thesis Eq. 3.1, shared by the clustering baseline and
// the flatness measures.

#include <opencv2/core.hpp>

namespace cb::perception {

/// The reference plane through the cloth, as inverse depth affine in the pixel:
/// 1 / z(u, v) = a + b u + c v, which is exact for any 3D plane seen by a pinhole camera. The
/// thesis (Eq. 3.1) uses one constant, the cloth's mean depth; the plane equals it for a cloth
/// parallel to the image plane and keeps a tilted camera (unknown pose, e.g. the CTU data) from
/// turning the whole cloth into a "deviation".
struct ReferencePlane {
  double a = 0, b = 0, c = 0;  ///< [1/m], [1/(m px)], [1/(m px)]
  bool valid = false;  ///< false when there were fewer than 3 usable pixels
  /// Reference depth [m] at pixel (u, v).
  double At(double u, double v) const { return 1.0 / (a + b * u + c * v); }
  /// A constant depth z [m] (the thesis's d_c).
  static ReferencePlane Constant(double z) {
    ReferencePlane p;
    p.a = 1.0 / z;
    p.valid = z > 0;
    return p;
  }
};

/// Fits the reference plane to the depth over `support` (CV_8U, non-zero = use; depth finite
/// there) by least squares on 1 / z, then refits without the pixels whose depth residual
/// exceeds max(3 x median |residual|, 1 mm), until that inlier set is stable (at most 10
/// refits), so that tall wrinkles do not pull the plane up. Uses every (stride^2)-th usable
/// pixel in scan order (speed; the plane has three unknowns).
ReferencePlane FitReferencePlane(const cv::Mat& depth, const cv::Mat& support, int stride = 2);

}  // namespace cb::perception
