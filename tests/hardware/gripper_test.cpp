// The grippers through the controller's I/O (hardware/motoman/gripper_io.h, docs/hardware.md
// "Grippers") against the emulated controller: single I/O reads and writes, a FAILURE reply and
// a missing server as clear errors, a motion cut at its gripper commands, the gripper closing
// between the segments and the touch signal in the outcome, and an I/O fault that stops the
// motion before its next segment.

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "hardware/emulator/controller_emulator.h"
#include "tests/hardware/emulator_rig.h"
#include "hardware/motoman/gripper_io.h"
#include "hardware/motoman/motion_client.h"
#include "hardware/motoman/state_reader.h"
#include "robot/robot_model.h"

namespace cb::hardware {
namespace {

using emulator::ControllerEmulator;
using emulator::EmulatorOptions;
using motoman::GripperChannel;
using motoman::GripperIo;
using motoman::IoClient;
using motoman::IoClientOptions;
using motoman::MotionClient;
using motoman::MotionClientOptions;
using motoman::MotionResult;
using motoman::MotionState;

const robot::RobotModel& Model() {
  static const robot::RobotModel m = robot::RobotModel::LoadDefault();
  return m;
}

EmulatorOptions WithGrippers() { return test::TwoArmsWithGrippers(Model()); }

std::vector<GripperChannel> Channels() {
  GripperChannel left, right;
  left.output = 10010;
  left.touch_input = 27010;
  right.output = 10011;
  right.touch_input = 27011;
  left.actuation_time = right.actuation_time = 0.01;
  return {left, right};
}

IoClientOptions IoOptions(const ControllerEmulator& emu) {
  IoClientOptions o;
  o.port = emu.io_port();
  o.reply_timeout = 0.3;
  return o;
}

TEST(IoClient, ReadsAndWritesSingleElements) {
  ControllerEmulator emu(WithGrippers());
  IoClient io(IoOptions(emu));
  io.Write(10010, 1);
  EXPECT_EQ(emu.Io(10010), 1);
  EXPECT_EQ(io.Read(27010), 0);  // closed on nothing
  emu.SetClothBetweenFingers(0, true);
  EXPECT_EQ(io.Read(27010), 1);
  io.Write(10010, 0);  // open: the cloth is let go
  EXPECT_EQ(io.Read(27010), 0);
}

TEST(IoClient, FailureRepliesAndAMissingServerAreClearErrors) {
  ControllerEmulator emu(WithGrippers());
  IoClient io(IoOptions(emu));
  emu.Inject({emulator::FaultKind::kIoFailure});
  try {
    io.Write(10010, 1);
    FAIL() << "a FAILURE reply was taken for success";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("MOTO_WRITE_SINGLE_IO address 10010 = 1: controller "
                                         "replied FAILURE"),
              std::string::npos) << e.what();
  }
  EXPECT_EQ(emu.Io(10010), 0);
  emu.Reset();
  EXPECT_NO_THROW(io.Write(10010, 1));  // reconnects after the fault
  IoClientOptions nowhere;
  nowhere.port = 1;  // nothing listens there
  nowhere.connect_timeout = 0.2;
  IoClient lost(nowhere);
  try {
    lost.Read(27010);
    FAIL() << "a read without a server succeeded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("I/O 127.0.0.1:1"), std::string::npos) << e.what();
  }
}

// Arm 0 from home: S joint +0.05 rad in 0.2 s, close, then +0.05 more in 0.2 s.
RobotMotionAction GraspAndLift() {
  ArmTrajectory t;
  t.arm = 0;
  const ArmJoints home = Model().arm(0).home;
  for (int k = 0; k <= 4; ++k) {
    JointWaypoint w;
    w.time = 0.1 * k;
    w.q = home;
    w.q[0] += 0.025 * k;
    if (k == 2) w.gripper = GripperCommand::kClose;
    t.points.push_back(w);
  }
  RobotMotionAction m;
  m.arms = {t};
  m.label = "grasp";
  return m;
}

TEST(SplitAtGripperCommands, CutsWhereAGripperActsAndRetimesFromZero) {
  RobotMotionAction m = GraspAndLift();
  ArmTrajectory other;  // arm 1: one straight move over 0.3 s, no waypoint at 0.2 s
  other.arm = 1;
  other.points = {{0.0, Model().arm(1).home, GripperCommand::kNone},
                  {0.3, Model().arm(1).home, GripperCommand::kNone}};
  other.points[1].q[0] += 0.3;
  m.arms.push_back(other);
  const auto segs = motoman::SplitAtGripperCommands(m);
  ASSERT_EQ(segs.size(), 2u);
  ASSERT_EQ(segs[0].commands.size(), 1u);
  EXPECT_EQ(segs[0].commands[0].first, 0);
  EXPECT_EQ(segs[0].commands[0].second, GripperCommand::kClose);
  EXPECT_TRUE(segs[1].commands.empty());
  ASSERT_EQ(segs[0].motion.arms.size(), 2u);
  EXPECT_EQ(segs[0].motion.arms[0].points.size(), 3u);  // 0, 0.1, 0.2
  EXPECT_NEAR(segs[0].motion.arms[0].points.back().time, 0.2, 1e-12);
  // arm 1 interpolated at the cut: 0.2 of its 0.3 s, so 0.2 rad
  EXPECT_NEAR(segs[0].motion.arms[1].points.back().q[0] - Model().arm(1).home[0], 0.2, 1e-12);
  // the second segment starts at 0 where the first ended
  EXPECT_EQ(segs[1].motion.arms[0].points.front().time, 0.0);
  EXPECT_EQ(segs[1].motion.arms[0].points.front().q, segs[0].motion.arms[0].points.back().q);
  EXPECT_NEAR(segs[1].motion.arms[1].points.back().time, 0.1, 1e-12);
  for (const auto& s : segs)
    for (const auto& a : s.motion.arms)
      for (const auto& w : a.points) EXPECT_EQ(w.gripper, GripperCommand::kNone);
}

class Gripper : public testing::Test {
 protected:
  void SetUp() override {
    emu_ = std::make_unique<ControllerEmulator>(WithGrippers());
    motoman::StateReaderOptions so;
    so.port = emu_->state_port();
    so.rate_window = 100;
    reader_ = std::make_unique<motoman::StateReader>(so);
    reader_->Start();
    for (int i = 0; i < 100 && !motoman::StateProblem(reader_->Snapshot(), 0.5).empty(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    io_ = std::make_unique<IoClient>(IoOptions(*emu_));
    grippers_ = std::make_unique<GripperIo>(io_.get(), Channels());
  }
  MotionClientOptions Options() const {
    MotionClientOptions o;
    o.port = emu_->motion_port();
    o.reply_timeout = 0.3;
    o.finish_margin = 0.5;
    return o;
  }
  std::unique_ptr<ControllerEmulator> emu_;
  std::unique_ptr<motoman::StateReader> reader_;
  std::unique_ptr<IoClient> io_;
  std::unique_ptr<GripperIo> grippers_;
};

TEST_F(Gripper, ClosesBetweenSegmentsAndReportsTouch) {
  emu_->SetClothBetweenFingers(0, true);
  MotionClient client(Model(), Options(), reader_.get(), grippers_.get());
  const RobotMotionAction m = GraspAndLift();
  const MotionResult r = client.Execute(m);
  ASSERT_EQ(r.state, MotionState::kDone) << r.reason;
  EXPECT_EQ(emu_->Io(10010), 1);
  ASSERT_EQ(r.touch.size(), 2u);
  EXPECT_TRUE(r.touch[0]);
  EXPECT_FALSE(r.touch[1]);
  EXPECT_NEAR(emu_->Positions()[0][0], m.arms[0].points.back().q[0], 1e-6);
  // two trajectories (3 + 3 points), the gripper written between them
  EXPECT_EQ(r.points_total, 6);
  const auto& rx = emu_->stats().received;
  const auto write = std::find(rx.begin(), rx.end(), "MOTO_WRITE_SINGLE_IO 10010 = 1");
  ASSERT_NE(write, rx.end());
  EXPECT_EQ(std::count(rx.begin(), write, "MOTO_MOTION_CTRL STOP_TRAJ_MODE"), 1);
  EXPECT_EQ(std::count(write, rx.end(), "MOTO_MOTION_CTRL START_TRAJ_MODE"), 1);
  const Outcome o = r.ToOutcome();
  EXPECT_TRUE(o.ok());
  EXPECT_EQ(o.touch, r.touch);
}

TEST_F(Gripper, NoClothBetweenTheFingersReadsNoTouch) {
  MotionClient client(Model(), Options(), reader_.get(), grippers_.get());
  const MotionResult r = client.Execute(GraspAndLift());
  ASSERT_EQ(r.state, MotionState::kDone) << r.reason;
  ASSERT_EQ(r.touch.size(), 2u);
  EXPECT_FALSE(r.touch[0]);  // closed on nothing: the grasp failed, and the outcome says so
}

TEST_F(Gripper, WithoutGripperIoAGripperCommandIsRefused) {
  MotionClient client(Model(), Options(), reader_.get());
  const MotionResult r = client.Execute(GraspAndLift());
  EXPECT_EQ(r.state, MotionState::kRefused);
  EXPECT_NE(r.reason.find("no gripper I/O configured"), std::string::npos) << r.reason;
  EXPECT_EQ(emu_->stats().points_received, 0);
}

TEST_F(Gripper, AnIoFaultStopsTheMotionBeforeItsNextSegment) {
  emu_->Inject({emulator::FaultKind::kIoFailure});
  MotionClient client(Model(), Options(), reader_.get(), grippers_.get());
  const RobotMotionAction m = GraspAndLift();
  const MotionResult r = client.Execute(m);
  EXPECT_EQ(r.state, MotionState::kAborted);
  EXPECT_NE(r.reason.find("segment 1 of 2: close gripper of arm 0"), std::string::npos)
      << r.reason;
  EXPECT_NE(r.reason.find("replied FAILURE"), std::string::npos) << r.reason;
  // the arm stopped at the grasp pose: the lift was never sent
  EXPECT_NEAR(emu_->Positions()[0][0], m.arms[0].points[2].q[0], 1e-6);
  EXPECT_EQ(emu_->stats().points_received, 3);
}

TEST_F(Gripper, DryRunLogsTheGripperWithoutWriting) {
  MotionClientOptions o = Options();
  o.dry_run = true;
  MotionClient client(Model(), o, reader_.get(), grippers_.get());
  const MotionResult r = client.Execute(GraspAndLift());
  EXPECT_EQ(r.state, MotionState::kDryRun) << r.reason;
  EXPECT_EQ(emu_->stats().io_requests, 0);
  EXPECT_EQ(emu_->stats().points_received, 0);
  bool logged = false;
  for (const auto& e : r.log) logged = logged || e.what == "dry-run: would close gripper of arm 0";
  EXPECT_TRUE(logged);
}

}  // namespace
}  // namespace cb::hardware

namespace cb::hardware {
namespace {

motoman::StateReaderOptions ReaderOf(const ControllerEmulator& emu) {
  motoman::StateReaderOptions so;
  so.port = emu.state_port();
  return so;
}

// Starts the reader and waits (up to 1 s) until the controller's state allows motion.
void StartAndWait(motoman::StateReader* reader) {
  reader->Start();
  for (int i = 0; i < 100 && !motoman::StateProblem(reader->Snapshot(), 0.5).empty(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
}

MotionClientOptions ClientOf(const ControllerEmulator& emu) {
  MotionClientOptions mo;
  mo.port = emu.motion_port();
  mo.reply_timeout = 0.3;
  mo.finish_margin = 0.5;
  return mo;
}

// The plant hooks the emulated cell drives the simulation with: each finished trajectory and
// each gripper command reach the plant; a plant that refuses raises the controller's alarm.
TEST(EmulatorPlant, TrajectoriesAndGrippersReachThePlant) {
  EmulatorOptions o = WithGrippers();
  std::vector<double> seen_times;
  int gripper_calls = 0;
  o.on_trajectory = [&](const std::vector<double>& times,
                        const std::vector<std::vector<emulator::Joints>>& joints) {
    seen_times = times;
    EXPECT_EQ(joints.size(), times.size());
    return std::string();
  };
  o.on_gripper = [&](int arm, bool closed) {
    ++gripper_calls;
    return arm == 0 && closed;  // the plant says: cloth between arm 0's fingers
  };
  ControllerEmulator emu(o);
  motoman::StateReader reader(ReaderOf(emu));
  StartAndWait(&reader);
  IoClient io(IoOptions(emu));
  GripperIo grippers(&io, Channels());
  const MotionClientOptions mo = ClientOf(emu);
  MotionClient client(Model(), mo, &reader, &grippers);
  RobotMotionAction m = GraspAndLift();
  m.hold_time = 0.3;
  const MotionResult r = client.Execute(m);
  ASSERT_EQ(r.state, MotionState::kDone) << r.reason;
  EXPECT_EQ(gripper_calls, 1);
  EXPECT_TRUE(r.touch[0]);
  // the second piece: 0, 0.1, 0.2 s, then held there for the client's 0.3 s hold (and the
  // moments it took to see the arm arrive and to send STOP_TRAJ_MODE)
  ASSERT_EQ(seen_times.size(), 4u);
  EXPECT_NEAR(seen_times[2], 0.2, 1e-6);
  EXPECT_GE(seen_times[3], 0.2 + 0.3);
  EXPECT_LT(seen_times[3], 0.2 + 0.3 + 0.25);
}

TEST(EmulatorPlant, APlantThatRefusesRaisesTheAlarm) {
  EmulatorOptions o = WithGrippers();
  o.on_trajectory = [](const std::vector<double>&,
                       const std::vector<std::vector<emulator::Joints>>&) {
    return std::string("the arm hit the table");
  };
  ControllerEmulator emu(o);
  motoman::StateReader reader(ReaderOf(emu));
  StartAndWait(&reader);
  const MotionClientOptions mo = ClientOf(emu);
  MotionClient client(Model(), mo, &reader);
  RobotMotionAction m = GraspAndLift();
  for (auto& w : m.arms[0].points) w.gripper = GripperCommand::kNone;
  const MotionResult r = client.Execute(m);
  EXPECT_EQ(r.state, MotionState::kAborted);
  EXPECT_NE(r.reason.find("STOP_TRAJ_MODE refused by the controller: ALARM"), std::string::npos)
      << r.reason;
  EXPECT_EQ(emu.plant_fault(), "the arm hit the table");
}

}  // namespace
}  // namespace cb::hardware

namespace cb::hardware {
namespace {

// A segment planned exactly at a joint's velocity limit: on the wire its float32 values may be a
// few ppm over it; the client stretches the times by no more than that, and refuses a motion
// that is over by more than rounding.
TEST(WireVelocity, RoundingOverALimitIsStretchedAwayAndMoreIsRefused) {
  const double limit = Model().arm(1).limits[3].velocity;
  int stretched = 0;
  for (int k = 1; k <= 40; ++k) {
    const double dt = 0.01 * k + 0.0037;  // times float32 cannot hold exactly
    ArmTrajectory t;
    t.arm = 1;
    ArmJoints q = Model().arm(1).home;
    t.points.push_back({0.0, q, GripperCommand::kNone});
    q[3] += limit * dt;
    t.points.push_back({dt, q, GripperCommand::kNone});
    RobotMotionAction m;
    m.arms = {t};
    std::vector<sm::Message> wire = motoman::TrajectoryMessages(m);
    const double s = motoman::FitVelocityLimitsOnTheWire(Model(), &wire);
    ASSERT_GE(s, 1.0) << dt;
    EXPECT_LT(s, 1.0 + 1e-4) << dt;
    stretched += s > 1.0;
    const auto& last = std::get<sm::JointTrajPtFull>(wire.back().body);
    const auto& first = std::get<sm::JointTrajPtFull>(wire.front().body);
    const double v = std::abs(double(last.pos[3]) - double(first.pos[3])) /
                     (double(last.time) - double(first.time));
    EXPECT_LE(v, limit) << dt;
  }
  EXPECT_GT(stretched, 0);  // rounding does cross the limit for some of them
  ArmTrajectory fast;
  fast.arm = 1;
  ArmJoints q = Model().arm(1).home;
  fast.points.push_back({0.0, q, GripperCommand::kNone});
  q[3] += 1.01 * limit * 0.5;
  fast.points.push_back({0.5, q, GripperCommand::kNone});
  RobotMotionAction m;
  m.arms = {fast};
  std::vector<sm::Message> wire = motoman::TrajectoryMessages(m);
  EXPECT_EQ(motoman::FitVelocityLimitsOnTheWire(Model(), &wire), -1.0);
}

}  // namespace
}  // namespace cb::hardware
