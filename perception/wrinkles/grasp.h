#pragma once
// Grasp candidates from triplets (thesis 4.4.4, 4.5.1): Mahalanobis outlier filter (Eq. 4.4),
// surface normal by PCA of the local point cloud, gripper rotation from the local principal
// direction, flatness h / w (Eq. 4.5), height-priority and flatness-priority rankings.
//
// Units: positions [m] in the camera frame, rotations [rad], heights and widths [m].

#include <string>
#include <vector>

#include "cell/frame.h"
#include "perception/surface/surface_maps.h"
#include "perception/types.h"

namespace cb::perception {

/// Options of ComputeGraspCandidates.
struct GraspOptions {
  /// [px] side of the square filter window of Eq. 4.4 ("a filter window of 32 x 32 works well",
  /// thesis 4.5.1 footnote 4). It also bounds the local region of the gripper rotation.
  int window_px = 32;
  /// Eq. 4.4 threshold: triplets farther than this Mahalanobis distance from the mean of the
  /// triplets in their window are outliers ("a threshold of 0.5", thesis 4.5.1 footnote 5).
  double max_mahalanobis = 0.5;
  /// Fewest triplets in a window for a covariance (2D: 3 points span it); a triplet with fewer
  /// neighbours is isolated, hence an outlier.
  int min_window_triplets = 3;
  /// [px^2] added to the window covariance's diagonal: the variance of a uniform pixel
  /// quantisation (1/12 px^2), so that triplets on a straight line give a usable covariance.
  double covariance_regulariser_px2 = 1.0 / 12.0;
  /// [m] radius of the local point cloud whose third principal direction is the surface normal
  /// (thesis 4.5.1, after Rusu & Cousins 2011; the radius is not given: 1 cm is about the
  /// gripper's finger width).
  double normal_radius = 0.01;
  /// Fewest points for the normal's PCA (a plane needs 3; 6 gives some averaging).
  int min_normal_points = 6;

  /// True when the values are usable; otherwise explains why in `why` (if not null).
  bool IsValid(std::string* why) const;
};

/// Mahalanobis filter of Eq. 4.4 on pixel positions: keep[i] is true when point i has at least
/// `min_window_triplets` points (itself included) in the window centred on it and its distance
/// to their mean, under their (regularised) covariance, is at most `max_mahalanobis`.
std::vector<bool> MahalanobisInliers(const std::vector<Eigen::Vector2d>& px,
                                     const GraspOptions& options);

/// One candidate per triplet of `wrinkles` that survives the Mahalanobis filter and has a
/// surface normal: position = the triplet's ridge point; normal = third principal direction of
/// the frame's back-projected depth within `normal_radius`, oriented towards the camera;
/// gripper_rotation = angle about the normal, from the camera x axis projected on the tangent
/// plane, of the direction perpendicular to the principal direction of the surviving
/// candidates in the window (fingers close across the wrinkle), in (-pi/2, pi/2];
/// flatness = height / width (Eq. 4.5); height_rank by world height of the position (highest
/// first, thesis 4.5.1 height priority), flatness_rank by flatness (largest first). Ties keep
/// the triplet order. Empty wrinkles or frames give no candidate; invalid options throw
/// cb::Error.
std::vector<GraspCandidate> ComputeGraspCandidates(const Frame& frame, const SurfaceMaps& maps,
                                                   const std::vector<Wrinkle>& wrinkles,
                                                   const GraspOptions& options,
                                                   double* elapsed_ms = nullptr);

}  // namespace cb::perception
