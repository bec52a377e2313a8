#pragma once
// HardwareSpec: what a cell YAML says about the physical cell (or its emulation): the MotoROS
// controller's address, ports and timeouts, the grippers' I/O wiring, the stereo head's cameras
// and calibration (docs/hardware.md, docs/formats.md "Cell YAML"). Data only: the hardware
// backend (hardware/cell/) turns it into clients.

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace cb {

struct HardwareSpec {
  std::string host = "127.0.0.1";  ///< the controller running MotoROS
  int motion_port = 50240, state_port = 50241, io_port = 50242;
  double connect_timeout = 2.0;  ///< [s]
  double reply_timeout = 1.0;    ///< [s] for each controller reply
  double stale_after = 0.5;      ///< [s] of state-stream silence that abandons a motion
  /// Validate and log every motion, never send one (docs/operator.md: the first run).
  bool dry_run = false;

  /// One gripper's I/O (arm i on entry i); addresses as the pendant shows them.
  struct Gripper {
    int output = -1;
    int close_value = 1;
    int open_value = 0;
    int touch_input = -1;  ///< -1: no tactile sensor
    int touch_value = 1;
    double actuation_time = 0.5;  ///< [s]
  };
  std::vector<Gripper> grippers;

  /// A box of the workspace no part of an arm may enter (the head's housing, a fixture): [m],
  /// axis-aligned in the world frame; every motion is checked against it before it is sent.
  struct KeepOut {
    std::string name;
    std::array<double, 3> min{}, max{};
  };
  std::vector<KeepOut> keep_out;

  /// One camera of the stereo head: a libgphoto2 port or a serial number.
  struct Camera {
    std::string port, serial, model;
  };
  std::optional<Camera> left_camera, right_camera;
  /// The stereo calibration file (`clothbench calibrate stereo --out`); the left camera's pose
  /// in the world is the cell YAML's `camera` pose (hand-eye calibration).
  std::string stereo_calibration;
  double capture_timeout = 5.0;  ///< [s] for both files of a pair
  double z_min = 0.5, z_max = 2.0;  ///< [m] depth range the matcher searches

  bool IsValid(std::string* why) const;
};

}  // namespace cb
