#pragma once
// The emulated controller of the hardware tests: the two arms of urdf/clopema.urdf at home,
// feedback at 100 Hz, grippers on outputs 10010/10011 with touch inputs 27010/27011 (example
// addresses, docs/hardware.md).

#include "hardware/emulator/controller_emulator.h"
#include "robot/robot_model.h"

namespace cb::hardware::test {

inline emulator::EmulatorOptions TwoArmsWithGrippers(const robot::RobotModel& model) {
  emulator::EmulatorOptions o;
  o.groups = 2;
  o.feedback_rate = 100;
  o.grippers = {{10010, 27010, 1}, {10011, 27011, 1}};
  for (int a = 0; a < 2; ++a) {
    emulator::Joints j{};
    for (int i = 0; i < 6; ++i) j[i] = model.arm(a).home[i];
    o.initial.push_back(j);
  }
  return o;
}

}  // namespace cb::hardware::test
