#pragma once
// Calibration of a stereo head and triangulation of matched pixels into metric depth in the
// left camera (thesis 2.1.4: OpenCV calibration of each camera and of the pair; docs/stereo.md).

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <array>
#include <string>

#include "perception/stereo/matcher.h"

namespace cb::perception::stereo {

/// Intrinsics of both cameras and the pose of the right camera, in OpenCV's stereoCalibrate
/// convention: a point X_l in the left camera frame is X_r = R X_l + T in the right one
/// (T in metres; for a side-by-side pair with baseline B, T = (-B, 0, 0)). Pixel centres at
/// integer coordinates.
struct StereoCalibration {
  int width = 0, height = 0;  ///< image size [px] both cameras were calibrated at
  Eigen::Matrix3d K_left = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d K_right = Eigen::Matrix3d::Identity();
  /// Distortion (k1, k2, p1, p2, k3) as in OpenCV; zero for undistorted or rectified images.
  std::array<double, 5> dist_left{0, 0, 0, 0, 0};
  std::array<double, 5> dist_right{0, 0, 0, 0, 0};
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d T = Eigen::Vector3d::Zero();  ///< [m]

  /// A rectified pair: both cameras with focal length f [px] and principal row cy, the left
  /// principal point at cx, the right one at cx + doffs (Middlebury's doffs), baseline [m].
  /// For it, Z = f B / (d + doffs).
  static StereoCalibration Rectified(int width, int height, double f, double cx, double cy,
                                     double baseline, double doffs);

  /// True when the sizes are positive, the intrinsics are finite with positive focal lengths,
  /// R is a rotation and the baseline is not zero; otherwise says what is wrong in `why`.
  bool IsValid(std::string* why) const;
};

/// Depth of a rectified pair: Z = f B / (d + doffs) [m] per pixel of `dx` (CV_32F), NaN where
/// dx is NaN or d + doffs <= 0.
cv::Mat DepthFromDisparity(const cv::Mat& dx, double f, double baseline, double doffs);

/// Triangulates every valid pixel of `match` (left pixel p, right pixel p - (dx, dy)) with the
/// midpoint of the two rays' common perpendicular, after undistorting both pixels. Returns the
/// z-depth in the left camera [m] (CV_32F, NaN where invalid or behind a camera) and, when
/// `points` is given, the 3-D points (CV_32FC3, left camera frame, NaN where invalid).
/// Throws cb::Error when the calibration is invalid or its image size differs from the match's.
cv::Mat Triangulate(const StereoResult& match, const StereoCalibration& calibration,
                    cv::Mat* points = nullptr);

}  // namespace cb::perception::stereo
