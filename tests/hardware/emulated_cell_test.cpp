// The emulated cell (hardware/emulated/emulated_cell.h, docs/hardware.md "The emulated cell"):
// the hardware path end to end with the simulation as the plant. Its frames come through the
// camera double and libgphoto2's disk: driver and equal the simulated head's bit for bit (but
// carry no simulator mask); a motion sent over MotoROS to the emulated controller moves the
// simulated arm to the same joints; the simulator's abstract actions are refused.

#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <thread>

#include "cell/data_dir.h"
#include "cell_factory/make_cell.h"
#include "hardware/emulated/emulated_cell.h"

namespace cb::hardware {
namespace {

CellSpec Spec(const std::string& backend) {
  CellSpec s;
  s.backend = backend;
  s.state.material = DataPath("scenes/materials/cotton.yaml");
  s.urdf = DataPath("urdf/clopema.urdf");
  s.sensor = SensorKind::kStereoHead;
  HardwareSpec h;
  h.reply_timeout = 60;
  h.grippers = {{10010, 1, 0, 27010, 1, 0.01}, {10011, 1, 0, 27011, 1, 0.01}};
  s.hardware = h;
  return s;
}

TEST(EmulatedCell, FramesComeThroughTheCamerasAsTheSimulatedHeadSeesThem) {
  MadeCell emulated = MakeCell(Spec("emulated"));
  ASSERT_EQ(emulated.cell->Name(), "emulated");
  EXPECT_NE(emulated.cell->ground_truth(), nullptr);  // for the referee only
  const Frame e = emulated.cell->Sensor().Capture();
  MadeCell sim = MakeCell(Spec("sim"));
  const Frame s = sim.cell->Sensor().Capture();
  ASSERT_TRUE(e.fault.empty()) << e.fault;
  ASSERT_EQ(e.depth.size(), s.depth.size());
  // one pipeline (perception/stereo/stereo_frame.h), one lossless pair: the same depth
  EXPECT_EQ(std::memcmp(e.depth.data, s.depth.data, e.depth.total() * sizeof(float)), 0);
  EXPECT_TRUE(e.mask.empty());   // a real head has no simulator mask
  EXPECT_FALSE(s.mask.empty());
}

TEST(EmulatedCell, AMotionOverMotoRosMovesTheSimulatedArm) {
  MadeCell made = MakeCell(Spec("emulated"));
  auto& cell = dynamic_cast<EmulatedCell&>(*made.cell);
  const RobotState start = cell.Robot();
  ASSERT_EQ(start.joints.size(), 2u);
  RobotMotionAction m;
  ArmTrajectory t;
  t.arm = 0;
  ArmJoints goal = start.joints[0];
  goal[0] += 0.05;
  t.points = {{0.0, start.joints[0], GripperCommand::kNone}, {0.3, goal, GripperCommand::kClose}};
  m.arms = {t};
  m.label = "test";
  const Outcome o = cell.Execute(m);
  ASSERT_TRUE(o.ok()) << o.reason;
  ASSERT_EQ(o.touch.size(), 2u);
  EXPECT_FALSE(o.touch[0]);  // closed over nothing
  EXPECT_NEAR(cell.Robot().joints[0][0], goal[0], 1e-5);    // the controller's feedback
  EXPECT_NEAR(cell.plant().Robot().joints[0][0], goal[0], 1e-5);  // the simulated arm
  EXPECT_LT(cell.plant().Robot().opening[0], 0.05);  // the simulated gripper closed
  EXPECT_GE(cell.controller().stats().io_requests, 2);  // the close, then the touch reads

  const Outcome pull = cell.Execute(PullAction{});
  EXPECT_EQ(pull.status, OutcomeStatus::kRefused);
}

TEST(EmulatedCell, AConnectionDroppedMidMotionFailsTheActionWithItsReason) {
  MadeCell made = MakeCell(Spec("emulated"));
  auto& cell = dynamic_cast<EmulatedCell&>(*made.cell);
  const RobotState start = cell.Robot();
  RobotMotionAction m;
  ArmTrajectory t;
  t.arm = 0;
  for (int k = 0; k <= 6; ++k) {
    ArmJoints q = start.joints[0];
    q[0] += 0.01 * k;
    t.points.push_back({0.1 * k, q, GripperCommand::kNone});
  }
  m.arms = {t};
  cell.controller().Inject({emulator::FaultKind::kDropConnection, 3});
  const Outcome o = cell.Execute(m);
  EXPECT_EQ(o.status, OutcomeStatus::kFailed);  // the episode records the trial as failed
  EXPECT_FALSE(o.reason.empty());
  // the plant followed the arm as far as the controller played it before the drop (the
  // feedback is read after a few state updates, so that it shows the stopped arm)
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_NEAR(cell.plant().Robot().joints[0][0], cell.Robot().joints[0][0], 1e-6);
  // the next motion starts where the arm now is, on a new connection
  const RobotState now = cell.Robot();
  t.points.clear();
  ArmJoints q = now.joints[0];
  t.points.push_back({0.0, q, GripperCommand::kNone});
  q[0] -= 0.01;
  t.points.push_back({0.2, q, GripperCommand::kNone});
  m.arms = {t};
  const Outcome again = cell.Execute(m);
  EXPECT_TRUE(again.ok()) << again.reason;
}

TEST(EmulatedCell, NeedsTheStereoHeadAndArms) {
  CellSpec s = Spec("emulated");
  s.sensor = SensorKind::kIdeal;
  EXPECT_THROW(MakeCell(s), Error);
  s = Spec("emulated");
  s.urdf.clear();
  EXPECT_THROW(MakeCell(s), Error);
}

}  // namespace
}  // namespace cb::hardware
