#pragma once
// Stereo calibration from chessboard pairs (thesis 2.1.4: each camera and the pair calibrated
// with OpenCV), and the calibration file the cell YAML points to (docs/stereo.md
// "Calibration").

#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "perception/stereo/calibration.h"

namespace cb::perception::stereo {

struct ChessboardOptions {
  cv::Size inner_corners{9, 6};  ///< corners where four squares meet, per row and column
  double square = 0.025;         ///< [m] side of one square (sets the scale of T)
  bool IsValid(std::string* why) const;
};

/// The corners of one view of the board, as found in the left and right image.
struct CornerPair {
  std::string name;  ///< for messages (e.g. the left file)
  std::vector<cv::Point2f> left, right;
};

struct StereoCalibrationResult {
  StereoCalibration calibration;
  double rms_px = 0;           ///< RMS reprojection error over both cameras [px]
  double rms_left_px = 0;      ///< each camera alone (calibrateCamera) [px]
  double rms_right_px = 0;
  int pairs_used = 0;
  std::vector<std::string> rejected;  ///< views without a board in both images, with why
};

/// Calibrates both cameras (cv::calibrateCamera) and then the pair (cv::stereoCalibrate with
/// the intrinsics fixed) from corner pairs of a board of `options`; images `size`. Throws
/// cb::Error for fewer than 3 pairs, corner counts that do not match the board, or a failed
/// calibration.
StereoCalibrationResult CalibrateStereo(const std::vector<CornerPair>& pairs, cv::Size size,
                                        const ChessboardOptions& options);

/// Finds the board's inner corners (sub-pixel) in a grey image; empty when not found.
std::vector<cv::Point2f> FindChessboard(const cv::Mat& grey, cv::Size inner_corners);

/// Reads the left and right images (same count, same size, paired in order), finds the board
/// in each and calibrates; pairs where the board is missing in either image are skipped and
/// listed in `rejected`. Throws cb::Error naming the file for an unreadable image or a size
/// that differs from the first.
StereoCalibrationResult CalibrateStereoFromFiles(const std::vector<std::string>& left,
                                                 const std::vector<std::string>& right,
                                                 const ChessboardOptions& options);

/// Writes / reads a calibration file (YAML through cv::FileStorage; T in metres). Reading
/// checks every field and IsValid, and throws cb::Error naming the file and the problem.
void SaveStereoCalibration(const std::string& path, const StereoCalibrationResult& result);
StereoCalibration LoadStereoCalibration(const std::string& path);

}  // namespace cb::perception::stereo
