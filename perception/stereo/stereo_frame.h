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

/// The search ranges a pair needs for scene depths in [z_min, z_max] [m]: every left pixel of a
/// 9 x 9 grid is back-projected at both depths and projected into the right camera (distortion
/// removed: the ranges are for undistorted images). dx rounded outwards, |dy| up.
struct DisparityRange {
  int min_dx = 0, max_dx = 0, max_dy = 0;
};
DisparityRange DisparityRangeFor(const StereoCalibration& calibration, double z_min, double z_max);

struct StereoFrameOptions {
  StereoOptions matcher;  ///< its ranges are replaced by DisparityRangeFor(z_min, z_max)
  double z_min = 0.5;     ///< [m] nearest scene depth searched
  double z_max = 2.0;     ///< [m] farthest
  /// [px] assumed standard deviation of a sub-pixel disparity: with f B it gives the frame's
  /// DepthNoise (sigma_Z = Z^2 sigma_d / (f B), Khoshelham and Elberink 2012, Eq. 7). A model
  /// value, to be checked against rendered pairs (docs/stereo.md).
  double disparity_sigma = 0.25;
  /// Fewer valid pixels than this fraction: the frame is flagged (StereoFrame::problem).
  double min_coverage = 0.01;
  bool IsValid(std::string* why) const;
};

struct StereoFrame {
  Frame frame;          ///< depth [m] in the left camera (NaN = no match), rgb = left image
  StereoResult match;   ///< on the undistorted pair
  std::string problem;  ///< empty, or why the frame has (almost) no depth
};

/// Undistorts, matches and triangulates. `world_T_left` is the left camera's pose; the frame's
/// camera is the left one without distortion. The mask is left empty (a real cell has none:
/// perception/segment finds the cloth from depth). Throws cb::Error when the images are empty,
/// of different sizes, or not of the calibration's size, or the options are invalid; a pair
/// without texture gives an empty frame with `problem` set, not an error.
StereoFrame DepthFrameFromPair(const cv::Mat& left, const cv::Mat& right,
                               const StereoCalibration& calibration,
                               const Eigen::Isometry3d& world_T_left,
                               const StereoFrameOptions& options = {}, double timestamp = 0.0);

}  // namespace cb::perception::stereo
