#pragma once
// The per-pixel maps of the geometry-based parse's low and mid levels (thesis 3.5, App. A).
//
// Metric convention (see docs/perception.md, "Surface stages"): the cloth is a height field over
// the camera's x-y plane, h = -Z (Z = camera z-depth [m], so h grows towards the camera), with
// x = (u - cx) Z / fx and y = (v - cy) Z / fy the camera-frame coordinates of each pixel's point.
// Derivatives of h are taken with respect to those metric x, y through the exact chain rule from
// the pixel-grid derivatives (no constant pixel pitch is assumed), so a sphere of radius R has
// curvature 1/R [1/m] wherever it is seen. All maps are CV_32F of the image size unless noted;
// pixels outside `valid` hold 0 and must not be read.
//
// Curvature sign: positive where the surface is convex towards the camera (a ridge, a cap), so
// that ridges are "positive extrema of maximal curvature" (thesis Def. 2) and the shape index is
// +1 on a cap, +0.5 on a ridge, 0 on a saddle, -0.5 on a rut, -1 on a cup (bowl).

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

namespace cb::perception {

/// Wall-clock duration of each surface stage [ms] (0 for stages that did not run). Timings are
/// reported, never used in a decision.
struct StageTimings {
  double preprocess_ms = 0;   ///< mask / NaN handling, hole filling
  double fit_ms = 0;          ///< B-spline fit (or Gaussian-derivative smoothing) incl. derivatives
  double metric_ms = 0;       ///< pixel -> metric derivative conversion
  double curvature_ms = 0;    ///< Eq. 3.2-3.5
  double shape_index_ms = 0;  ///< Eq. 3.6, types, majority filter
  double ridges_ms = 0;       ///< multi-scale ridges + non-maximum suppression (Alg. 2)
  double contours_ms = 0;     ///< convex/concave boundary or Laplacian zero crossings
  double total_ms = 0;        ///< the whole ComputeSurfaceMaps call
  /// One line, e.g. "pre 0.4 fit 6.1 metric 0.8 curv 0.9 si 2.0 ridge 3.1 cont 0.3 total 13.6 ms".
  std::string Summary() const;
};

struct SurfaceMaps {
  cv::Mat valid;  ///< CV_8U 255 where the surface is defined (mask and depth, holes handled)
  double pixel_pitch = 0;      ///< [m] per pixel at the reference (median cloth) depth: z_ref / fx
  double reference_depth = 0;  ///< [m] median camera z-depth over `valid`
  /// [m] camera z-depth after pre-processing: holes and the outside of the mask filled by a
  /// smooth interpolation of the cloth, finite everywhere (only `valid` pixels are measured)
  cv::Mat depth;
  cv::Mat height;                 ///< [m] smoothed (B-spline fitted) height h = -z
  cv::Mat fx, fy, fxx, fyy, fxy;  ///< derivatives of h w.r.t. metric x, y ([-], [1/m])
  /// CV_32FC4 (x_u, x_v, y_u, y_v) [m/px]: how the metric camera-plane coordinates of the surface
  /// move per pixel step; maps metric directions to image directions and pixel steps to metres.
  cv::Mat jacobian;
  cv::Mat mean_curvature, gaussian_curvature;  ///< [1/m], [1/m^2] (Eq. 3.2, 3.3)
  cv::Mat k_max, k_min;  ///< [1/m] principal curvatures (Eq. 3.4), k_max >= k_min
  /// [rad] direction of maximal curvature in the image: angle of the pixel-space direction
  /// (du, dv) across which the surface bends most, atan2(dv, du) in (-pi/2, pi/2] (v points down).
  /// Across a ridge it is perpendicular to the ridge line.
  cv::Mat k_max_direction;
  cv::Mat shape_index;   ///< [-1, 1] (Eq. 3.6); 0 where planar (see shape_type)
  cv::Mat shape_type;    ///< CV_8U ShapeType after the majority rank filter
  cv::Mat ridges;        ///< CV_8U 255 on one-pixel-wide ridge lines (after Alg. 2)
  cv::Mat contours;      ///< CV_8U 255 on one-pixel-wide wrinkle contours
  StageTimings timings;  ///< per-stage wall-clock times of the call that produced these maps
};

/// The nine shape-index types (Koenderink & van Doorn), in order of increasing shape index.
/// Class edges at +-0.125, +-0.375, +-0.625, +-0.875 (the thesis author's code).
enum class ShapeType : uint8_t {
  kCup = 0,
  kTrough,
  kRut,
  kSaddleRut,
  kSaddle,
  kSaddleRidge,
  kRidge,
  kDome,
  kCap,
  kNone = 255,  ///< outside the valid region or planar (|k| below the planarity threshold)
};

/// True for the convex types (saddle ridge, ridge, dome, cap; thesis 4.4.3).
inline bool IsConvex(ShapeType t) {
  return t == ShapeType::kSaddleRidge || t == ShapeType::kRidge || t == ShapeType::kDome ||
         t == ShapeType::kCap;
}
/// True for the concave types (cup, trough, rut, saddle rut, saddle; thesis 4.4.3).
inline bool IsConcave(ShapeType t) { return static_cast<uint8_t>(t) <= 4; }

}  // namespace cb::perception
