#pragma once
// SimCell: the simulated manipulation cell (cb::Cell over a ClothWorld and a virtual depth
// camera). No Bullet or OSMesa type appears here: the world and the renderer are pimpls.

#include <cstdint>
#include <memory>
#include <string>

#include "cell/cell.h"
#include "cell/cell_spec.h"
#include "sim/actions.h"
#include "sim/cloth_world.h"
#include "sim/render/depth_renderer.h"
#include "sim/robot/sim_arms.h"
#include "sim/sensors/stereo_head.h"
#include "sim/sensors/xtion.h"
#include "sim/snapshot.h"

namespace cb::sim {

/// Options of the simulated cell.
struct SimCellOptions {
  ClothWorldOptions world;
  ActionOptions action;
  CameraModel camera = CameraModel::DefaultOverhead();  ///< thesis 3.3: perpendicular to table
  /// kFollowCloth: before each capture the camera moves sideways over the cloth's bounding-box
  /// centre (height, orientation, intrinsics of `camera` kept; cell/camera_model.h).
  CameraFraming framing = CameraFraming::kFixed;
  DepthRendererOptions render;
  /// The depth sensor (docs/sensors.md): kIdeal = the renderer's exact depth (bit for bit as
  /// before sensors could be chosen); kXtion = the renderer wrapped by XtionSensor with `xtion`
  /// and `sensor_seed`; kStereoHead = StereoHeadSensor with `stereo`, the head's centre at
  /// `camera`'s pose (its intrinsics are the head's own; frames carry the left camera).
  SensorKind sensor = SensorKind::kIdeal;
  std::uint64_t sensor_seed = 0;
  /// Frames carry the simulator's cloth mask; false: they carry none, as a real cell's (the
  /// comparison of docs/hardware.md "The emulated cell", and depth-only segmentation studies).
  bool simulator_mask = true;
  XtionOptions xtion;
  StereoHeadOptions stereo;
  /// URDF of the cell's arms (e.g. urdf/clopema.urdf, docs/robot.md). Empty: no arms, the
  /// pull-only cell of the flattening benchmark (bit for bit as before the arms existed).
  std::string urdf;
  /// Gripper model, motion checks and rendering of the arms (used when `urdf` is set).
  SimRobotOptions robot;
  bool IsValid(std::string* why) const;
};

/// The simulated cell. Its sensor renders the cloth and table (and the arms, when there are
/// any) through `options.camera`; the OSMesa context is made on the first capture (so a cell
/// that only simulates costs none). With `options.urdf` set the cell has the URDF's arms at
/// their home configurations, grippers open, and executes RobotMotionAction (SimArms); pulls
/// and grasp-lift-drops are refused while a gripper holds the cloth. One cell per trial and
/// thread; cells share nothing.
class SimCell : public Cell {
 public:
  /// A flat cloth resting on the table centre. Throws cb::Error for invalid inputs (including
  /// a URDF that does not load, or a build without cb_sim_robot when `urdf` is set).
  explicit SimCell(const ClothMaterial& material, const SimCellOptions& options = {});
  /// Continues a snapshot's state bit for bit.
  explicit SimCell(const Snapshot& snapshot, const SimCellOptions& options = {});
  ~SimCell() override;

  DepthSensor& Sensor() override;
  std::string Name() const override { return "sim"; }
  /// The arms' joints, gripper openings and touch signals; empty without arms.
  RobotState Robot() const override;

  /// The kinematic model of the arms; null when the cell has none.
  const robot::RobotModel* robot_model() const override;
  /// The simulator's view of the cloth (node positions, held nodes, flat area, time).
  const GroundTruth* ground_truth() const override;
  /// The simulated arms (state, held offsets, validation); null when the cell has none.
  const SimArms* arms() const { return arms_.get(); }
  /// Places an arm at joints `q` without simulating (SimArms::Place). Throws cb::Error without
  /// arms, for an arm out of range or joints outside the limits.
  void PlaceArm(int arm, const ArmJoints& q);

  /// The simulated stereo head when the sensor is kStereoHead (else null): the emulated cell
  /// serves its rendered pairs through the camera double (docs/hardware.md).
  StereoHeadSensor* StereoHead() { return stereo_.get(); }

  ClothWorld& world() { return *world_; }
  const ClothWorld& world() const { return *world_; }
  /// Writes the current cloth state (see SaveSnapshot in sim/snapshot.h).
  void SaveSnapshot(const std::string& path) const;

 protected:
  Outcome DoExecute(const Action& action) override;

 private:
  class Sensor_;
  class GroundTruth_;
  void MakeSensor();
  SimCellOptions options_;
  std::unique_ptr<ClothWorld> world_;
  std::unique_ptr<SimArms> arms_;
  std::unique_ptr<Sensor_> sensor_;
  std::unique_ptr<GroundTruth_> truth_;
  std::unique_ptr<XtionSensor> xtion_;  ///< wraps sensor_ when options.sensor is kXtion
  class WithoutMask_;
  std::unique_ptr<WithoutMask_> without_mask_;  ///< wraps the sensor when !simulator_mask
  std::unique_ptr<StereoHeadSensor> stereo_;  ///< when options.sensor is kStereoHead
};

}  // namespace cb::sim
