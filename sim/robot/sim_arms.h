#pragma once
// The URDF arms and their grippers in the simulated cell: joint state, gripper opening, held
// cloth and touch, and the execution of RobotMotionAction on a ClothWorld (validated first:
// a refused motion changes nothing). docs/simulation.md, "Arms and grippers".
//
// The arms are kinematic: they follow the joint trajectory exactly and touch the cloth only
// through the grasp (held nodes follow tool0 rigidly). There is no other cloth-arm contact.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "cell/action.h"
#include "cell/cell.h"
#include "cell/outcome.h"
#include "robot/collision.h"
#include "robot/robot_model.h"
#include "sim/cloth_world.h"
#include "sim/render/triangle_mesh.h"
#include "sim/robot/gripper.h"

namespace cb::sim {

/// Options of the simulated arms (the URDF path is SimCellOptions::urdf).
struct SimRobotOptions {
  GripperSimOptions gripper;
  /// Arm-arm and arm-table checks of a motion. The table size is overwritten with the cloth
  /// world's (ClothWorldOptions::table_size_x/y) so that both agree. The fingertips may touch
  /// the table: they may reach table_tolerance below it (see below).
  robot::CollisionOptions collision = [] {
    robot::CollisionOptions c;
    c.clearance = 0.005;
    c.fingertip_min_height = -5e-4;
    return c;
  }();
  /// [rad] the first waypoint must equal the arm's current joints this closely (cell/action.h).
  double start_tolerance = 1e-6;
  /// [m] how far below the table top a fingertip corner may be planned: the IK position
  /// tolerance (0.1 mm, robot/ik.h) plus a 1 mrad orientation error over the fingertips'
  /// ~3.3 cm half span (0.03 mm), rounded up to 0.5 mm. Deeper is a planned collision.
  double table_tolerance = 5e-4;
  /// Draw the arms in the virtual camera's depth (label kRobot, not in the cloth mask).
  bool render = true;
  /// [m/s] While no gripper holds cloth and every node is slower than this, the cloth is not
  /// stepped (its clock still advances): arms do not touch the cloth except by the hold
  /// (docs/simulation.md), so a resting cloth stays as it is while an arm moves through free
  /// space. 0 = always step. The grasp suite uses 1 mm/s (a fifth of the 5 mm/s rest criterion,
  /// so a cloth that is still creeping is stepped); the default keeps the exact stepping that
  /// the committed dual-arm results were made with.
  double freeze_speed = 0.0;
  bool IsValid(std::string* why) const;
};

/// The arms of a simulated cell. Hand i of the ClothWorld is arm i's gripper.
class SimArms {
 public:
  /// Arms at their home configurations, grippers open (max_opening), nothing held. Throws
  /// cb::Error for invalid options or a model with more arms than ClothWorld::kMaxHands.
  SimArms(robot::RobotModel model, const SimRobotOptions& options,
          const ClothWorldOptions& world_options);

  const robot::RobotModel& model() const { return model_; }
  const SimRobotOptions& options() const { return options_; }
  int ArmCount() const { return static_cast<int>(arms_.size()); }

  /// Joints, openings and touch signals (Cell::Robot()).
  RobotState State() const;
  /// Per-arm touch signals (Outcome::touch).
  std::vector<bool> Touch() const;
  /// world_T_tool0 of arm `arm` now.
  Eigen::Isometry3d Tool0(int arm) const;
  /// Offsets of arm `arm`'s held nodes in its tool0 frame, in the order of
  /// ClothWorld::HeldNodes(arm), fixed when the gripper closed.
  const std::vector<Eigen::Vector3d>& HeldOffsets(int arm) const;
  /// True while any gripper holds cloth.
  bool Holding() const;

  /// Checks the motion against the current state without changing anything: arm indices, start
  /// configurations, joint and velocity limits, fingertips below the table and arm-arm /
  /// arm-table collisions at every waypoint and every simulation step of the common time line
  /// (`dt` apart). `why` names the arm, waypoint or time and the problem.
  bool Validate(const RobotMotionAction& motion, double dt, std::string* why) const;

  /// Validates, then simulates the motion on `world` at its fixed step: the joints move
  /// linearly in time between waypoints, held nodes follow tool0 rigidly, gripper commands act
  /// when their waypoint is reached; then `hold_time` still, then (settle_after) the cloth
  /// settles by `settle`. Refused: nothing changed. Health failure: kFailed with the reason.
  Outcome Execute(ClothWorld* world, const RobotMotionAction& motion, const SettleOptions& settle);

  /// Places arm `arm` at `q` without simulating (scene and test setup: a simulator may do what
  /// a real cell cannot), gripper open, releasing what it held. Throws cb::Error for an arm out
  /// of range or joints outside the limits (collisions are not checked).
  void Place(ClothWorld* world, int arm, const ArmJoints& q);

  /// Forgets holds that `world` no longer has (after ClothWorld::SetState or Release, which
  /// release every hand): touch false, opening unchanged.
  void Sync(const ClothWorld& world);

  /// The arms (and fixed parts) as one kRobot mesh; shapes containing `camera_centre` (grown by
  /// `camera_margin` [m]) are left out (see RobotMesh).
  TriangleMesh Mesh(const Eigen::Vector3d& camera_centre, double camera_margin) const;

 private:
  struct Arm {
    ArmJoints q{};
    double opening = 0;
    bool touch = false;
    std::vector<Eigen::Vector3d> offsets;  // held nodes in tool0, order of HeldNodes(arm)
    std::vector<int> nodes;                // the node of each offset
  };
  // Drops the offsets of nodes that slipped out of a friction-limited grip (the world keeps the
  // order of the rest); with fewer than min_touch_nodes left the hand lets go of the rest.
  void DropSlipped(ClothWorld* world);
  void Close(ClothWorld* world, int arm);
  void Open(ClothWorld* world, int arm);
  void Apply(ClothWorld* world, int arm, GripperCommand command);
  bool CheckSample(const std::vector<ArmJoints>& q, const std::string& where,
                   std::string* why) const;

  robot::RobotModel model_;
  SimRobotOptions options_;
  std::vector<Arm> arms_;
};

/// The joints of `trajectory` at time `t` [s]: linear between waypoints, the first before the
/// start and exactly the last waypoint's from its time on.
ArmJoints JointsAt(const ArmTrajectory& trajectory, double t);

}  // namespace cb::sim
