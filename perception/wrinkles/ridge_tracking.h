#pragma once
// Wrinkle construction from the ridge map (thesis 3.5 "Wrinkle Construction", Alg. 3 and 4,
// Eq. 3.7) and the shape-index junction split (thesis 4.4.3, Fig. 4.5).
//
// These stages work on pixel maps only (no depth), so they can be tested on small drawn maps.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "perception/surface/surface_maps.h"

namespace cb::perception {

/// A contiguous set of 8-connected ridge pixels (Alg. 3 output).
struct RidgeSegment {
  std::vector<cv::Point> pixels;  ///< in tracking (breadth-first) order from the seed
  /// The segment's 'active' end points after tracking (Alg. 3): pixels with at most one
  /// 8-neighbour in the segment; for a closed loop or a blob without such pixels, the first and
  /// last tracked pixels.
  std::vector<cv::Point> ends;
};

/// Options of the junction split by shape type (thesis 4.4.3, Fig. 4.5).
struct JunctionOptions {
  /// Cut ridge lines where the shape type marks a junction of wrinkles (Fig. 4.5).
  bool enabled = true;
  /// Shape types that mark a junction: 'rut' and 'dome' (thesis 4.4.3, Fig. 4.5).
  std::vector<ShapeType> junction_types{ShapeType::kRut, ShapeType::kDome};
  /// [rad] Pieces that meet at the same junction are re-joined when one continues the other
  /// within this angle, so that a crossing gives two wrinkles rather than four. Not in the
  /// thesis; we reuse the 20 degree non-locality angle of Alg. 6 (thesis 4.4.5).
  double rejoin_angle = 20.0 * 3.14159265358979323846 / 180.0;
  /// [px] a piece's end belongs to a junction when a junction pixel lies within this Chebyshev
  /// distance (2 = the cut pixel's neighbour or the next one; a choice, not in the thesis).
  int attach_distance_px = 2;
  /// [px] radius of the piece pixels used to estimate its direction at an end (a choice: long
  /// enough to average the 8-neighbour staircase, short against the curvature of a wrinkle).
  double end_direction_px = 8.0;

  /// True when the values are usable; otherwise explains why in `why` (if not null).
  bool IsValid(std::string* why) const;
};

/// Options of the grouping of segments into wrinkles (Alg. 4, Eq. 3.7).
struct GroupingOptions {
  /// Eq. 3.7: two segments are at finite distance only when the two nearest active points lie
  /// in the same 'ridge' shape-type region. Switch off only for tests of the tracking alone.
  bool require_ridge_region = true;
  /// [m] largest gap between active points that is bridged (through the pixel pitch). The thesis
  /// has no bound (Eq. 3.7: the region is the bound); 0 = unbounded, as in the thesis.
  double max_gap = 0.0;

  /// True when the values are usable; otherwise explains why in `why` (if not null).
  bool IsValid(std::string* why) const;
};

/// The result of the junction cut: the ridge map without junction pixels, and the junction
/// blobs (8-connected components of the removed pixels), labelled 1..n (0 = none).
struct JunctionCut {
  cv::Mat ridges;           ///< CV_8U 255 on ridge pixels that are not junction pixels
  cv::Mat junction_labels;  ///< CV_32S blob label per removed pixel, 0 elsewhere
  int junction_count = 0;   ///< number of blobs
};

/// Removes the ridge pixels whose shape type is a junction type (Fig. 4.5). `shape_type` may be
/// empty (then nothing is cut). Maps must have the same size; throws cb::Error otherwise.
JunctionCut CutRidgesAtJunctions(const cv::Mat& ridges, const cv::Mat& shape_type,
                                 const JunctionOptions& options);

/// Alg. 3: tracks contiguous (8-connected) ridge pixels into segments, seeds taken in raster
/// order, neighbours in a fixed order (deterministic). `ridges` is CV_8U, non-zero = ridge.
std::vector<RidgeSegment> TrackRidgeSegments(const cv::Mat& ridges);

/// Re-joins the pieces that meet at the same junction blob and continue each other within
/// `options.rejoin_angle`; returns one group id per segment (groups are unions of segments).
/// With no junctions every segment is its own group.
std::vector<int> RejoinAtJunctions(const std::vector<RidgeSegment>& segments,
                                   const JunctionCut& cut, const JunctionOptions& options);

/// Alg. 4 with Eq. 3.7: merges segments (starting from the groups in `initial_groups`, one id
/// per segment, or each segment alone when empty) whose active points lie in the same 'ridge'
/// region of `shape_type` (8-connected components of ShapeType::kRidge), closest pairs first.
/// `pixel_pitch` [m/px] converts `options.max_gap`. Returns the pixel sets of the wrinkles, in
/// order of their first segment.
std::vector<std::vector<cv::Point>> GroupSegments(const std::vector<RidgeSegment>& segments,
                                                  const std::vector<int>& initial_groups,
                                                  const cv::Mat& shape_type, double pixel_pitch,
                                                  const GroupingOptions& options);

}  // namespace cb::perception
