#pragma once
// The composed parse of one frame (thesis Fig. 3.2, 4.3): either method, then
// flatness, with per-stage timings and the intermediate maps kept for pictures.
//
//   geometry:   ComputeSurfaceMaps -> ExtractWrinkles -> ComputeGraspCandidates -> flatness
//   clustering: DetectWrinklesClustering (thesis 3.4; no triplets, so no grasp candidates)
//               -> flatness, whose local figure comes from ComputeSurfaceMaps ->
//                  ExtractWrinkles (no grasps), as for the geometry method
//
// Both methods return the same Wrinkle type with the same metric score (ln(length_mm x
// height_mm)), so every policy works with either. Local flatness is one measure for both: the
// Eq. 4.6 volume of the largest wrinkle the geometry parser finds on the frame (flatness.h).

#include <string>
#include <string_view>
#include <vector>

#include "cell/frame.h"
#include "perception/baseline/clustering.h"
#include "perception/flatness/flatness.h"
#include "perception/segment/table_mask.h"
#include "perception/surface/surface.h"
#include "perception/types.h"
#include "perception/wrinkles/grasp.h"
#include "perception/wrinkles/wrinkles.h"

namespace cb::perception {

/// Which wrinkle detector runs.
enum class ParseMethod {
  kGeometry,    ///< thesis 3.5 / 4.4 (shape index, ridges, triplets)
  kClustering,  ///< thesis 3.4 baseline (absolute mean deviation + k-means)
};

/// "geometry" or "clustering".
const char* ParseMethodName(ParseMethod method);
/// Parses "geometry" / "clustering"; throws cb::Error naming the accepted names otherwise.
ParseMethod ParseMethodFromName(std::string_view name);

/// Options of the whole parse: the method and every stage's options (thesis defaults inside).
struct ParseOptions {
  ParseMethod method = ParseMethod::kGeometry;
  SurfaceOptions surface;        ///< geometry: surface stages
  WrinkleOptions wrinkles;       ///< geometry: wrinkle stages
  GraspOptions grasps;           ///< geometry: grasp candidates
  ClusteringOptions clustering;  ///< clustering baseline
  FlatnessOptions flatness;
  FlatnessCalibration calibration = DefaultFlatnessCalibration();
  bool compute_grasps = true;    ///< geometry only
  bool compute_flatness = true;
  /// Keep the intermediate maps (SurfaceMaps / ClusteringDebug) in the result for pictures.
  bool keep_maps = true;
  /// For a frame that carries a noise model (Frame::noise not None; docs/sensors.md): without a
  /// mask, segment the cloth from depth (perception/segment/), and raise the thresholds to the
  /// noise (NoiseAwareOptions). Frames of the ideal renderer are never affected.
  bool follow_noise_model = true;
  TableMaskOptions table_mask;  ///< the depth-only cloth mask

  /// True when every part is valid (why names the first bad field).
  bool IsValid(std::string* why) const;
};

/// Wall-clock time of each stage of the parse [ms]; reported, never used in a decision.
struct ParseTimings {
  double surface_ms = 0;     ///< ComputeSurfaceMaps (geometry)
  double wrinkles_ms = 0;    ///< ExtractWrinkles (geometry) or the clustering baseline
  double grasps_ms = 0;      ///< ComputeGraspCandidates (geometry)
  double flatness_ms = 0;    ///< global / local flatness, coverage (clustering: including the
                             ///< geometry wrinkle extraction of the local figure)
  double total_ms = 0;       ///< the whole ParseFrame call
  /// One line, e.g. "surface 12.1 wrinkles 2.0 grasps 0.4 flatness 3.2 total 17.9 ms".
  std::string Summary() const;
};

/// Everything one parse produced.
struct Parse {
  ParseMethod method = ParseMethod::kGeometry;
  std::vector<Wrinkle> wrinkles;       ///< largest first (volume for geometry, pixels for
                                       ///< clustering: each method's own ranking)
  std::vector<GraspCandidate> grasps;  ///< geometry only
  Flatness flatness;                   ///< NaN fields when undefined (no cloth)
  ParseTimings timings;
  SurfaceMaps surface;                 ///< geometry (when keep_maps): maps for pictures
  WrinkleTimings wrinkle_timings;      ///< geometry
  std::vector<HoughSplit> splits;      ///< geometry (when keep_maps): Alg. 6 splits, Fig. 4.6
  ClusteringDebug clustering;          ///< clustering (when keep_maps): maps for pictures
  /// The frame had a noise model and no mask: the depth-only cloth mask (ok false: no table
  /// found, the parse is empty; `reason` says why). Unused otherwise (ok false, empty reason).
  TableMask depth_mask;
  /// A few lines: method, wrinkle count and the largest one, grasps, flatness, timings.
  std::string Summary() const;
};

/// The options for a frame whose depth has the noise `noise` at the cloth's depth `z` [m]
/// (docs/sensors.md, "Thresholds"): the wrinkle's minimum mean height rises to
/// height_sigmas x noise.TotalSigma(z) (never below `options`' own), and with disparity
/// quantisation the B-spline patches widen to SurfaceOptions::KinectVga's (terraces of the step
/// size read as curvature in narrower patches); the clustering baseline's sigma_1 rises to
/// ClusteringOptions::ForDepthNoise's; the flatness uses FlatnessOptions::ForDepthNoise.
/// Unchanged options for a noise-free frame.
ParseOptions NoiseAwareOptions(const ParseOptions& options, const DepthNoise& noise, double z,
                               double height_sigmas = 3.0);

/// Parses one frame. Throws cb::Error for a malformed frame (types, sizes disagreeing with the
/// camera) or invalid options; a frame without usable cloth (empty mask, all-NaN depth, 1 x 1)
/// gives an empty parse (no wrinkles, no grasps, undefined flatness).
Parse ParseFrame(const Frame& frame, const ParseOptions& options = {});

/// The parse as JSON (docs/formats.md, "Parse JSON"): method, every wrinkle (polyline, end
/// points, centre, direction, length, width, height, volume, score, flattening distance,
/// triplet count), grasp candidates, flatness (NaN as null) and timings.
std::string ParseToJson(const Parse& parse, int indent = 2);

}  // namespace cb::perception
