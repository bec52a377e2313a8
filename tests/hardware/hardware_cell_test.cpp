// The hardware cell (hardware/cell/hardware_cell.h) against the emulated controller: it waits
// for the controller's state before it is handed over, moves the arms and the grippers through
// the MotoROS clients, reports the arms from the feedback and the touch from the I/O, refuses
// the simulator's abstract actions, and names the controller when there is none.

#include <gtest/gtest.h>

#include "cell/error.h"
#include "hardware/cell/hardware_cell.h"
#include "hardware/emulator/controller_emulator.h"
#include "tests/hardware/emulator_rig.h"
#include "robot/robot_model.h"

namespace cb::hardware {
namespace {

const robot::RobotModel& Model() {
  static const robot::RobotModel m = robot::RobotModel::LoadDefault();
  return m;
}

// A depth sensor that returns a flat table 1 m away (the cell's sensor is not under test).
class FlatSensor : public DepthSensor {
 public:
  CameraModel Camera() const override { return CameraModel::DefaultOverhead(64, 48); }

 protected:
  Frame DoCapture() override {
    Frame f;
    f.camera = Camera();
    f.depth = cv::Mat(48, 64, CV_32F, cv::Scalar(1.0f));
    return f;
  }
};

struct Rig {
  Rig() {
    emu = std::make_unique<emulator::ControllerEmulator>(test::TwoArmsWithGrippers(Model()));
    spec.motion_port = emu->motion_port();
    spec.state_port = emu->state_port();
    spec.io_port = emu->io_port();
    spec.grippers = {{10010, 1, 0, 27010, 1, 0.01}, {10011, 1, 0, 27011, 1, 0.01}};
  }
  std::unique_ptr<emulator::ControllerEmulator> emu;
  HardwareSpec spec;
};

RobotMotionAction CloseOnTheSpot(int arm, const ArmJoints& q) {
  RobotMotionAction m;
  ArmTrajectory t;
  t.arm = arm;
  ArmJoints moved = q;
  moved[0] += 0.02;
  t.points = {{0.0, q, GripperCommand::kNone}, {0.2, moved, GripperCommand::kClose}};
  m.arms = {t};
  m.label = "close";
  return m;
}

TEST(HardwareCell, MovesClosesAndReportsFromTheController) {
  Rig rig;
  HardwareCell cell(rig.spec, "", std::make_unique<FlatSensor>());
  EXPECT_EQ(cell.Name(), "hardware");
  EXPECT_EQ(cell.ground_truth(), nullptr);  // a real cell knows no truth
  const RobotState before = cell.Robot();
  ASSERT_EQ(before.joints.size(), 2u);
  EXPECT_NEAR(before.joints[0][0], Model().arm(0).home[0], 1e-6);
  EXPECT_EQ(before.touch, (std::vector<bool>{false, false}));

  rig.emu->SetClothBetweenFingers(0, true);
  const Outcome o = cell.Execute(CloseOnTheSpot(0, before.joints[0]));
  ASSERT_TRUE(o.ok()) << o.reason;
  EXPECT_EQ(o.touch, (std::vector<bool>{true, false}));
  const RobotState after = cell.Robot();
  EXPECT_NEAR(after.joints[0][0], before.joints[0][0] + 0.02, 1e-5);  // from the feedback
  EXPECT_EQ(after.opening[0], 0.0);
  EXPECT_EQ(after.opening[1], Model().gripper().max_opening);
  EXPECT_TRUE(after.touch[0]);
  EXPECT_FALSE(cell.last_motion().log.empty());
  EXPECT_EQ(cell.Sensor().Capture().depth.cols, 64);
}

TEST(HardwareCell, RefusesWhatOnlyASimulatorCanDo) {
  Rig rig;
  HardwareCell cell(rig.spec, "", std::make_unique<FlatSensor>());
  const Outcome o = cell.Execute(PullAction{});
  EXPECT_EQ(o.status, OutcomeStatus::kRefused);
  EXPECT_NE(o.reason.find("executes robot motions only"), std::string::npos) << o.reason;
  EXPECT_EQ(rig.emu->stats().motion_connections, 0);
}

TEST(HardwareCell, AMotionIntoAKeepOutBoxIsRefusedBeforeAnythingIsSent) {
  Rig rig;
  const Eigen::Vector3d tool =
      Model().ForwardKinematics(0, Model().arm(0).home).translation();
  HardwareSpec::KeepOut box;
  box.name = "fixture";
  for (int i = 0; i < 3; ++i) {
    box.min[i] = tool[i] - 0.05;
    box.max[i] = tool[i] + 0.05;
  }
  rig.spec.keep_out = {box};
  HardwareCell cell(rig.spec, "", std::make_unique<FlatSensor>());
  const Outcome o = cell.Execute(CloseOnTheSpot(0, Model().arm(0).home));
  EXPECT_EQ(o.status, OutcomeStatus::kRefused);
  EXPECT_NE(o.reason.find("in the keep-out box 'fixture'"), std::string::npos) << o.reason;
  EXPECT_EQ(rig.emu->stats().points_received, 0);
  EXPECT_EQ(rig.emu->stats().motion_connections, 0);
}

TEST(HardwareCell, NoControllerIsAClearError) {
  HardwareSpec spec;
  spec.state_port = 1;  // nothing listens
  spec.connect_timeout = 0.3;
  try {
    HardwareCell cell(spec, "", std::make_unique<FlatSensor>());
    FAIL() << "a cell without a controller was made";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("controller 127.0.0.1:1"), std::string::npos)
        << e.what();
  }
}

TEST(HardwareCell, ADryRunNeedsNoControllerAndMovesNothing) {
  Rig rig;
  rig.spec.dry_run = true;
  HardwareCell cell(rig.spec, "", std::make_unique<FlatSensor>());
  const Outcome o = cell.Execute(CloseOnTheSpot(0, Model().arm(0).home));
  EXPECT_TRUE(o.ok()) << o.reason;
  EXPECT_EQ(rig.emu->stats().points_received, 0);
  EXPECT_EQ(rig.emu->stats().io_requests, 0);
}

}  // namespace
}  // namespace cb::hardware
