// Fuzzes the URDF loader of the cell's kinematic model (robot/robot_model.h, urdfdom). The
// input is written as robot.urdf in a folder of its own. Only cb::Error may leave LoadUrdf.

#include <cstdint>
#include <string>

#include "cell/error.h"
#include "fuzz/fuzz_support.h"
#include "robot/robot_model.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = cb::fuzz::WriteTemp("robot.urdf", data, size);
  try {
    cb::robot::RobotModel::LoadUrdf(path);
  } catch (const cb::Error&) {
  }
  return 0;
}
