#pragma once
// Result types shared by every perception method (geometry-based parsing and the clustering
// baseline), so that any policy can use either.
//
// Coordinates: pixel positions (u, v) are in the frame's image; 3D points are in the camera
// frame [m] (convert with frame.camera.world_T_camera). Every length, width, height and
// curvature is metric (metres, 1/m), computed through the camera model, never in pixels.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace cb::perception {

/// [m] One length unit of the thesis's chapter-3 simulator on the benchmark cloth: "the maximum
/// wrinkle length in simulation is 600 units (the length of the cloth's diagonal)" (3.7.2), and
/// the benchmark cloth (scenes/materials/cotton.yaml) is 0.5 x 0.4 m: sqrt(0.5^2 + 0.4^2) / 600
/// = 1.067 mm. Converts the thesis's unit constants (docs/perception.md, "Thesis constants").
inline constexpr double kThesisUnit = 0.64031242374328487 / 600;

/// A ridge point with its two wrinkle-contour points on either side along the direction of
/// maximal curvature (thesis Def. 3, Alg. 5, Fig. 3.5).
struct Triplet {
  Eigen::Vector2d ridge_px = Eigen::Vector2d::Zero();      ///< pixel position of the ridge point
  Eigen::Vector2d contour_a_px = Eigen::Vector2d::Zero();  ///< pixel position, one side
  Eigen::Vector2d contour_b_px = Eigen::Vector2d::Zero();  ///< pixel position, other side
  Eigen::Vector3d ridge = Eigen::Vector3d::Zero();         ///< camera frame [m]
  Eigen::Vector3d contour_a = Eigen::Vector3d::Zero();     ///< camera frame [m]
  Eigen::Vector3d contour_b = Eigen::Vector3d::Zero();     ///< camera frame [m]
  double height = 0;  ///< [m] of the embedded triangle: 2 x area / |contour_a - contour_b|
  double width = 0;   ///< [m] |contour_a - contour_b|
  /// [m] length of the surface path contour_a -> ridge -> contour_b along the search line (the
  /// geodesic across a locally straight wrinkle; used by thesis Eq. 4.7). 0 if not measured.
  double geodesic = 0;
};

/// One detected wrinkle.
struct Wrinkle {
  std::vector<Eigen::Vector2d> polyline_px;  ///< ridge curve (fitted polynomial, sampled) [px]
  std::vector<Eigen::Vector3d> polyline;     ///< the same in the camera frame [m]
  Eigen::Vector2d end_a_px = Eigen::Vector2d::Zero(), end_b_px = Eigen::Vector2d::Zero();
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();
  Eigen::Vector2d direction_px = Eigen::Vector2d::UnitX();  ///< unit principal direction (image)
  double length = 0;        ///< [m] along the polyline in 3D
  double mean_width = 0;    ///< [m] mean triplet width (thesis Eq. 4.3); 0 if no triplets
  double mean_height = 0;   ///< [m] mean triplet height (Eq. 4.3); 0 if no triplets
  double score = 0;         ///< thesis Eq. 3.9: ln(length [mm] x mean height [mm])
  double volume = 0;        ///< [m^3] thesis Eq. 4.6 (clustering: length x width x height)
  double flattening_distance = 0;  ///< [m] thesis Eq. 4.7 (x Coeff_spring)
  int pixel_count = 0;      ///< ridge pixels (geometry) or cluster pixels (clustering)
  double fit_rmse_px = 0;   ///< [px] RMSE of the Eq. 4.1 polynomial fit (geometry only)
  std::vector<Triplet> triplets;
};

/// A grasp candidate derived from a triplet (thesis 4.4.4, 4.5.1).
struct GraspCandidate {
  Eigen::Vector2d px = Eigen::Vector2d::Zero();       ///< pixel position
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< camera frame [m]
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   ///< unit surface normal (camera frame)
  double gripper_rotation = 0;  ///< [rad] about the normal, from the local principal direction
  double height = 0;            ///< [m] triplet height
  double width = 0;             ///< [m] triplet width
  double flatness = 0;          ///< h / w (thesis 4.5)
  int wrinkle_index = -1;       ///< index into the parse's wrinkles
  int height_rank = -1;         ///< 0 = best under the height-priority ranking
  int flatness_rank = -1;       ///< 0 = best under the flatness-priority ranking
};

}  // namespace cb::perception
