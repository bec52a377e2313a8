#pragma once
// Disparity error figures against ground truth (Middlebury's bad-pixel rate and mean absolute
// error; Scharstein and Szeliski 2002, Sec. 5.1), with the methods' coverage kept apart.

#include <opencv2/core.hpp>

#include <string>

namespace cb::benchmarks::stereo {

/// Figures of one disparity map against ground truth. "Known" pixels have finite ground truth;
/// "answered" ones also have a finite estimate.
struct DisparityErrors {
  long known = 0;      ///< pixels with ground truth
  long answered = 0;   ///< of which the method gave a disparity
  double coverage = 0; ///< answered / known
  /// Over all known pixels, a missing answer counts as bad: (wrong + missing) / known.
  double bad1_all = 0, bad2_all = 0;
  /// Over the answered pixels only: wrong / answered.
  double bad1_answered = 0, bad2_answered = 0;
  /// Mean |estimate - truth| [px] over the answered pixels (NaN when none).
  double mae_answered = 0;
};

/// Compares `estimate` (CV_32F, NaN = no answer) with `truth` (CV_32F, NaN/inf = unknown) of
/// the same size; a pixel is bad at threshold t when |estimate - truth| > t. Pixels where
/// `mask` (CV_8U, optional) is 0 are left out. Throws cb::Error on mismatched sizes or types.
DisparityErrors CompareDisparity(const cv::Mat& estimate, const cv::Mat& truth,
                                 const cv::Mat& mask = cv::Mat());

}  // namespace cb::benchmarks::stereo
