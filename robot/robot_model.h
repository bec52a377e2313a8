#pragma once
// The dual-arm cell's kinematic model (thesis 2.1.2: two Yaskawa Motoman MA1400 arms beside the
// table, a stereo head above it, a two-finger gripper per arm), loaded from urdf/clopema.urdf
// with urdfdom. No Bullet here: the planner (policies/) and the simulator (sim/) share it.
//
// Frames: the world frame of cell/camera_model.h (z up, table top z = 0, origin at the table
// centre). Arm 0 is the robot's left arm, arm 1 its right (docs/robot.md shows the layout).
// tool0 of each arm sits between the fingertips: its z axis points out of the gripper (the
// approach direction), its x axis is the fingers' closing direction.

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "cell/action.h"

namespace cb::robot {

/// Limits of one joint (from the URDF's <limit>): position [rad], velocity [rad/s], effort [N m].
struct JointLimit {
  double lower = 0, upper = 0, velocity = 0, effort = 0;
};

/// A collision primitive attached to a link: a capsule (segment a-b with a radius).
/// Boxes and cylinders of the URDF are bounded by capsules for the checks.
struct Capsule {
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();  ///< [m] world
  double radius = 0;                                                         ///< [m]
  std::string link;  ///< the URDF link it bounds ("left_link_u"), for collision reports
};

/// The two-finger gripper (thesis 2.1.2; opening at most 5 cm, thesis 6.5.2).
struct GripperGeometry {
  double max_opening = 0.05;        ///< [m] between the fingers' inner faces
  double finger_length = 0.05;      ///< [m] along tool0 z, ending at the tip (tool0 origin)
  double finger_width = 0.02;       ///< [m] along tool0 y
  double finger_thickness = 0.008;  ///< [m] along tool0 x
};

/// A visual primitive of the URDF (what the virtual camera renders), posed in the world.
struct VisualShape {
  enum class Type { kBox, kCylinder, kSphere } type = Type::kBox;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< box: full extents; cylinder: (r, r, len);
                                                   ///< sphere: (r, r, r) [m]
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< world_T_shape (cylinder along z)
  std::string link;  ///< the URDF link it belongs to ("left_gripper", "head")
};

/// One arm: a serial chain of six revolute joints from its base link to tool0.
struct ArmModel {
  std::string name;                      ///< "left" or "right"
  std::vector<std::string> joint_names;  ///< six, base to tip
  std::vector<JointLimit> limits;        ///< six
  ArmJoints home{};                      ///< [rad] out of the camera's view, collision free
                                         ///< (docs/robot.md: S = +-90 deg outwards, B = 90 deg)
  std::vector<std::string> link_names;   ///< LinkPoses' order: base, six links, gripper, tool0
};

/// The cell. Const after loading (model/data split: joint values are passed in); cheap to copy
/// (shared immutable data) and safe to share between threads. A default-constructed model is
/// empty (ArmCount() == 0; the other accessors throw cb::Error).
class RobotModel {
 public:
  /// Parses the URDF with urdfdom and extracts the two arms. Throws cb::Error naming the file
  /// and the element ("urdf/clopema.urdf: joint 'left_joint_b': missing <limit>") for a
  /// malformed file, a missing mesh or a chain that is not six revolute joints.
  static RobotModel LoadUrdf(const std::string& path);
  /// The committed cell description: urdf/clopema.urdf of the data folder (cell/data_dir.h).
  static RobotModel LoadDefault();

  /// Number of arms (2 for the committed cell; 0 when default-constructed).
  int ArmCount() const;
  /// Arm i (0 = left, 1 = right): names, limits, home. Throws cb::Error for a bad index.
  const ArmModel& arm(int i) const;
  /// The gripper's dimensions (read from the left gripper's first finger in the URDF).
  const GripperGeometry& gripper() const;
  /// world_T_head: the camera head frame of the URDF (the virtual camera sits there).
  Eigen::Isometry3d HeadPose() const;

  /// world_T_base: the arm's base link (its mounting on the pedestal).
  Eigen::Isometry3d BasePose(int arm) const;
  /// world_T_tool0 of an arm at joints q.
  Eigen::Isometry3d ForwardKinematics(int arm, const ArmJoints& q) const;
  /// Geometric Jacobian of tool0 at q in the world frame (rows: linear velocity, then angular
  /// velocity; columns: the six joints); `tool` receives world_T_tool0 when given.
  Eigen::Matrix<double, 6, 6> Jacobian(int arm, const ArmJoints& q,
                                       Eigen::Isometry3d* tool = nullptr) const;
  /// world_T_link for every link of the arm's chain (base, six moving links, gripper, tool0).
  std::vector<Eigen::Isometry3d> LinkPoses(int arm, const ArmJoints& q) const;
  /// Collision capsules of the arm (base link, six links, gripper, fingers at full opening) at
  /// q, in the world frame; each bounds one URDF collision primitive.
  std::vector<Capsule> CollisionCapsules(int arm, const ArmJoints& q) const;
  /// The URDF collision primitives themselves (same links and order as CollisionCapsules),
  /// posed in the world frame; the table check uses these exact boxes and cylinders.
  std::vector<VisualShape> CollisionShapes(int arm, const ArmJoints& q) const;
  /// Visual primitives of the arm (links and gripper, fingers at `opening` [m]) at q, world frame.
  std::vector<VisualShape> VisualShapes(int arm, const ArmJoints& q, double opening) const;
  /// Visual primitives of the fixed parts (pedestals, head), world frame.
  std::vector<VisualShape> FixedVisualShapes() const;
  /// Whether every joint is within its limits; `why` names the first that is not.
  bool WithinLimits(int arm, const ArmJoints& q, std::string* why = nullptr) const;

 private:
  struct Data;
  std::shared_ptr<const Data> data_;
};

}  // namespace cb::robot
