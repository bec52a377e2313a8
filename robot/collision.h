#pragma once
// Collision checks of the cell on the URDF's primitive shapes: arm-arm and arm-self on their
// bounding capsules, then, for the pairs the capsules cannot separate, on the shapes' boxes
// (exact for boxes, cylinders by their bounding boxes: a capsule over-reaches a short wide
// cylinder such as the MA1400's B-axis housing by its radius at each end, ~2x its length);
// arm-table on the boxes against the slab under the table top of cell/camera_model.h's world
// (z <= 0 over the table area). Every test is conservative: it never misses a collision.
// docs/robot.md describes the model.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "robot/robot_model.h"

namespace cb::robot {

/// Options of InCollision (and of the planners' collision checks).
/// A box of the workspace no part of an arm may enter (the stereo head's housing, a wall, a
/// fixture), axis-aligned in the world frame.
struct KeepOutBox {
  std::string name;          ///< for messages ("head")
  Eigen::Vector3d min{0, 0, 0}, max{0, 0, 0};  ///< [m] corners, min < max on every axis
};

struct CollisionOptions {
  /// [m] shapes closer than this count as colliding (our margin for the capsule bounds' and
  /// the IK's errors; not from the thesis)
  double clearance = 0.005;
  /// Gripper fingertips may touch the table top (thesis Fig. 4.7 touch-table pose): every
  /// corner of the finger boxes and tool0 may come down to this height above the table [m]
  /// (a tilted gripper's outer corners sit below tool0: lift it by their dip, docs/robot.md).
  double fingertip_min_height = 0.0;
  double table_size_x = 1.6, table_size_y = 1.2;  ///< [m] as sim's ClothWorldOptions
  /// Keep-out boxes: every link, gripper and finger (the pedestals excepted) stays `clearance`
  /// away from each (the hardware cell's YAML `hardware.keep_out`; none by default).
  std::vector<KeepOutBox> keep_out;
  /// False, with the reason in `why`, for a negative clearance, a non-positive table size or
  /// a keep-out box that is empty or not finite.
  bool IsValid(std::string* why) const;
};

/// Whether the boxes of two primitives (boxes exact, cylinders and spheres by their bounding
/// boxes), each grown by clearance / 2 on every side, overlap: false means the shapes are at
/// least `clearance` apart along some axis.
bool BoxesWithin(const VisualShape& a, const VisualShape& b, double clearance);

/// Distance between the surfaces of two capsules [m] (negative when they overlap).
double CapsuleDistance(const Capsule& x, const Capsule& y);

/// Whether the arms at `q` (one ArmJoints per arm) collide with each other, themselves or the
/// table; `why` says which links ("left link_u vs right gripper", "right link_b vs table",
/// "left finger_1 below the fingertip height 0 m over the table"). Bad input (wrong number of
/// configurations, NaN joints, invalid options) counts as a collision with the reason.
bool InCollision(const RobotModel& model, const std::vector<ArmJoints>& q,
                 const CollisionOptions& options = {}, std::string* why = nullptr);

}  // namespace cb::robot
