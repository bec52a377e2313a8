#pragma once
// The physical cell behind the Cell interface (thesis 2.1): the two Motoman arms through
// MotoROS (state reader, motion client with its safety checks, gripper I/O) and a depth sensor
// (the stereo head through libgphoto2, hardware/camera/stereo_head.h). It has no ground truth
// and no simulator: only robot motions are executed; the flattening benchmark's abstract
// actions (pull, grasp-lift-drop, settle) are refused (docs/hardware.md, "The hardware cell").

#include <memory>
#include <mutex>
#include <string>

#include "cell/cell.h"
#include "cell/hardware_spec.h"
#include "hardware/motoman/gripper_io.h"
#include "hardware/motoman/motion_client.h"
#include "hardware/motoman/state_reader.h"
#include "robot/robot_model.h"

namespace cb::hardware {

class HardwareCell : public Cell {
 public:
  /// Connects the state reader and waits (up to the connect timeout) for feedback of every arm
  /// and a ROBOT_STATUS; `sensor` is the cell's depth sensor (owned). Throws cb::Error naming
  /// the controller and what is missing.
  HardwareCell(const HardwareSpec& spec, const std::string& urdf,
               std::unique_ptr<DepthSensor> sensor);
  ~HardwareCell() override;

  DepthSensor& Sensor() override { return *sensor_; }
  std::string Name() const override { return "hardware"; }
  /// Joints from the controller's feedback; openings from the last gripper command (the
  /// grippers report no width); touch from the last motion's reading.
  RobotState Robot() const override;
  const robot::RobotModel* robot_model() const override { return &model_; }
  /// The last motion's result with its time-stamped log.
  const motoman::MotionResult& last_motion() const { return last_; }

 protected:
  Outcome DoExecute(const Action& action) override;

 private:
  HardwareSpec spec_;
  robot::RobotModel model_;
  std::unique_ptr<DepthSensor> sensor_;
  std::unique_ptr<motoman::StateReader> reader_;
  std::unique_ptr<motoman::IoClient> io_;
  std::unique_ptr<motoman::GripperIo> grippers_;
  std::unique_ptr<motoman::MotionClient> client_;
  motoman::MotionResult last_;
  std::vector<double> opening_;
  std::vector<bool> touch_;
};

/// The clients' options from the spec (shared with the emulated cell).
motoman::StateReaderOptions StateOptions(const HardwareSpec& spec);
motoman::MotionClientOptions MotionOptions(const HardwareSpec& spec);
motoman::IoClientOptions IoOptions(const HardwareSpec& spec);
std::vector<motoman::GripperChannel> GripperChannels(const HardwareSpec& spec);

}  // namespace cb::hardware
