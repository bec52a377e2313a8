#pragma once
// A C3D-style stereo matcher (thesis 2.1.5, Eq. 2.1; Siebert and Urquhart 1995): a Gaussian
// pyramid, coarse-to-fine normalised cross-correlation with a Gaussian-weighted window, in both
// horizontal and vertical directions (the CloPeMa head matches unrectified pairs), sub-pixel
// refinement by a parabola through the correlation peak, and a left-right consistency check.
// The algorithm and its evaluation are in docs/stereo.md.
//
// Disparity convention (both components "left minus right"): the left pixel (x, y) matches the
// right pixel (x - dx, y - dy). For a rectified pair dx is the Middlebury disparity d >= 0 and
// dy = 0.

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>

namespace cb::perception::stereo {

/// Options of MatchStereo. Search ranges are at the input resolution, in pixels.
struct StereoOptions {
  /// Pyramid levels including the input (1 = no pyramid). Each level halves the image; the
  /// coarsest level searches the whole range, finer ones a band around the coarser estimate
  /// (thesis 2.1.5: "the correlation on the finer scale depends on the disparities estimated
  /// by its coarser scale"). 0 = chosen so that the coarsest level sees at most 48 px of range
  /// (its full search then costs less than the finest level's bands).
  int levels = 0;
  /// [px] sigma of the Gaussian window w(u, v) of Eq. 2.1, the same at every level (so the
  /// window covers twice the scene at each coarser level). The kernel is cut at 3 sigma.
  double window_sigma = 2.0;
  /// [px] horizontal disparity range [min_dx, max_dx] (left minus right).
  int min_dx = 0;
  int max_dx = 64;
  /// [px] vertical disparity range [-max_dy, max_dy]; 0 for a rectified pair. Unrectified pairs
  /// with small vertical offsets (a few px) need it; it is searched at every level.
  int max_dy = 0;
  /// [px] half-width of the horizontal search band around the coarser level's estimate.
  int band_x = 2;
  /// [px] half-height of the vertical band (used only when max_dy > 0).
  int band_y = 1;
  /// At the finer levels, also search bands around the smallest and the largest coarser
  /// estimate within 7x7 px (three hypotheses, about 3x the fine levels' cost): recovers thin
  /// structures and edges that the coarser levels blur away.
  bool neighbour_hypotheses = true;
  /// Smallest normalised cross-correlation accepted at the finest level (NCC is in [-1, 1]).
  double min_correlation = 0.5;
  /// [grey levels, 0-255] smallest Gaussian-weighted standard deviation of the left window:
  /// below it the window is textureless and the pixel is flagged, not matched.
  double min_texture = 1.0;
  /// [px] largest |d_left + d_right| (each component) of the left-right consistency check;
  /// negative = no check.
  double lr_tolerance = 1.0;
  /// Connected regions of valid disparity (neighbours within speckle_range px) smaller than
  /// this many pixels are flagged (isolated mismatches); 0 = no speckle filter.
  int speckle_size = 100;
  double speckle_range = 1.0;

  /// True when every option is in range; otherwise says which one in `why`.
  bool IsValid(std::string* why) const;
};

/// Why a pixel has no disparity (StereoResult::reason).
enum class Invalid : std::uint8_t {
  kNone = 0,            ///< valid
  kOutOfImage = 1,      ///< the match would lie outside the right image for every candidate
  kTextureless = 2,     ///< the left window's weighted standard deviation < min_texture
  kLowCorrelation = 3,  ///< the best NCC < min_correlation
  kInconsistent = 4,    ///< failed the left-right check (occlusions, mismatches)
  kSpeckle = 5,         ///< in a small isolated region of disparity
};
/// "valid", "out_of_image", "textureless", "low_correlation", "inconsistent", "speckle".
const char* InvalidName(Invalid reason);

/// Output of MatchStereo, all at the left image's size.
struct StereoResult {
  cv::Mat dx;      ///< CV_32F horizontal disparity [px] (left minus right), NaN where invalid
  cv::Mat dy;      ///< CV_32F vertical disparity [px], NaN where invalid
  cv::Mat valid;   ///< CV_8U 255 where dx, dy hold a match, 0 elsewhere
  cv::Mat score;   ///< CV_32F NCC at the chosen integer disparity, NaN where not computed
  cv::Mat reason;  ///< CV_8U Invalid code per pixel
  int levels = 0;  ///< pyramid levels used

  /// Fraction of pixels with a match.
  double Coverage() const;
};

/// Matches a stereo pair (8-bit grey or BGR, or CV_32F grey in 0-255). Throws cb::Error when
/// the images are empty, of different sizes or types, or the options are invalid.
/// Deterministic: rows are split across threads but each output pixel is computed alone.
StereoResult MatchStereo(const cv::Mat& left, const cv::Mat& right,
                         const StereoOptions& options = {});

/// One direction, no left-right check (what MatchStereo runs twice). Exposed for tests.
StereoResult MatchOneWay(const cv::Mat& left, const cv::Mat& right, const StereoOptions& options);

/// Reads an image for matching; throws cb::Error naming the file when it cannot be read.
cv::Mat ReadStereoImage(const std::string& path);

}  // namespace cb::perception::stereo
