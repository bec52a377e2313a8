#pragma once
// The high-level stages of the geometry-based parse (thesis 3.5, 4.4.4-4.4.5): ridge tracking
// (Alg. 3) -> grouping into wrinkles (Alg. 4, Eq. 3.7) with the junction split (Fig. 4.5) ->
// fifth-order curves (Eq. 4.1) with the Hough split (Alg. 6) -> triplets (Alg. 5, Eq. 4.2,
// Eq. 3.8) -> wrinkle measures (Eq. 4.3, 3.9, 4.6, 4.7). Grasp candidates are in grasp.h.
//
// Units: every length, width, height and distance is metric (metres), measured in 3D on points
// back-projected through the frame's camera model; pixel quantities say "_px".

#include <string>
#include <vector>

#include "cell/frame.h"
#include "perception/surface/surface_maps.h"
#include "perception/types.h"
#include "perception/wrinkles/curve_fit.h"
#include "perception/wrinkles/ridge_tracking.h"

namespace cb::perception {

/// Wall-clock duration of each wrinkle stage [ms]; reported, never used in a decision.
struct WrinkleTimings {
  double tracking_ms = 0;  ///< junction cut + Alg. 3
  double grouping_ms = 0;  ///< junction re-join + Alg. 4
  double fitting_ms = 0;   ///< Eq. 4.1 fits + Alg. 6 splits + length filter
  double triplets_ms = 0;  ///< Alg. 5 searches
  double measures_ms = 0;  ///< Eq. 4.3, 3.9, 4.6, 4.7
  double total_ms = 0;     ///< the whole ExtractWrinkles call
  /// One line, e.g. "track 0.2 group 0.1 fit 0.4 trip 0.9 meas 0.1 total 1.8 ms".
  std::string Summary() const;
};

/// Options of the triplet search (thesis Alg. 5, Eq. 4.2, Eq. 3.8).
struct TripletOptions {
  /// [m] longest walk from the ridge point to a contour point on each side. The thesis bounds
  /// the walk by the ridge region only; 5 cm is wider than half of any wrinkle we expect
  /// (thesis 3.7.2: maximal wrinkle height 50 units = 53 mm at 1 unit = 1.07 mm, the 0.5 x 0.4 m
  /// benchmark cloth's diagonal / 600).
  double max_search_distance = 0.05;
  double step_px = 0.5;  ///< [px] walk step (half a pixel: no one-pixel contour is skipped)
  /// The walk reaches the wrinkle's contour where the contour map says so or where it enters a
  /// concave shape type (cup, trough, rut, saddle rut, saddle: thesis 4.4.3), whichever comes
  /// first: the contour is by definition the boundary of that concave surface (Def. 2), and a
  /// planar (kNone) band at the inflection can leave a gap in a one-pixel contour line.
  /// [px] That map event is then refined to the zero crossing (convex to concave) of the
  /// surface's second derivative along the walk (4.4.3: "zero-crossing of the second
  /// derivatives"), sub-pixel, when one lies within this distance of it; 0 = no refinement.
  double refine_window_px = 3.0;
  /// [px] meeting another ridge pixel farther than this from the start ends the walk without a
  /// contour (it crossed into a neighbouring wrinkle).
  double ridge_exclusion_px = 3.0;
  /// [px] triplets are searched only from curve samples that have one of the wrinkle's own
  /// ridge pixels within this distance (the fitted curve interpolates gaps, e.g. at a cut
  /// junction, where no ridge supports it).
  double max_ridge_offset_px = 2.0;
  /// Heights from the smoothed (B-spline fitted) surface of SurfaceMaps::height; false = raw
  /// frame depth.
  bool use_smoothed_height = true;

  /// True when the values are usable; otherwise explains why in `why` (if not null).
  bool IsValid(std::string* why) const;
};

/// Options of the per-wrinkle measures and the final selection.
struct MeasureOptions {
  /// Eq. 4.7: "Coeff_spring is set as 1.10 in the experiments of this work" (thesis 4.5.2).
  double coeff_spring = 1.10;
  /// Wrinkles with fewer valid triplets are dropped (thesis 3.5: only triplets with both contour
  /// points quantify a wrinkle; one without triplets cannot be measured). 0 keeps them all
  /// (their mean width, height, volume, score and flattening distance are then 0).
  int min_triplets = 1;
  /// [m] wrinkles whose mean triplet height is lower are dropped. Not the thesis's figure: its
  /// minimum height of 15 units (3.7.2; 1 unit = cloth diagonal / 600 = 1.07 mm for the 0.5 x
  /// 0.4 m benchmark cloth) is 16 mm, which would drop every wrinkle the halting rule (flattening
  /// distance 0.5 cm, 4.6) still flattens. Ours: 2 mm, above four times the 0.5 mm depth noise
  /// of our flat-cloth test, below real wrinkles (1-5 cm).
  double min_mean_height = 0.002;
  /// [m] wrinkles whose mean triplet width is lower are dropped. 1 cm is the simulated cloth's
  /// node spacing (0.5 m / 53 = 9.4 mm for the 54 x 45 cotton), the narrowest ridge the cloth
  /// can form (the thesis's 10-unit minimum, 3.7.2, is its own node spacing: 600-unit diagonal
  /// over a 54 x 45 grid, 8.7 units). Together with CurveOptions::min_length and
  /// min_mean_height it bounds the smallest Eq. 4.6 volume the detector admits
  /// (MinimumDetectableVolume), the local flatness's 100 % anchor. At the benchmark camera the
  /// B-spline fit widens narrower ridges to >= ~16 mm anyway (docs/perception.md).
  double min_mean_width = 0.01;
  /// Sort the wrinkles by volume (Eq. 4.6) largest first, the thesis's ranking (4.5.2).
  bool sort_by_volume = true;

  /// True when the values are usable; otherwise explains why in `why` (if not null).
  bool IsValid(std::string* why) const;
};

/// All options of ExtractWrinkles.
struct WrinkleOptions {
  JunctionOptions junction;  ///< Fig. 4.5
  GroupingOptions grouping;  ///< Alg. 4, Eq. 3.7
  CurveOptions curve;        ///< Eq. 4.1, Alg. 6, minimum length
  TripletOptions triplets;   ///< Alg. 5
  MeasureOptions measure;    ///< Eq. 4.3-4.7

  /// True when every part is usable; otherwise explains why in `why` (if not null).
  bool IsValid(std::string* why) const;
};

/// Reads 3D points of the surface: camera-frame point at a sub-pixel position, from the smoothed
/// height (z = -h) or the raw depth, bilinear over the valid neighbours.
class SurfaceSampler {
 public:
  /// `maps.valid` (or, if empty, mask and finite depth of `frame`) decides validity.
  SurfaceSampler(const Frame& frame, const SurfaceMaps& maps, bool use_smoothed_height);
  /// True if pixel (u, v) is inside the image and valid.
  bool Valid(int u, int v) const {
    return u >= 0 && v >= 0 && u < w_ && v < h_ && valid_.ptr<uint8_t>(v)[u] != 0;
  }
  /// Camera-frame point [m] at (u, v) [px]; false where no valid neighbour has a depth.
  bool Point(double u, double v, Eigen::Vector3d* p) const;
  /// Camera z-depth [m] at pixel (u, v), NaN if invalid.
  double Depth(int u, int v) const;

 private:
  const Frame& frame_;
  cv::Mat valid_;      // CV_8U
  cv::Mat z_;          // CV_32F depth used for the points
  int w_ = 0, h_ = 0;  // size of valid_ and z_ (0 when there is nothing to read)
};

/// Alg. 5 with the curve normal of Eq. 4.2: for each sample of `piece` supported by one of its
/// ridge pixels (`own_label` in `wrinkle_labels`, CV_32S), walks both ways along the normal
/// until a contour pixel; returns the triplets with both contour points. Height = 2 x area / c
/// of the 3D triangle (the geometry Eq. 3.8 intends), width = c = |contour_a - contour_b| [m],
/// geodesic = surface path length through the ridge point [m].
std::vector<Triplet> MatchTriplets(const SurfaceMaps& maps, const SurfaceSampler& sampler,
                                   const CurvePiece& piece, const cv::Mat& wrinkle_labels,
                                   int own_label, const Eigen::Vector3d& up_camera,
                                   const TripletOptions& options, double sample_step_px);

/// Fills the measures of `w` from its length (set by the curve stage: 3D along the sampled curve
/// where ridge pixels support it, CurveOptions::max_bridge_px) and its triplets: mean width /
/// height (Eq. 4.3), score (Eq. 3.9: ln(length [mm] x mean height [mm]), i.e. ln(N_r h) with
/// lengths in millimetres; in the thesis's units, 1 unit = 1.07 mm for the benchmark cloth, it
/// would be 2 ln 1.07 = 0.13 lower), volume (Eq. 4.6 [m^3]), flattening distance (Eq. 4.7 [m]:
/// mean over triplets of geodesic - Euclidean contour distance, x coeff_spring).
void MeasureWrinkle(const MeasureOptions& options, Wrinkle* w);

/// The smallest Eq. 4.6 volume [m^3] a wrinkle admitted by these options can have:
/// curve.min_length x measure.min_mean_width x measure.min_mean_height (20 mm x 10 mm x 2 mm =
/// 400 mm^3 with the defaults). A wrinkle whose triplet widths and heights are negatively
/// correlated can fall slightly below it (mean(w h) < mean(w) mean(h)).
double MinimumDetectableVolume(const WrinkleOptions& options);

/// The whole chain of this header on one frame and its surface maps. Returns no wrinkle (never
/// throws) for empty maps or frames without valid pixels; throws cb::Error for invalid options
/// or maps whose size disagrees with the frame. `timings` (optional) receives stage times,
/// `splits` (optional) every Hough split of Alg. 6 (for pictures like Fig. 4.6).
std::vector<Wrinkle> ExtractWrinkles(const Frame& frame, const SurfaceMaps& maps,
                                     const WrinkleOptions& options,
                                     WrinkleTimings* timings = nullptr,
                                     std::vector<HoughSplit>* splits = nullptr);

}  // namespace cb::perception
