#pragma once
// The emulated cell (docs/hardware.md, "The emulated cell"): the whole hardware path, end to
// end, against stand-ins driven by the simulation. Motions go through the MotoROS clients
// (hardware/cell/hardware_cell.h) over loopback to the emulated controller, which plays them
// with its own timing on the wall clock and hands each finished trajectory, and each gripper
// command, to the simulated cell; images go from the simulated stereo head's renderer through
// the camera double into libgphoto2's disk: driver, and from there through the same capture,
// matcher and triangulation as on the real head. Decisions see only what the hardware path
// gives; the simulator's ground truth stays available for the referee.

#include <filesystem>
#include <memory>
#include <mutex>
#include <string>

#include "cell/cell.h"
#include "cell/hardware_spec.h"
#include "hardware/camera/camera_double.h"
#include "hardware/cell/hardware_cell.h"
#include "hardware/emulator/controller_emulator.h"
#include "sim/sim_cell.h"

namespace cb::hardware {

class EmulatedCell : public Cell {
 public:
  /// `sim` must have arms and the stereo-head sensor. `spec` gives the grippers' I/O wiring and
  /// the clients' timeouts (host and ports are replaced by the emulator's loopback ones).
  /// `work_dir` holds the camera double's folders. Throws cb::Error.
  EmulatedCell(std::unique_ptr<sim::SimCell> sim, const HardwareSpec& spec,
               const std::string& urdf, const std::filesystem::path& work_dir);
  ~EmulatedCell() override;

  DepthSensor& Sensor() override;
  std::string Name() const override { return "emulated"; }
  RobotState Robot() const override { return hardware_->Robot(); }
  const robot::RobotModel* robot_model() const override { return hardware_->robot_model(); }
  /// The simulation's truth, for the referee only (no decision reads it).
  const GroundTruth* ground_truth() const override { return sim_->ground_truth(); }
  emulator::ControllerEmulator& controller() { return *emulator_; }
  /// The simulated plant (for tests and for comparing the two paths).
  const sim::SimCell& plant() const { return *sim_; }

 protected:
  Outcome DoExecute(const Action& action) override;

 private:
  class Head;
  std::unique_ptr<sim::SimCell> sim_;
  std::filesystem::path work_dir_;
  std::unique_ptr<emulator::ControllerEmulator> emulator_;
  std::unique_ptr<camera::CameraDouble> cameras_;
  std::unique_ptr<HardwareCell> hardware_;
  std::mutex plant_mutex_;
  std::string plant_reason_;  // why the plant refused the last motion (guarded)
};

}  // namespace cb::hardware
