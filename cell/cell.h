#pragma once
// The cell interface that both backends (simulation, hardware) implement.
// Public non-virtual methods check preconditions, then call the protected virtual Do...().

#include <string>
#include <vector>

#include "cell/action.h"
#include "cell/frame.h"
#include "cell/ground_truth.h"
#include "cell/outcome.h"

namespace cb {

namespace robot {
class RobotModel;  // robot/robot_model.h; cell/ does not link the robot library
}

/// A depth sensor: captures a Frame (depth in metres, mask, camera model, optional RGB).
class DepthSensor {
 public:
  virtual ~DepthSensor() = default;
  /// Captures one frame. The result always passes Frame::IsValid; a backend that cannot produce
  /// one throws cb::Error naming the device and the problem.
  Frame Capture();
  /// The camera model frames will carry.
  virtual CameraModel Camera() const = 0;

 protected:
  virtual Frame DoCapture() = 0;
};

/// The arms of a cell as they are now (no arms: empty vectors).
struct RobotState {
  std::vector<ArmJoints> joints;  ///< per arm [rad]
  std::vector<double> opening;    ///< per arm, gripper opening [m]
  std::vector<bool> touch;        ///< per arm, tactile signal: cloth held between the fingers
};

/// A manipulation cell: a depth sensor and the means to act on the cloth.
class Cell {
 public:
  virtual ~Cell() = default;
  /// Executes an action. Invalid parameters (non-finite numbers, non-positive speed or radius)
  /// give a refused outcome without touching the cloth; never throws for a bad action.
  Outcome Execute(const Action& action);
  /// The cell's depth sensor.
  virtual DepthSensor& Sensor() = 0;
  /// A short name ("sim", "hardware").
  virtual std::string Name() const = 0;
  /// The arms' current joints, gripper openings and touch signals; empty for a cell without
  /// arms (the pull-only cell of the flattening benchmark).
  virtual RobotState Robot() const { return {}; }
  /// The kinematic model of the cell's arms (from its URDF); null for a cell without arms.
  virtual const robot::RobotModel* robot_model() const { return nullptr; }
  /// What only a simulator knows (cell/ground_truth.h); null for a real cell.
  virtual const GroundTruth* ground_truth() const { return nullptr; }

 protected:
  virtual Outcome DoExecute(const Action& action) = 0;
};

/// Checks an action's parameters; on failure `why` says which field and why.
bool ValidateAction(const Action& action, std::string* why);

}  // namespace cb
