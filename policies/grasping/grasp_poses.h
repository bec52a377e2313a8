#pragma once
// Grasp poses from a grasp candidate (thesis 4.5.1, "Grasping Parameter Estimation"): the
// before-grasping pose above the grasping point along the surface normal, and the
// after-grasping pose, "the lowest position the gripper should reach without colliding with the
// surface of the garment". Pure geometry: no robot model, no planner.
//
// Frames: candidates are in the camera frame (perception/types.h) and are carried to the world
// frame through frame.camera.world_T_camera. tool0 (robot/robot_model.h) sits between the
// fingertips, its z axis points out of the gripper (the approach direction) and its x axis is
// the fingers' closing direction.
//
// The after-grasp rule (docs/policies.md, "Grasping"): the triplet is read as a triangle of
// height h (ridge above the chord of its two contour points) and width w. Fingers opened to
// `opening` straddle the ridge at +-opening/2; on the triangle's flanks the surface there lies
// h * min(1, opening / w) below the ridge. tool0 (the fingertips) goes that far below the ridge
// point along -normal: to the wrinkle's base when the fold fits between the fingers, to where
// the fingertips meet the flanks when it is wider. No corner of the fingertips goes below
// `min_tool_height` above the table (a tilted gripper's outer tip corners are lower than tool0;
// the descent is shortened along the normal until they clear it). A candidate whose ridge is
// too low for that (descent < 0) does not fit: `fits` is false.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "cell/camera_model.h"
#include "perception/types.h"

namespace cb::policies {

/// Options of ComputeGraspPoses.
struct GraspPoseOptions {
  /// [m] before-grasp pose above the grasping point along its normal (thesis 4.5.1 gives no
  /// number; 10 cm clears the highest folds of a dropped garment, about 5-8 cm).
  double approach_distance = 0.10;
  /// [m] finger opening when descending: the two-finger gripper's 5 cm (thesis 6.5.2,
  /// robot/robot_model.h GripperGeometry::max_opening).
  double opening = 0.05;
  /// [m] finger thickness along tool0 x and width along y (GripperGeometry of
  /// robot/robot_model.h; PlanGrasp copies the robot model's values): the tip corners lie at
  /// x = +-(opening / 2 + finger_thickness), y = +-finger_width / 2 in the tip plane.
  double finger_thickness = 0.008;
  double finger_width = 0.02;
  /// [m] lowest height of any fingertip corner above the table top: 2 mm keeps the tips off
  /// the table's contact margin while reaching a fold's base.
  double min_tool_height = 0.002;
  /// [m] smallest descent below the ridge point: a candidate with a vanishing triplet height
  /// still gets the fingertips 5 mm into the fold (a quarter of a finger's 2 cm width).
  double min_depth = 0.005;
  /// Normals whose world z is below this are taken as straight up (+z): a normal tilted more
  /// than ~60 deg from vertical on a garment lying on a table is a depth-edge artefact, and an
  /// approach from the side would sweep the gripper through the cloth. cos(60 deg) = 0.5.
  double min_normal_z = 0.5;

  bool IsValid(std::string* why) const;
};

/// The two poses of one grasp and the quantities they were made of (world frame).
struct GraspPoses {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();     ///< [m] grasping point (the ridge point)
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   ///< unit surface normal used (world)
  Eigen::Vector3d closing = Eigen::Vector3d::UnitX();  ///< unit closing direction (tool0 x)
  bool normal_replaced = false;  ///< the measured normal was too tilted: +z was used
  double depth = 0;              ///< [m] descent of tool0 below the ridge point along -normal
  /// False when even with no descent a fingertip corner would be below min_tool_height (the
  /// gripper is tilted over a ridge too close to the table); the poses are then not usable.
  bool fits = true;
  /// [m] lowest fingertip corner of the after pose above the table (world z).
  double lowest_tip = 0;
  Eigen::Isometry3d before = Eigen::Isometry3d::Identity();  ///< world_T_tool0 before grasping
  Eigen::Isometry3d after = Eigen::Isometry3d::Identity();   ///< world_T_tool0 after grasping
};

/// world_R_tool0 for a gripper approaching along -normal with the fingers closing along the
/// tangent direction `closing` (made orthogonal to the normal first): columns x = closing,
/// y = z x x, z = -normal. `normal` and `closing` must not be parallel.
Eigen::Matrix3d ToolRotation(const Eigen::Vector3d& normal, const Eigen::Vector3d& closing);

/// The unit closing direction, in the camera frame, of a candidate's gripper_rotation: the
/// angle about the normal from the camera x axis projected on the tangent plane (the convention
/// of perception::ComputeGraspCandidates): cos(a) e1 + sin(a) (n x e1).
Eigen::Vector3d ClosingDirectionCamera(const perception::GraspCandidate& candidate);

/// The eight tip corners of the open fingers (tool0 frame, z = 0) for `options`.
std::vector<Eigen::Vector3d> FingertipCornersTool(const GraspPoseOptions& options);

/// The before- and after-grasp poses of a candidate seen by `camera` (see the file comment).
/// Throws cb::Error for invalid options or a candidate with non-finite numbers.
GraspPoses ComputeGraspPoses(const perception::GraspCandidate& candidate, const CameraModel& camera,
                             const GraspPoseOptions& options = {});

}  // namespace cb::policies
