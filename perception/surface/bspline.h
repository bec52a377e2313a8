#pragma once
// Building blocks of the piecewise B-spline fit (thesis appendix A), exposed for tests and for
// anyone who wants the control nets themselves (e.g. the BSP descriptor of thesis 5.3.4).
//
// One patch spans `s` pixel intervals (s + 1 pixels) and is parameterised by t = 2 (u - u0) / s
// in [0, 2] on the cubic open knot vector [0 0 0 0 1 2 2 2 2]: five basis functions, 5 x 5 control
// points. Adjacent patches share their border row / column of pixels, so after blending their
// border control points coincide exactly (C0) and can be made C1 (Fig. A.1).
//
//   control net of a tiling (global indices; patch (I, J) owns rows 4I..4I+4, cols 4J..4J+4)
//     o---o---o---o---X---o---o---o---o      X: control points on a patch border (shared)
//     |   patch (0,0) |   patch (0,1) |

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace cb::perception {

/// Values (derivative 0), first or second derivatives w.r.t. t of the five cubic basis
/// functions on the knot vector [0 0 0 0 1 2 2 2 2] at t in [0, 2] (Cox-de Boor, Eq. A.2-A.3;
/// t = 2 belongs to the last span). `derivative` is 0, 1 or 2.
Eigen::Matrix<double, 5, 1> CubicOpenBasis(double t, int derivative);

/// The sampled basis of one patch of `patch_size` pixel intervals, with derivatives w.r.t. the
/// pixel coordinate (dt/du = 2 / patch_size), and the least-squares pseudo-inverse of the value
/// basis (Eq. A.5), computed once and shared by every full patch.
struct PatchBasis {
  int patch_size = 0;    ///< [px] intervals per patch side
  Eigen::MatrixXd b[3];  ///< (s+1) x 5: basis, d/du [1/px], d2/du2 [1/px^2]
  Eigen::MatrixXd pinv;  ///< 5 x (s+1): (B^T B)^-1 B^T
  /// Builds the basis of a patch of `patch_size` (>= 4) intervals.
  static PatchBasis Make(int patch_size);
};

/// One tiling's blended control net over an image, i.e. a C1 piecewise bicubic surface.
struct BSplineTiling {
  int patch_size = 0;   ///< [px] intervals per patch side
  int origin_u = 0;     ///< [px] image column of the net's first patch corner (may be < 0)
  int origin_v = 0;     ///< [px] image row of the net's first patch corner (may be < 0)
  int patches_u = 0;    ///< patches along u
  int patches_v = 0;    ///< patches along v
  Eigen::MatrixXd net;  ///< (4 patches_v + 1) x (4 patches_u + 1) control values [m]

  /// The surface or its derivative (du_order, dv_order each 0..2, w.r.t. pixels) at image
  /// position (u, v), evaluated with patch (pi, pj) = (column, row index) of the net, which must
  /// contain (u, v) (borders belong to both neighbours: this is how continuity is checked).
  double Evaluate(double u, double v, int du_order, int dv_order, int pi, int pj) const;
};

/// Fits one tiling to `depth` (CV_32F, finite): patch corners at origin + k * patch_size with
/// origin = offset - patch_size in u and v, covering the whole image (border replicated).
/// Per-patch least squares (Eq. A.5), then C0 blending (shared border control points
/// averaged), then, if `c1`, twist averaging (Eq. A.6-A.7) and border midpoints (Fig. A.1-c).
BSplineTiling FitBSplineTiling(const cv::Mat& depth, int patch_size, int offset, bool c1);

}  // namespace cb::perception
