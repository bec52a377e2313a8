#pragma once
// The simulated CloPeMa stereo head as a depth sensor (thesis 2.1.2, 2.1.4, 2.1.5): the pair is
// rendered by StereoRenderer (sim/render/stereo_renderer.h), matched by the C3D-style matcher
// (perception/stereo/matcher.h, Eq. 2.1) and triangulated (perception/stereo/calibration.h)
// into z-depth in the LEFT camera. docs/sensors.md and docs/stereo.md "Rendered stereo pairs".

#include <cstdint>
#include <functional>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cell/cell.h"
#include "perception/stereo/calibration.h"
#include "perception/stereo/matcher.h"
#include "sim/render/stereo_renderer.h"

namespace cb::sim {

/// Options of the simulated head.
struct StereoHeadOptions {
  /// The head; world_T_head is replaced by the cell's camera pose. Default: the CloPeMa head
  /// (StereoHeadGeometry::ClopemaHead) scaled to 640 px wide (640 x 424, f = 779 px), so that
  /// tests and benchmarks stay fast.
  StereoHeadGeometry geometry = StereoHeadGeometry::ClopemaHead().Scaled(640);
  StereoRendererOptions render;
  /// Set the texture's scale from the pixel footprint: render.texture.scale = 3 px at the
  /// middle of the depth range (z / focal), weave_period = 2 x scale, so that the finest octave
  /// spans 3 px whatever the resolution (finer texture aliases; coarser leaves the matcher's
  /// 13 px window little to correlate). Off: render.texture is used as given.
  bool auto_texture_scale = true;
  /// [m] depth range the matcher searches (z in the left camera); sets the disparity range.
  /// 0.6-1.4 m: the table 1 m below the head and everything up to 40 cm above it.
  double min_depth = 0.6, max_depth = 1.4;
  /// The matcher's options; its ranges (min_dx, max_dx, max_dy) are set from the geometry and
  /// the depth range (SetSearchRange), the rest are used as given (docs/stereo.md defaults).
  perception::stereo::StereoOptions matcher;
  /// A pair whose matched fraction falls below this gives an empty, flagged frame
  /// (Frame::fault) rather than a handful of depths.
  double min_valid_fraction = 0.01;
  /// [grey levels] standard deviation of zero-mean Gaussian noise added to every channel of both
  /// images before matching (a camera's read and photon noise, independent per pixel); 0 = the
  /// noise-free rendering (the default). The k-th capture draws from stream (seed, k).
  double image_noise = 0.0;
  std::uint64_t seed = 0;

  /// True when the geometry, render and matcher options are valid and 0 < min_depth <
  /// max_depth (finite), min_valid_fraction is in [0, 1] and image_noise in [0, 64].
  bool IsValid(std::string* why) const;
};

/// The calibration of a simulated head (exact: what a perfect calibration would find).
perception::stereo::StereoCalibration HeadCalibration(const StereoHeadGeometry& geometry);

/// Sets options->min_dx, max_dx and max_dy to cover every left pixel's match for depths in
/// [min_depth, max_depth] (a 17 x 17 grid of pixels projected at both depths, +-2 px slack on
/// dx, +1 px on dy).
void SetSearchRange(const StereoHeadGeometry& geometry, double min_depth, double max_depth,
                    perception::stereo::StereoOptions* options);

/// Depth from one matched pair.
struct StereoDepth {
  cv::Mat depth;                           ///< CV_32F z in the left camera [m], NaN = no data
  perception::stereo::StereoResult match;  ///< the matcher's output (disparities, reasons)
  double valid_fraction = 0.0;             ///< pixels with depth / all pixels
  std::string fault;                       ///< empty, or why the depth is empty (all NaN)
};

/// Matches `left` against `right` (8-bit BGR or grey), triangulates with `calibration`, and
/// keeps depths within [min_depth / 2, 2 max_depth]. A pair matched on fewer than
/// `min_valid_fraction` of its pixels (a texture-less scene) gives an all-NaN depth and a fault
/// naming the fraction and the main reasons. Throws cb::Error when the images are empty, differ
/// in size or type, or do not have the calibration's size.
StereoDepth DepthFromStereoPair(const cv::Mat& left, const cv::Mat& right,
                                const perception::stereo::StereoCalibration& calibration,
                                const perception::stereo::StereoOptions& matcher, double min_depth,
                                double max_depth, double min_valid_fraction);

/// Adds N(0, sigma) grey levels to every channel of the 8-bit image `bgr` (rounded, saturated).
/// Deterministic: the value of channel c of pixel i comes from a counter-based stream of
/// (seed, capture, camera, i, c) (SplitMix64 of Steele, Lea and Flood 2014; Box-Muller), so
/// the result does not depend on threads or order. Throws cb::Error for a non-8-bit image.
void AddImageNoise(cv::Mat* bgr, double sigma, std::uint64_t seed, std::uint64_t capture,
                   int camera);

/// What the head sees at a capture: the meshes, the simulated time and, when set, where the
/// head is (otherwise it stays where it was).
struct StereoScene {
  std::vector<TriangleMesh> meshes;
  double time = 0.0;
  std::optional<Eigen::Isometry3d> world_T_head;
};

/// The head as a DepthSensor. Frames: depth = triangulated z in the left camera (NaN = no
/// data), mask = the left camera's simulator mask (as XtionSensor keeps it), rgb = the left
/// image, camera = the left camera (with the head's distortion), noise = none (no model yet).
/// A texture-less pair gives an all-NaN frame with Frame::fault set, never an exception.
class StereoHeadSensor : public DepthSensor {
 public:
  using SceneFn = std::function<StereoScene()>;
  /// The OSMesa contexts are made at the first capture. Throws cb::Error for invalid options.
  StereoHeadSensor(const StereoHeadOptions& options, const Eigen::Isometry3d& world_T_head,
                   SceneFn scene);
  CameraModel Camera() const override;
  /// The pair (noise included) and the match of the last capture (empty before the first).
  const StereoPair& last_pair() const { return last_pair_; }
  const StereoDepth& last_depth() const { return last_depth_; }
  const StereoHeadOptions& options() const { return options_; }

 protected:
  Frame DoCapture() override;

 private:
  StereoHeadOptions options_;
  SceneFn scene_;
  perception::stereo::StereoOptions matcher_;  // with the ranges set
  std::unique_ptr<StereoRenderer> renderer_;
  std::uint64_t capture_ = 0;
  StereoPair last_pair_;
  StereoDepth last_depth_;
};

}  // namespace cb::sim
