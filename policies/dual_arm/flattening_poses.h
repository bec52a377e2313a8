#pragma once
// The seven poses of one arm's flattening action (thesis Fig. 4.7): plan, touch-table, grasping,
// pulling, put-on-table, free-garment, leave-table, with the gripper open at the plan pose,
// closed after the grasping pose and open again after the put-on-table pose.
//
// Geometry (all positions are tool0, the point between the fingertips, robot/robot_model.h):
//   g = grasping direction (table plane, from outside into the cloth), f = pulling direction,
//   p = grasp point on the contour, h = tool0 height at the table (touch_height plus the lean's
//   drop of the lowest fingertip edge, see below), ez = world up.
//   touch-table  p - touch_outside g            at height h (fingertips just above the table)
//   grasping     p + grasp_inset g              at height h (fingers over the edge along g)
//   plan         touch-table - plan_distance a  (a = approach axis)
//   pulling      grasping + d f + lift ez       (d = Eq. 4.7 distance x pull_gain)
//   put-on-table grasping + d f                 at height h (the garment back on the table)
//   free-garment put-on-table + free_distance f (the fingers slide out of the edge)
//   leave-table  free-garment + leave_height ez
// so grasping, pulling, put-on-table, free-garment and leave-table lie in the vertical plane
// through the grasp along f, as the caption of Fig. 4.7 says. The orientation is the grasp's
// throughout: the fingers close along g (tool x = g, horizontal) and the approach axis leans
// sideways by `lean` about g, its wrist towards the arm's own base: tool z = -cos(lean) ez -
// sin(lean) b, b = the unit table direction perpendicular to g on the base's side. Why leaning
// (Fig. 4.7 draws a tilted gripper): with a vertical gripper the wrist sits straight above
// tool0, so two grasps closer than the wrists' width (~25 cm for the MA1400's B-axis housings)
// always collide and Alg. 7's direction offsets, which turn the gripper about its own axis,
// cannot move the wrists apart; leaning each wrist towards its own base moves them apart
// (tool0 to the wrist is ~0.32 m along the tool axis) and makes Alg. 7's rotations swing them.
#include <Eigen/Geometry>
#include <array>
#include <string>

#include "policies/dual_arm/wrinkle_geometry.h"
#include "robot/trajectory.h"

namespace cb::policies {

/// The fraction of a Gaussian ridge's arc-length excess (arc length minus chord across its
/// cross-section) that lies between its inflection points at +-sigma, in the small-slope limit:
/// int_{-1}^{1} u^2 e^{-u^2} du / int u^2 e^{-u^2} du = erf(1) - 2 / (e sqrt(pi)) = 0.4276.
double GaussianExcessWithinSigma();

/// Pre-defined parameters of the flattening motion (thesis Fig. 4.7 shows them without values;
/// ours are chosen for the 2 cm wide, 5 cm long fingers of robot_model.h).
struct FlatteningPoseOptions {
  /// [rad] sideways lean of the approach axis about g, wrist towards the arm's base (above).
  /// 20 deg: the largest lean in 5 deg steps at which the band of resting cloth held between
  /// the leaning fingers still spans the node spacing of every cloth we simulate (the towel's
  /// 9.57 mm grid is the widest; cotton 9.43 mm, garment lattices 8.7 mm between rows): nodes h
  /// below tool0 are held (sim/robot/gripper.h: |y| <= 1.5 cm, z <= 0 in the leaning tool
  /// frame) over (1.5 cm - h / sin(lean)) / cos(lean) across g, which is 10.0 mm at 20 deg
  /// (tool0 at 3.4 mm, a single layer's nodes at 1.5 mm, h = 1.9 mm) and 9.43 mm at 25 deg,
  /// where 18 of 198 towel grasps missed. The two arms' tool axes then lean 40 deg apart.
  double lean = 20.0 * 3.14159265358979323846 / 180.0;
  double plan_distance = 0.10;  ///< [m] plan pose back along the approach axis from touch-table
  /// [m] the fingertips' lowest edge above the table at touch-table, grasp and put (tool0 is
  /// higher by finger_width / 2 x sin(lean)): 0, the fingers touch the table ("touch-table"),
  /// within the cell's 0.5 mm tolerance (sim/robot/sim_arms.h). With the 20 deg lean tool0 is
  /// then 3.4 mm up, 1.9 mm above a resting single layer's nodes (half its 3 mm thickness).
  double touch_height = 0.0;
  double touch_outside = 0.02;  ///< [m] touch-table pose outside the contour
  double grasp_inset = 0.015;   ///< [m] grasping pose inside the contour (fingers over the edge)
                                ///< (1.5 cm: the detected contour is the outermost cloth pixel)
  double lift = 0.02;           ///< [m] the pulled edge is lifted this much while pulling
  double free_distance = 0.03;  ///< [m] slide out along the pulling direction after opening
  double leave_height = 0.10;   ///< [m] rise from the free-garment pose
  /// Multiplies the Eq. 4.7 distance. Eq. 4.7 measures G - E between a triplet's two contour
  /// points, and ours sit at the cross-section's inflection points (+-sigma of a Gaussian ridge,
  /// test WrinklesE2E.FlatteningDistanceMatchesTheArcLengthExcess), which hold only
  /// GaussianExcessWithinSigma() = 42.8 % of the ridge's excess length; the rest lies in its
  /// flanks. A pull by the thesis's distance (gain 1) therefore flattens about half a wrinkle
  /// (benchmark8: 1.05 cm pulls left 0.54 cm). The default covers the whole cross-section:
  /// 1 / 0.428 = 2.34, with Coeff_spring 1.10 kept inside Eq. 4.7 (docs/policies.md).
  double pull_gain = 1.0 / GaussianExcessWithinSigma();
  bool IsValid(std::string* why) const;
};

/// Names of the seven poses in order ("plan", "touch_table", "grasp", "pull", "put_on_table",
/// "free_garment", "leave_table").
const std::array<const char*, 7>& FlatteningPoseNames();

/// world_T_tool0 for the grasp orientation: fingers closing along g (unit, table plane), the
/// approach axis leaning by `lean` about g with the wrist towards `base_xy` (world, the arm's
/// base; a base on the line through `position` along g leans towards -x for position x < 0).
Eigen::Isometry3d GraspOrientation(const Eigen::Vector2d& g, double lean,
                                   const Eigen::Vector2d& base_xy, const Eigen::Vector3d& position);

/// The seven poses of one arm with their gripper commands: open at plan, close at grasp, open at
/// put-on-table, none elsewhere. `base_xy` is the arm's base (robot::RobotModel::BasePose),
/// `gripper` its fingers (for the lean's drop of the fingertips); `direction_offset` [rad]
/// rotates g about the vertical (Alg. 7).
std::array<robot::ToolWaypoint, 7> FlatteningPoses(const FlatteningParameters& params,
                                                   const FlatteningPoseOptions& options,
                                                   const robot::GripperGeometry& gripper,
                                                   const Eigen::Vector2d& base_xy,
                                                   double direction_offset = 0.0);

}  // namespace cb::policies
