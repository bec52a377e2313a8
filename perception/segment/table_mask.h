#pragma once
// The cloth mask from depth alone (docs/sensors.md, "Cloth mask from depth"): a real cell has no
// simulator mask. The table is the largest plane (RANSAC, Fischler and Bolles 1981, refined by
// least squares on its inliers); the cloth is what stands higher above it than the sensor's
// noise explains, cleaned by a morphological open and close, its largest components kept.

#include <cstdint>
#include <string>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "cell/camera_model.h"
#include "cell/depth_noise.h"

namespace cb::perception {

/// A plane in the camera frame: height(p) = normal . p + offset [m], positive on the camera's
/// side (unit normal pointing towards the camera).
/// With `bend`: minus a quadratic in the normalised image coordinates (x / z, y / z), the
/// low-frequency bend a Kinect-class sensor leaves on a plane (its depth distortion grows
/// towards the image border; Herrera, Kannala and Heikkila 2012 model it per pixel).
struct TablePlane {
  Eigen::Vector3d normal = Eigen::Vector3d(0, 0, -1);
  double offset = 0;
  /// c0 + c1 a + c2 b + c3 a^2 + c4 a b + c5 b^2 [m] at a = x / z, b = y / z; zero = a plane.
  Eigen::Matrix<double, 6, 1> bend = Eigen::Matrix<double, 6, 1>::Zero();
  double Height(const Eigen::Vector3d& p) const {
    const double a = p.x() / p.z(), b = p.y() / p.z();
    return normal.dot(p) + offset -
           (bend[0] + bend[1] * a + bend[2] * b + bend[3] * a * a + bend[4] * a * b + bend[5] * b * b);
  }
};

/// Options of SegmentClothFromDepth.
struct TableMaskOptions {
  /// A point is on the table while |height| <= inlier_sigmas x sigma(z) + inlier_margin, sigma
  /// = DepthNoise::TotalSigma (3 sigma keeps 99.7 % of a Gaussian sensor's table points).
  double inlier_sigmas = 3.0;
  double inlier_margin = 0.001;  ///< [m] the floor for a noise-free sensor
  /// [px] the height above the table is the median over a (2 r + 1)^2 window of the pixels with
  /// depth (edges stay where they are; 0 = per pixel). The median of n Gaussian samples has a
  /// spread of 1.2533 sigma / sqrt(n) (asymptotic efficiency 2 / pi): 0.14 sigma for r = 4.
  int median_radius = 4;
  /// The cloth: median height > cloth_sigmas x 1.2533 sigma(z) / (2 r + 1) + cloth_margin
  /// (4 sigma: 3 in 100 000 table pixels pass by chance before the open removes specks).
  double cloth_sigmas = 4.0;
  /// [m] above the table: thinner than a garment lying on it, above the low-frequency bend a
  /// Kinect-class sensor leaves on a plane (the CTU maps' table, docs/sensors.md).
  double cloth_margin = 0.003;
  /// Fit the quadratic bend of TablePlane after the plane (off: a plane only).
  bool fit_bend = true;
  int ransac_iterations = 300;   ///< 3-point hypotheses (deterministic from `seed`)
  std::uint64_t seed = 1;
  int sample_stride = 4;         ///< [px] the RANSAC scores every stride-th pixel in u and v
  /// The largest plane must hold at least this fraction of the pixels with depth, else there
  /// is no table (a map of clutter or noise).
  double min_plane_fraction = 0.2;
  int open_radius = 2;           ///< [px] removes specks (noise outliers, lateral-noise flecks)
  int close_radius = 3;          ///< [px] closes dropouts and gaps inside the cloth
  /// Components smaller than this fraction of the largest are dropped; at most max_components kept.
  double min_component_fraction = 0.1;
  int max_components = 3;
  bool IsValid(std::string* why) const;
};

/// The mask and the plane it was measured against.
struct TableMask {
  cv::Mat mask;       ///< CV_8U 255 on the cloth; all 0 when !ok
  TablePlane plane;
  bool ok = false;    ///< false: no usable depth or no table plane (see `reason`)
  std::string reason; ///< why not ok ("" when ok)
  int table_inliers = 0, depth_pixels = 0;
  double table_rms = 0;  ///< [m] RMS height of the table inliers
};

/// Segments the cloth in `depth` (CV_32F metres, NaN = no data) seen through `camera` with the
/// sensor's noise `noise`. Throws cb::Error for a depth that is not CV_32F of the camera's size
/// or invalid options; a map without depth or without a dominant plane gives !ok, an empty mask.
TableMask SegmentClothFromDepth(const cv::Mat& depth, const CameraModel& camera,
                                const DepthNoise& noise, const TableMaskOptions& options = {});

}  // namespace cb::perception
