#pragma once
// The seven poses of one arm's flattening action (thesis Fig. 4.7): plan, touch-table, grasping,
// pulling, put-on-table, free-garment, leave-table, with the gripper open at the plan pose,
// closed after the grasping pose and open again after the put-on-table pose.
//
// Geometry (all positions are tool0, the point between the fingertips, robot/robot_model.h):
//   g = grasping direction (table plane, from outside into the cloth), f = pulling direction,
//   p = grasp point on the contour, h = touch_height, ez = world up.
//   touch-table  p - touch_outside g            at height h (fingertips just above the table)
//   grasping     p + grasp_inset g              at height h (slid under the edge along g)
//   plan         touch-table - plan_distance a  (a = approach axis, tilted down along g)
//   pulling      grasping + d f + lift ez       (d = Eq. 4.7 distance x pull_gain)
//   put-on-table grasping + d f                 at height h (the garment back on the table)
//   free-garment put-on-table + free_distance f (the fingers slide out of the edge)
//   leave-table  free-garment + leave_height ez
// so plan, touch-table and grasping lie in the vertical plane through p along g, and grasping,
// pulling, put-on-table, free-garment and leave-table in the vertical plane through the grasp
// along f, as the caption of Fig. 4.7 says. The orientation is the grasp's throughout: tool z
// (approach) = sin(tilt) g - cos(tilt) ez, tool x (closing) = cos(tilt) g + sin(tilt) ez.

#include <Eigen/Geometry>
#include <array>
#include <string>

#include "policies/dual_arm/wrinkle_geometry.h"
#include "robot/trajectory.h"

namespace cb::policies {

/// Pre-defined parameters of the flattening motion (thesis Fig. 4.7 shows them without values;
/// ours are chosen for the 2 cm wide, 5 cm long fingers of robot_model.h).
struct FlatteningPoseOptions {
  /// [rad] angle of the approach axis from the vertical. Fig. 4.7 draws a tilted gripper; we
  /// default to 0 (vertical), because with the fingers closing in the vertical plane along g
  /// (tool x) a tilt puts the lower fingertip below the table top (0.5 mm tolerance,
  /// sim/robot/sim_arms.h) unless tool0 is raised above the cloth, and the simulated gripper
  /// holds only the nodes between the fingers (sim/robot/gripper.h): at 20-45 deg the held band
  /// is ~8 mm wide, less than the cloth's 9.4 mm node spacing, so grasps would miss. Vertical,
  /// the band between the fingers is 5 cm x 3 cm at the table.
  double tilt = 0.0;
  double plan_distance = 0.10;  ///< [m] plan pose back along the approach axis from touch-table
  /// [m] tool0 above the table at touch-table, grasp and put: 1 mm, below the resting cloth's
  /// mid-plane (half its 3 mm thickness) so the nodes are between the fingers.
  double touch_height = 0.001;
  double touch_outside = 0.02;  ///< [m] touch-table pose outside the contour
  double grasp_inset = 0.015;   ///< [m] grasping pose inside the contour (fingers over the edge)
                                ///< (1.5 cm: the detected contour is the outermost cloth pixel)
  double lift = 0.02;           ///< [m] the pulled edge is lifted this much while pulling
  double free_distance = 0.03;  ///< [m] slide out along the pulling direction after opening
  double leave_height = 0.10;   ///< [m] rise from the free-garment pose
  /// Multiplies the Eq. 4.7 distance (1 = the thesis's pull).
  double pull_gain = 1.0;
  bool IsValid(std::string* why) const;
};

/// Names of the seven poses in order ("plan", "touch_table", "grasp", "pull", "put_on_table",
/// "free_garment", "leave_table").
const std::array<const char*, 7>& FlatteningPoseNames();

/// world_T_tool0 for the grasp orientation along g (unit, table plane) with the given tilt.
Eigen::Isometry3d GraspOrientation(const Eigen::Vector2d& g, double tilt,
                                   const Eigen::Vector3d& position);

/// The seven poses of one arm with their gripper commands: open at plan, close at grasp, open at
/// put-on-table, none elsewhere. `direction_offset` [rad] rotates g about the vertical (Alg. 7).
std::array<robot::ToolWaypoint, 7> FlatteningPoses(const FlatteningParameters& params,
                                                   const FlatteningPoseOptions& options,
                                                   double direction_offset = 0.0);

}  // namespace cb::policies
