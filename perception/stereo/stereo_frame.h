#pragma once
// From a calibrated, unrectified image pair to a depth Frame in the left camera (thesis 2.1.4-
// 2.1.5: the CloPeMa head's pipeline). Both images are undistorted first, so the frame obeys the
// cell convention of undistorted pinhole images (cell/camera_model.h); the matcher then runs on
// the unrectified pair with a vertical search, and matches are triangulated (calibration.h).
// One code path for the hardware head and for any pair read from files (docs/stereo.md).
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <string>

#include "cell/frame.h"
#include "perception/stereo/calibration.h"
#include "perception/stereo/matcher.h"

namespace cb::perception::stereo {

/// The search ranges a pair needs for scene depths in [z_min, z_max] [m]: the left pixels of a
/// 17 x 17 grid are back-projected at both depths and projected into the right camera (pinhole:
/// the ranges are for undistorted images), then widened by 2 px either way in dx; dy is 0 when
/// every vertical offset is below 0.25 px (a rectified pair), else rounded up plus 1 px.
struct DisparityRange {
  int min_dx = 0, max_dx = 0, max_dy = 0;
};
DisparityRange DisparityRangeFor(const StereoCalibration& calibration, double z_min, double z_max);

/// The camera of the frames DepthFrameFromPair makes: the calibration's left camera without
/// distortion (the images are undistorted first), at pose `world_T_left`.
CameraModel LeftFrameCamera(const StereoCalibration& calibration,
                            const Eigen::Isometry3d& world_T_left);

struct StereoFrameOptions {
  StereoOptions matcher;  ///< its ranges are replaced by DisparityRangeFor(z_min, z_max)
  double z_min = 0.5;     ///< [m] nearest scene depth searched
  double z_max = 2.0;     ///< [m] farthest; depths outside [z_min / 2, 2 z_max] are dropped
  /// [px] assumed standard deviation of a sub-pixel disparity: with f B it gives the frame's
  /// DepthNoise (sigma_Z = Z^2 sigma_d / (f B), Khoshelham and Elberink 2012). A model value
  /// for real images: noise-free rendered pairs match better (docs/stereo.md).
  double disparity_sigma = 0.25;
  /// A pair with depth at fewer than this fraction of its pixels gives an all-NaN frame with
  /// Frame::fault saying why (no texture, no overlap), never a handful of depths.
  double min_valid_fraction = 0.01;
  bool IsValid(std::string* why) const;
};

struct StereoFrame {
  Frame frame;               ///< depth [m] in the left camera (NaN = none), rgb = left image
  StereoResult match;        ///< on the undistorted pair
  double valid_fraction = 0; ///< pixels with depth / all pixels (before a fault empties them)
};

/// Undistorts both images (when the calibration has distortion), matches them, triangulates,
/// and keeps depths within [z_min / 2, 2 z_max]. `world_T_left` is the left camera's pose; the
/// frame's camera is the left one without distortion, its mask is empty (a real cell has none:
/// perception/segment finds the cloth from depth). Throws cb::Error "stereo pair: ..." when an
/// image is empty, the two differ in size or type, or they are not of the calibration's size,
/// or the options are invalid.
StereoFrame DepthFrameFromPair(const cv::Mat& left, const cv::Mat& right,
                               const StereoCalibration& calibration,
                               const Eigen::Isometry3d& world_T_left,
                               const StereoFrameOptions& options = {}, double timestamp = 0.0);

}  // namespace cb::perception::stereo
