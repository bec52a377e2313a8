#pragma once
// Hand-eye calibration (thesis 2.1.4: the head's frame in the robot's): the camera's pose from
// pairs of robot poses and views of a calibration target, through OpenCV's calibrateHandEye.
// Calibration order on a real cell: the stereo head first, then hand-eye (docs/stereo.md).

#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace cb::perception::stereo {

enum class HandEyeSetup {
  kEyeToHand,  ///< the camera is fixed (the CloPeMa head) and the target is held by the gripper
  kEyeInHand,  ///< the camera rides on the gripper and the target is fixed
};

/// One station: where the gripper was (gripper frame in the robot base frame) and where the
/// target was seen (target frame in the camera frame). Metres.
struct HandEyeStation {
  Eigen::Isometry3d base_T_gripper = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d camera_T_target = Eigen::Isometry3d::Identity();
};

struct HandEyeResult {
  /// kEyeToHand: the camera in the base frame (base_T_camera); kEyeInHand: the camera in the
  /// gripper frame (gripper_T_camera).
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  /// Consistency over the stations: spread of the implied target pose (the target in the
  /// gripper frame for kEyeToHand, in the base frame for kEyeInHand), mean distance [m] and
  /// mean angle [rad] from their average.
  double residual_m = 0, residual_rad = 0;
};

/// Solves AX = XB (OpenCV CALIB_HAND_EYE_PARK). Throws cb::Error for fewer than 3 stations,
/// non-finite or non-rigid poses, or stations without enough rotation between them.
HandEyeResult CalibrateHandEye(const std::vector<HandEyeStation>& stations, HandEyeSetup setup);

}  // namespace cb::perception::stereo
