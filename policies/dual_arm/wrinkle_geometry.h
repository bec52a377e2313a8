#pragma once
// Image-space geometry of the dual-arm flattening policy (thesis 4.5.2, Fig. 4.8): the largest
// wrinkle by volume (Eq. 4.6), its principal direction by PCA, its two halves, and where the
// perpendiculars through the halves' centres (or, for one arm, through the wrinkle's centre: the
// bisector of chapter 3) meet the garment contour (the outline of the cloth mask); the grasping
// direction from the local contour there; and the same quantities on the table in the world.
//
// No robot here: these are pure functions of a Frame and the detected wrinkles, so that they can
// be checked on synthetic masks. Conventions: image right = world +x, image up = world +y
// (cell/camera_model.h); the robot stands at y < 0 facing +y, so its left arm (arm 0) works at
// smaller x.

#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cell/frame.h"
#include "perception/types.h"
#include "policies/flattening/cloth_region.h"  // SolidClothRegion, MarchToBorder

namespace cb::policies {

/// Index of the wrinkle of the given rank by volume (rank 0 = the largest: thesis Eq. 4.6, the
/// greedy heuristic of 4.5.2 eliminates the largest wrinkle per iteration) among those whose
/// flattening distance is at least `min_distance` (worth flattening); ranks beyond the count
/// wrap around; ties keep the first; -1 when no wrinkle qualifies.
int WrinkleByVolumeRank(const std::vector<perception::Wrinkle>& wrinkles, double min_distance,
                        int rank = 0);

/// A wrinkle's principal axis in the image (PCA of its ridge polyline, or of its end points when
/// the polyline has fewer than two points).
struct WrinkleAxis {
  Eigen::Vector2d mean_px = Eigen::Vector2d::Zero();  ///< mean of the points
  Eigen::Vector2d axis_px = Eigen::Vector2d::UnitX();  ///< unit principal direction
  Eigen::Vector2d end_a_px = Eigen::Vector2d::Zero();  ///< extreme projection, low side
  Eigen::Vector2d end_b_px = Eigen::Vector2d::Zero();  ///< extreme projection, high side
  /// Midpoint of the end points: the foot of the perpendicular bisector.
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();
  /// The halves' centres: midpoints of [end_a, centre] and [centre, end_b] (thesis 4.5.2: "wrinkles
  /// are divided into two equal segments").
  std::array<Eigen::Vector2d, 2> half_centre_px{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
};

/// PCA axis of a wrinkle; the axis sign is fixed so that its x component is >= 0 (then y > 0
/// when x is 0), so the result does not depend on the order of the polyline.
WrinkleAxis ComputeWrinkleAxis(const perception::Wrinkle& wrinkle);

/// Where a ray meets the garment contour.
struct ContourHit {
  bool ok = false;                                    ///< false: the start is not in the region
  Eigen::Vector2d px = Eigen::Vector2d::Zero();       ///< last inside point along the ray [px]
  double distance_px = 0;                             ///< from the start [px]
  /// Unit inward normal of the local contour at `px` (points into the cloth) [image]
  Eigen::Vector2d inward_normal_px = Eigen::Vector2d::Zero();
};

/// Marches from `start` along `dir` (unit) in 0.5 px steps to the last inside pixel of `region`;
/// the inward normal is the perpendicular of the principal direction of the outline points within
/// `normal_radius_px` of the hit, oriented against `dir` (falls back to -dir when fewer than 3
/// outline points are near). `outline` are the region's outer contour points (OutlinePoints).
ContourHit MarchToContour(const cv::Mat& region, const std::vector<Eigen::Vector2d>& outline,
                          const Eigen::Vector2d& start, const Eigen::Vector2d& dir,
                          double normal_radius_px);

/// The outer contour points of a solid region [px].
std::vector<Eigen::Vector2d> OutlinePoints(const cv::Mat& region);

/// Options of the image geometry.
struct GraspGeometryOptions {
  /// [px] radius of the outline neighbourhood whose principal direction is the local contour
  /// (thesis 4.5.2: "estimated by the local contours"; no figure given). 12 px is ~2 cm at the
  /// default camera's 1 m (1.75 mm/px), about the gripper's finger width (robot_model.h).
  double contour_radius_px = 12.0;
  bool IsValid(std::string* why) const;
};

/// The image-space answer for one wrinkle: both the dual-arm grasps (one per half) and the
/// single-arm grasp (bisector), all on the same side of the wrinkle.
struct GraspGeometry {
  bool ok = false;
  std::string why;      ///< why not ok ("no cloth in the mask", ...)
  int wrinkle_index = -1;
  WrinkleAxis axis;
  /// Unit pulling (flattening) direction in the image: perpendicular to the axis, towards the
  /// side where the contour is nearer (summed over the two halves), i.e. away from the wrinkle.
  Eigen::Vector2d pull_dir_px = Eigen::Vector2d::Zero();
  std::array<ContourHit, 2> dual;  ///< grasps of the halves (order of axis.half_centre_px)
  ContourHit single;               ///< grasp on the bisector
};

/// Grasp geometry of `wrinkles[index]` on `frame`'s cloth region.
GraspGeometry ComputeGraspGeometry(const Frame& frame,
                                   const std::vector<perception::Wrinkle>& wrinkles, int index,
                                   const GraspGeometryOptions& options = {});

/// One arm's flattening parameters on the table (thesis 4.5.2: "four parameters are required:
/// grasping position, grasping direction, flattening direction and flattening distance").
struct FlatteningParameters {
  Eigen::Vector3d grasp_point = Eigen::Vector3d::Zero();  ///< [m] world, on the cloth surface
  Eigen::Vector2d grasp_dir = Eigen::Vector2d::UnitY();   ///< unit, table plane: the approach,
                                                          ///< from outside into the cloth
  Eigen::Vector2d pull_dir = Eigen::Vector2d::UnitY();    ///< unit, table plane
  double distance = 0;                                    ///< [m] Eq. 4.7
  Eigen::Vector2d grasp_px = Eigen::Vector2d::Zero();     ///< where it came from [px]
};

/// The world point on the cloth surface seen at pixel px (its depth), or on the table (z = 0)
/// where the depth is unknown; empty when the ray misses the table plane.
std::optional<Eigen::Vector3d> SurfacePoint(const Frame& frame, const Eigen::Vector2d& px);

/// A unit image direction at pixel px as a unit direction in the table plane (through two
/// points on the plane z = `z`); empty when degenerate.
std::optional<Eigen::Vector2d> ImageDirToTable(const CameraModel& camera, const Eigen::Vector2d& px,
                                               const Eigen::Vector2d& dir_px, double z);

/// World flattening parameters of one contour hit with the given image pulling direction.
std::optional<FlatteningParameters> ToWorld(const Frame& frame, const ContourHit& hit,
                                            const Eigen::Vector2d& pull_dir_px, double distance);

/// The arm for a single-arm action (thesis 4.5.2 footnote 9: "if the flattening action is towards
/// left, then left arm is employed; otherwise, right arm"). The robot stands at y < 0 facing +y,
/// so its left is world -x: pull_dir.x() < 0 gives arm 0 (left), anything else arm 1 (right).
int ArmForPullDirection(const Eigen::Vector2d& pull_dir_world);

/// The thesis 4.6.2 halting rule: true when every wrinkle's flattening distance (Eq. 4.7) is
/// below `threshold` [m] (0.5 cm: "barely perceptible"); true for no wrinkle.
bool IsFlat(const std::vector<perception::Wrinkle>& wrinkles, double threshold = 0.005);

}  // namespace cb::policies
