#pragma once
// The surface stages of the geometry-based parse (thesis 3.5, 4.4.1-4.4.3, appendix A):
//
//   Frame --Preprocess--> depth Z (holes filled), valid
//         --FitBSplineSurface | GaussianDerivatives--> Z and its pixel derivatives Z_u ... Z_uv
//         --ToMetricDerivatives--> h = -Z and h_x ... h_xy w.r.t. metric camera x, y
//         --ComputeCurvatures--> mean, Gaussian, k_max, k_min, direction   (Eq. 3.2-3.5)
//         --ComputeShapeIndex--> shape index, nine types, majority filter  (Eq. 3.6)
//         --DetectRidges--> multi-scale k_max ridges + non-maximum suppression (Alg. 2)
//         --DetectContours--> convex/concave boundary or Laplacian zero crossings (4.4.3)
//
// Each stage is its own function with its own options (thesis defaults, cited) and its own
// test; ComputeSurfaceMaps runs them in order and can stop after any stage. Metric and sign
// conventions are those of surface_maps.h. Units: metres, 1/m, radians, pixels where stated.

#include <string>

#include "cell/frame.h"
#include "perception/surface/surface_maps.h"

namespace cb::perception {

/// The stages in order; ComputeSurfaceMaps stops after `SurfaceOptions::stop_after`.
enum class SurfaceStage {
  kPreprocess = 0,
  kFit,         ///< fit + pixel derivatives
  kMetric,      ///< metric height and derivatives
  kCurvatures,  ///< Eq. 3.2-3.5
  kShapeIndex,  ///< Eq. 3.6 + majority filter
  kRidges,      ///< Alg. 2
  kContours,    ///< wrinkle contours (the last stage)
};

// ---------------------------------------------------------------------------------------------
// Stage 1: pre-processing (mask and NaN handling).

/// Options of Preprocess.
struct PreprocessOptions {
  /// [m] depths outside [min_depth, max_depth] (and non-finite ones) count as missing data.
  double min_depth = 0.05;  ///< closer than any real sensor's near limit
  double max_depth = 10.0;  ///< far beyond any cell geometry
  /// [px] connected holes (missing depth inside the mask, not touching the mask's outside) of at
  /// most this area are filled and counted as valid; larger holes are filled for the fit only and
  /// excluded from `valid`. 0 excludes every hole. Default: a 5 x 5 px hole (sensor dropouts
  /// on a stereo head / Kinect are of this size; a larger hole hides real geometry).
  int max_hole_area = 25;
  /// Fewer valid pixels than this gives an empty result (valid all zero): a 5 x 5 neighbourhood
  /// is the least on which second derivatives mean anything (the B-spline patch has 5 x 5
  /// control points, appendix A).
  int min_valid_pixels = 25;
  /// True when the values are in range.
  bool IsValid(std::string* why) const;
};

/// Result of Preprocess: the frame's depth with every pixel finite (missing data and the
/// outside of the mask filled by a smooth push-pull interpolation of the valid depth, so that
/// fits near the mask's rim are not pulled towards the table), and where the result is defined.
struct PreprocessedDepth {
  cv::Mat depth;        ///< CV_32F [m] camera z-depth, finite everywhere (0 everywhere if empty)
  cv::Mat valid;        ///< CV_8U 255 where results are defined (mask, depth, small filled holes)
  int valid_count = 0;  ///< number of valid pixels
  double reference_depth = 0;  ///< [m] median depth over `valid` (0 if empty)
  CameraModel camera;          ///< the frame's camera
  /// True when there is nothing to analyse (fewer than min_valid_pixels valid pixels).
  bool empty() const { return valid_count == 0; }
};

/// Checks the frame (types, sizes; throws cb::Error naming the problem if the frame is
/// malformed) and prepares its depth. An empty mask means "every pixel with depth". A frame
/// without usable data (empty mask, all-NaN depth, 1 x 1 image) gives an empty result.
PreprocessedDepth Preprocess(const Frame& frame, const PreprocessOptions& options);

// ---------------------------------------------------------------------------------------------
// Stage 2: smoothing fit and derivatives on the pixel grid.

/// A smoothed depth and its derivatives w.r.t. the pixel coordinates u (column), v (row).
/// The maps may be views into wider buffers (not continuous): read them row by row.
struct PixelDerivatives {
  cv::Mat z;              ///< CV_32F [m] smoothed z-depth
  cv::Mat zu, zv;         ///< CV_32F [m/px]
  cv::Mat zuu, zvv, zuv;  ///< CV_32F [m/px^2]
};

/// Options of FitBSplineSurface (appendix A; the author's code for the open facts).
struct BSplineFitOptions {
  /// [px] side of a square patch in pixel intervals; a patch covers patch_size + 1 pixels and
  /// shares its border row/column with its neighbour. Cubic, knot vector [0 0 0 0 1 2 2 2 2],
  /// 5 x 5 control points per patch (appendix A). The author's code uses 23 px patches for the
  /// stereo head and the Kinect; 22 intervals = 23 pixels.
  int patch_size = 22;
  /// Number of shifted tilings averaged (appendix A: "multiple spline fittings with different
  /// patches divisions ... merged"); tiling k is offset by k * patch_size / shifts px in u and v.
  /// The author's code averages patch_size tilings (every 1 px shift); 4 keeps the fit within
  /// our 10 ms budget at 640 x 480 (docs/perception.md "Speed") and already makes the result
  /// nearly shift-invariant.
  int shifts = 4;
  /// Apply the C1 blending (twist averaging, then boundary midpoints; Eq. A.6-A.7, Fig. A.1-c)
  /// after the C0 blending (shared boundary control points). False stops after C0.
  bool c1 = true;
  /// True when the values are in range.
  bool IsValid(std::string* why) const;
};

/// Piecewise cubic B-spline least-squares fit of `depth` (every pixel finite) per appendix A:
/// per-patch least squares with the patch's pseudo-inverse precomputed once, C0 then C1
/// blending of the control points across patch borders, several shifted tilings averaged.
/// Value and derivatives come from the control points and the basis-function derivatives
/// (Eq. A.8-A.12). If `valid` (CV_8U) is given, only patches owning a valid pixel are
/// evaluated (the others stay 0): the cloth usually covers a fraction of the image. Throws
/// cb::Error if `depth` is not CV_32F, `valid` does not match, or options are invalid.
PixelDerivatives FitBSplineSurface(const cv::Mat& depth, const BSplineFitOptions& options,
                                   const cv::Mat& valid = cv::Mat());

/// Options of GaussianDerivatives (thesis 3.5, footnote: sigma 0.8, 7 x 7 template).
struct GaussianDerivativeOptions {
  double sigma = 0.8;   ///< [px] thesis 3.5 footnote 1
  int kernel_size = 7;  ///< [px] odd, thesis 3.5 footnote 1
  /// True when sigma > 0 and the kernel size is odd and >= 3.
  bool IsValid(std::string* why) const;
};

/// Smoothed depth and derivatives by separable Gaussian-derivative convolution (the thesis's
/// primary method in 3.5). Border pixels replicate. Throws cb::Error on a non-CV_32F input.
PixelDerivatives GaussianDerivatives(const cv::Mat& depth,
                                     const GaussianDerivativeOptions& options);

/// Which smoother produces the pixel derivatives.
enum class DerivativeMethod {
  kBSpline,   ///< appendix A (thesis ch. 4 default)
  kGaussian,  ///< Gaussian-derivative convolution (thesis 3.5)
};

// ---------------------------------------------------------------------------------------------
// Stage 3: metric height and derivatives.

/// Converts pixel-grid derivatives of Z into derivatives of h = -Z w.r.t. the metric camera
/// coordinates x = (u - cx) Z / fx, y = (v - cy) Z / fy by the exact chain rule (first and second
/// order), so no constant pixel pitch is assumed. Fills maps->height, fx, fy, fxx, fyy, fxy
/// (0 outside `valid`). `camera` must match the image size.
void ToMetricDerivatives(const PixelDerivatives& d, const cv::Mat& valid, const CameraModel& camera,
                         SurfaceMaps* maps);

// ---------------------------------------------------------------------------------------------
// Stage 4: curvatures (Eq. 3.2-3.5).

/// How the direction of maximal curvature is computed.
enum class DirectionMethod {
  /// The principal direction of k_max (eigenvector of the shape operator). Default: Eq. 3.5's
  /// gradient of k_max vanishes on the crest itself, where the direction is needed most.
  kPrincipal,
  /// Eq. 3.5: theta = atan(grad_y k_max / grad_x k_max), gradients by Gaussian derivative
  /// (sigma 0.8 px, 7 x 7, as for Eq. 3.3).
  kKmaxGradient,
};

/// Options of ComputeCurvatures.
struct CurvatureOptions {
  DirectionMethod direction = DirectionMethod::kPrincipal;  ///< see DirectionMethod
  /// True when the values are in range.
  bool IsValid(std::string* why) const;
};

/// Mean and Gaussian curvature (Eq. 3.2, 3.3), k_max >= k_min (Eq. 3.4; a slightly negative
/// discriminant from rounding is taken as 0), and the direction of maximal curvature (Eq. 3.5 or
/// principal), from maps->fx ... fxy, on `maps->valid` (0 elsewhere). Sign per surface_maps.h.
void ComputeCurvatures(const CurvatureOptions& options, const CameraModel& camera,
                       SurfaceMaps* maps);

// ---------------------------------------------------------------------------------------------
// Stage 5: shape index and types (Eq. 3.6).

/// Options of ComputeShapeIndex.
struct ShapeIndexOptions {
  /// [1/m] pixels whose curvedness sqrt((k_max^2 + k_min^2) / 2) is below this are planar:
  /// shape type kNone, shape index 0. 4 1/m is a bend radius of 25 cm, far flatter than any
  /// wrinkle (a 3 mm x 20 mm wrinkle has ~30 1/m at its crest), and above the curvedness that
  /// 0.5 mm depth noise leaves after the B-spline fit on a flat cloth (measured, see the tests).
  double planar_curvedness = 4.0;
  /// [px] radius of the disk of the majority rank filter (thesis 3.5: 5 px in simulation; the
  /// author's code uses 7 px for the stereo head). 0 disables the filter.
  int majority_radius = 5;
  /// True when the values are in range.
  bool IsValid(std::string* why) const;
};

/// The shape-index type of one value (class edges at +-0.125, 0.375, 0.625, 0.875).
ShapeType ShapeTypeOf(double shape_index);

/// Shape index S = (2/pi) atan((k_max + k_min) / (k_max - k_min)) (Eq. 3.6 under the sign
/// convention of surface_maps.h), its nine types, planar pixels set to kNone, then the majority
/// rank filter over a disk (ties keep the centre's type, else the lower type). Fills
/// maps->shape_index and maps->shape_type.
void ComputeShapeIndex(const ShapeIndexOptions& options, SurfaceMaps* maps);

/// Majority (mode) filter of a CV_8U label image over a disk of `radius` px, counting only
/// pixels where `valid` is set; invalid pixels get `fill`. Labels are 0..254 or 255.
cv::Mat MajorityFilter(const cv::Mat& labels, const cv::Mat& valid, int radius, uint8_t fill);

// ---------------------------------------------------------------------------------------------
// Stage 6: ridges (thesis 3.5, Fig. 3.6, Alg. 2).

/// What decides the non-maximum suppression along the maximal-curvature direction.
enum class RidgeMagnitude {
  kHeight,        ///< Alg. 2: keep the pixel whose height is largest among its two neighbours
  kMaxCurvature,  ///< Def. 2 literally: keep the positive extremum of k_max
};

/// Options of DetectRidges.
struct RidgeOptions {
  /// Pyramid levels (thesis 3.5: three), each by Gaussian blur (sigma sqrt 2 px) and a
  /// sub-sampling by sqrt 2.
  int levels = 3;
  double level_sigma = 1.41421356237;   ///< [px] thesis 3.5
  double level_factor = 1.41421356237;  ///< thesis 3.5
  /// [1/m] k_max thresholds per level. The thesis's 0.1 / 0.3 / 0.5 (Fig. 3.6) are curvatures
  /// with x, y in pixels and depth in metres (4.4.2). With x = p x_px (pixel pitch p [m/px]),
  /// f_{x_px x_px} = p^2 f_xx while the slopes p f_x are ~1e-3 and drop out of Eq. 3.2-3.4's
  /// denominators, so k_px = p^2 k [1/m]: pixel-unit curvature grows with the SQUARE of the
  /// pixel size, x 2 per level of the sqrt 2 pyramid (not x sqrt 2). Level 1 is set from the
  /// smallest wrinkle worth detecting: a Gaussian ridge of 3 mm height and 20 mm
  /// contour-to-contour width (sigma 10 mm) has crest curvature A / sigma^2 = 30 1/m; 25 1/m
  /// keeps it with margin. Levels 2 and 3 keep the thesis's ratios once its per-level pixel
  /// growth is removed: T_l = 25 x (t_l / 0.1) / 2^(l - 1), i.e. 25 x 3 / 2 = 37.5 and
  /// 25 x 5 / 4 = 31.25.
  double thresholds[3] = {25.0, 37.5, 31.25};
  /// Curvatures on levels 2 and 3 come from Gaussian-derivative convolution of the level.
  GaussianDerivativeOptions level_derivatives;
  RidgeMagnitude magnitude = RidgeMagnitude::kHeight;  ///< Alg. 2
  /// Thin the suppressed map to one-pixel-wide lines (8-connected skeleton), removing the
  /// two-pixel staircases that 8-direction suppression leaves on diagonal ridges.
  bool thin = true;
  /// [px] pixels closer than this to the outside of `valid` cannot be ridges (their
  /// neighbourhood holds filled-in depth).
  int border = 2;
  /// True when the values are in range.
  bool IsValid(std::string* why) const;
};

/// Multi-scale ridge detection: level 1 uses maps->k_max; levels 2..n are Gaussian-pyramid
/// levels of maps->depth whose k_max is thresholded and mapped back (nearest) to full
/// resolution; the merged raw map is then suppressed along maps->k_max_direction (Alg. 2,
/// discretised to 8 directions) and thinned. Fills maps->ridges.
void DetectRidges(const RidgeOptions& options, const CameraModel& camera, SurfaceMaps* maps);

// ---------------------------------------------------------------------------------------------
// Stage 7: wrinkle contours (thesis 3.5 Def. 2, 4.4.3).

/// How contours are found.
enum class ContourMethod {
  /// Boundary of the concave region surrounding convex types in the filtered shape-type map
  /// (thesis 3.5): concave pixels with a 4-neighbour of convex type.
  kShapeIndexBoundary,
  /// Zero crossings of the Laplacian of the height over a 16 x 16 window (thesis 4.4.3).
  kLaplacianZeroCrossing,
};

/// Options of DetectContours.
struct ContourOptions {
  ContourMethod method = ContourMethod::kShapeIndexBoundary;  ///< thesis 3.5 (default)
  /// [px] Laplacian window (thesis 4.4.3: 16 x 16); the kernel is a Laplacian of Gaussian of
  /// sigma = window / 6 (the window spans +-3 sigma), sampled on an odd (window + 1) grid.
  int laplacian_window = 16;
  /// [1/m] a zero crossing counts only if the Laplacian changes by at least this across it (in
  /// units of metric curvature): suppresses the crossings of noise on flat cloth. Same origin as
  /// ShapeIndexOptions::planar_curvedness.
  double laplacian_min_step = 4.0;
  /// True when the values are in range.
  bool IsValid(std::string* why) const;
};

/// Fills maps->contours with one-pixel-wide contour lines (method per options).
void DetectContours(const ContourOptions& options, SurfaceMaps* maps);

// ---------------------------------------------------------------------------------------------
// The chain.

/// Options of the whole surface chain.
struct SurfaceOptions {
  PreprocessOptions preprocess;                               ///< stage 1
  DerivativeMethod derivatives = DerivativeMethod::kBSpline;  ///< stage 2 method (thesis 4.4.2)
  BSplineFitOptions bspline;                                  ///< stage 2, kBSpline
  GaussianDerivativeOptions gaussian;                         ///< stage 2, kGaussian
  CurvatureOptions curvature;                                 ///< stage 4
  ShapeIndexOptions shape_index;                              ///< stage 5
  RidgeOptions ridges;                                        ///< stage 6
  ContourOptions contours;                                    ///< stage 7
  SurfaceStage stop_after = SurfaceStage::kContours;          ///< the last stage to run

  /// Defaults for a real Kinect-like VGA sensor about 1.2 m above the table (the CTU
  /// spread-garment maps): its depth comes in ~4 mm steps at that range (disparity
  /// quantisation), terraces that 22 px patches turn into curvature. 46 px patches (~9 cm) smooth
  /// them (measured on the CTU maps: ridge pixels 3.6-5.5 % -> 0.7-1.5 % of the valid pixels).
  static SurfaceOptions KinectVga();
  /// True when every sub-options struct is valid (why names the first bad field).
  bool IsValid(std::string* why) const;
};

/// Runs the stages up to options.stop_after. Throws cb::Error on a malformed frame or invalid
/// options; a frame without usable data gives maps whose `valid` is all zero (and every map of
/// the stages run zero-filled). Per-stage timings in the result's `timings`.
SurfaceMaps ComputeSurfaceMaps(const Frame& frame, const SurfaceOptions& options = {});

/// Asks the C library to keep freed memory in the process (glibc: mmap threshold 256 MB, trim
/// threshold 1 GB; no-op elsewhere). A ComputeSurfaceMaps call allocates ~30 MB of maps at
/// 640 x 480; with glibc's defaults they go back to the kernel and page-fault again on the next
/// call, which on the 2-core VM cost more than the computation (chain 60 -> 17 ms CPU). A
/// process that parses frames in a loop (the clothbench app, the trial runner, the benchmarks)
/// should call this once at start; it changes process-wide allocator settings, so the library
/// never calls it by itself.
void KeepFreedMemory();

}  // namespace cb::perception
