#pragma once
// Collision checks of the cell on the URDF's primitive shapes (as capsules): arm-arm and
// arm-table (the table top slab of cell/camera_model.h's world: z <= 0 over the table area).

#include <string>

#include "robot/robot_model.h"

namespace cb::robot {

struct CollisionOptions {
  double clearance = 0.005;  ///< [m] shapes closer than this count as colliding
  /// Gripper fingertips may touch the table top (thesis Fig. 4.7 touch-table pose): they are
  /// allowed down to this height of tool0 above the table [m].
  double fingertip_min_height = 0.0;
  double table_size_x = 1.6, table_size_y = 1.2;  ///< [m] as sim's ClothWorldOptions
  bool IsValid(std::string* why) const;
};

/// Distance between the surfaces of two capsules [m] (negative when they overlap).
double CapsuleDistance(const Capsule& x, const Capsule& y);

/// Whether the arms at `q` (one ArmJoints per arm) collide with each other or with the table;
/// `why` says which links ("left link_u vs right gripper", "right link_b vs table").
bool InCollision(const RobotModel& model, const std::vector<ArmJoints>& q,
                 const CollisionOptions& options = {}, std::string* why = nullptr);

}  // namespace cb::robot
