#pragma once
// The per-pixel maps of the geometry-based parse's low and mid levels (thesis 3.5, App. A).
//
// The depth map is treated as a height field over the image grid: h(u, v) = -z(u, v) (up towards
// the camera), with x and y in metres (pixel pitch = z_ref / f at the frame's median cloth depth),
// so derivatives, curvatures and thresholds are metric. All maps are CV_32F of the image size
// unless noted; pixels outside `valid` hold 0 and must not be read.

#include <opencv2/core.hpp>

namespace cb::perception {

struct SurfaceMaps {
  cv::Mat valid;   ///< CV_8U 255 where the surface is defined (mask and depth, holes handled)
  double pixel_pitch = 0;  ///< [m] per pixel in x and y at the reference depth
  cv::Mat height;  ///< [m] smoothed (B-spline fitted) height h = -z
  cv::Mat fx, fy, fxx, fyy, fxy;  ///< derivatives of h w.r.t. metric x, y
  cv::Mat mean_curvature, gaussian_curvature;  ///< [1/m], [1/m^2] (Eq. 3.2, 3.3)
  cv::Mat k_max, k_min;     ///< [1/m] principal curvatures (Eq. 3.4)
  cv::Mat k_max_direction;  ///< [rad] direction of maximal curvature in the image (Eq. 3.5)
  cv::Mat shape_index;      ///< [-1, 1] (Eq. 3.6)
  cv::Mat shape_type;       ///< CV_8U ShapeType after the majority rank filter
  cv::Mat ridges;           ///< CV_8U 255 on one-pixel-wide ridge lines (after Alg. 2)
  cv::Mat contours;         ///< CV_8U 255 on one-pixel-wide wrinkle contours
};

/// The nine shape-index types (Koenderink & van Doorn), in order of increasing shape index.
enum class ShapeType : uint8_t {
  kCup = 0, kTrough, kRut, kSaddleRut, kSaddle, kSaddleRidge, kRidge, kDome, kCap,
  kNone = 255,  ///< outside the valid region or planar (|k| below the planarity threshold)
};

}  // namespace cb::perception
