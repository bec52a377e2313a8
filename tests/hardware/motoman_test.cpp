// The MotoROS clients against the emulated controller on loopback (docs/hardware.md): a motion
// is validated before anything is sent, streamed, and reaches its goal; every fault of the
// emulator ends in a safe stop (the arms still, STOP_MOTION sent when the link still works)
// with a clear reason, and nothing is sent again afterwards. Timeouts are short so the tests
// are quick; the timings they rely on are tenths of seconds, far from the machine's jitter.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "hardware/emulator/controller_emulator.h"
#include "hardware/motoman/motion_client.h"
#include "hardware/motoman/state_reader.h"
#include "robot/ik.h"
#include "robot/robot_model.h"

namespace cb::hardware {
namespace {

using emulator::ControllerEmulator;
using emulator::EmulatorOptions;
using emulator::Fault;
using emulator::FaultKind;
using motoman::MotionClient;
using motoman::MotionClientOptions;
using motoman::MotionResult;
using motoman::MotionState;
using motoman::StateReader;
using motoman::StateReaderOptions;

// stale_after of the tests: the default; on a loaded 2-core machine the 100 Hz stream was seen
// to pause for 0.18 s, so anything near that would fail motions that are fine
constexpr double kStale = 0.5;

const robot::RobotModel& Model() {
  static const robot::RobotModel m = robot::RobotModel::LoadDefault();
  return m;
}

emulator::Joints Wire(const ArmJoints& q) {
  emulator::Joints j{};
  for (int i = 0; i < 6; ++i) j[i] = q[i];
  return j;
}

/// Arm `arm` from home: joint S by `ds` over `duration`, in `n` equal steps.
ArmTrajectory Move(int arm, double ds, double duration, int n = 5, double start_offset = 0) {
  ArmTrajectory t;
  t.arm = arm;
  for (int k = 0; k <= n; ++k) {
    JointWaypoint w;
    w.time = duration * k / n;
    w.q = Model().arm(arm).home;
    w.q[0] += start_offset + ds * k / n;
    t.points.push_back(w);
  }
  return t;
}

RobotMotionAction Motion(std::vector<ArmTrajectory> arms) {
  RobotMotionAction m;
  m.arms = std::move(arms);
  m.label = "test";
  return m;
}

class Motoman : public testing::Test {
 protected:
  void SetUp() override { Start(EmulatorOptions{}); }

  void Start(EmulatorOptions o) {
    reader_.reset();
    emu_.reset();
    o.groups = 2;
    o.feedback_rate = 100;
    o.initial = {Wire(Model().arm(0).home), Wire(Model().arm(1).home)};
    emu_ = std::make_unique<ControllerEmulator>(o);
    StateReaderOptions so;
    so.port = emu_->state_port();
    so.stale_after = kStale;
    so.rate_window = 100;  // 1 s at 100 Hz: one scheduler pause does not halve the rate
    reader_ = std::make_unique<StateReader>(so);
    reader_->Start();
    // wait for both groups and a status
    for (int i = 0; i < 100 && !motoman::StateProblem(reader_->Snapshot(), kStale).empty(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ASSERT_EQ(motoman::StateProblem(reader_->Snapshot(), kStale), "");
  }

  MotionClientOptions ClientOptions() const {
    MotionClientOptions o;
    o.port = emu_->motion_port();
    o.reply_timeout = 0.3;
    o.stale_after = kStale;
    o.finish_margin = 0.5;
    return o;
  }

  MotionResult Run(const RobotMotionAction& m, MotionClientOptions o) {
    MotionClient c(Model(), o, reader_.get());
    return c.Execute(m);
  }
  MotionResult Run(const RobotMotionAction& m) { return Run(m, ClientOptions()); }

  /// The safe stop: the arms do not move, and no message reaches the controller any more.
  /// (After 0.1 s for the controller to take in what was sent before the client returned:
  /// a STOP_MOTION whose reply could not be read, or the hang-up.)
  void ExpectSafeStopAndNothingReplayed() {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const emulator::EmulatorStats before = emu_->stats();
    const auto q0 = emu_->Positions();
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    EXPECT_FALSE(emu_->Moving());
    EXPECT_EQ(emu_->Positions(), q0);
    const emulator::EmulatorStats after = emu_->stats();
    EXPECT_EQ(after.points_received, before.points_received);
    EXPECT_EQ(after.motion_connections, before.motion_connections);
    EXPECT_EQ(after.received, before.received);
  }

  std::unique_ptr<ControllerEmulator> emu_;
  std::unique_ptr<StateReader> reader_;
};

TEST_F(Motoman, OneArmMotionReachesItsGoalWithTheProtocolsSequence) {
  const RobotMotionAction m = Motion({Move(0, 0.1, 0.3)});
  const MotionResult r = Run(m);
  ASSERT_EQ(r.state, MotionState::kDone) << r.reason;
  EXPECT_EQ(r.points_total, 6);
  EXPECT_EQ(r.points_accepted, 6);
  const auto q = emu_->Positions();
  EXPECT_NEAR(q[0][0], m.arms[0].points.back().q[0], 1e-6);
  EXPECT_NEAR(q[1][0], Model().arm(1).home[0], 1e-6);  // the other arm stayed
  const std::vector<std::string> want = {
      "MOTO_MOTION_CTRL CHECK_MOTION_READY", "MOTO_MOTION_CTRL START_TRAJ_MODE",
      "JOINT_TRAJ_PT_FULL seq 0", "JOINT_TRAJ_PT_FULL seq 1", "JOINT_TRAJ_PT_FULL seq 2",
      "JOINT_TRAJ_PT_FULL seq 3", "JOINT_TRAJ_PT_FULL seq 4", "JOINT_TRAJ_PT_FULL seq 5",
      "MOTO_MOTION_CTRL STOP_TRAJ_MODE"};
  EXPECT_EQ(emu_->stats().received, want);
  // the motion took at least its own duration and every event is stamped in order
  EXPECT_GE(r.duration, 0.3);
  for (size_t k = 1; k < r.log.size(); ++k) EXPECT_GE(r.log[k].t, r.log[k - 1].t);
  EXPECT_GT(r.log.front().unix_time, 1.6e9);
  EXPECT_TRUE(r.ToOutcome().ok());
}

TEST_F(Motoman, TwoArmMotionStreamsMultiGroupPoints) {
  const RobotMotionAction m = Motion({Move(0, 0.1, 0.3, 3), Move(1, -0.1, 0.2, 2)});
  const MotionResult r = Run(m);
  ASSERT_EQ(r.state, MotionState::kDone) << r.reason;
  EXPECT_EQ(r.points_total, 4);  // merged times 0, 0.1, 0.2, 0.3
  const auto q = emu_->Positions();
  EXPECT_NEAR(q[0][0], Model().arm(0).home[0] + 0.1, 1e-6);
  EXPECT_NEAR(q[1][0], Model().arm(1).home[0] - 0.1, 1e-6);
  EXPECT_EQ(emu_->stats().received[2], "JOINT_TRAJ_PT_FULL_EX seq 0");
}

TEST(TrajectoryMessages, MergesTheArmsOnOneTimeLine) {
  // arm 0: S from 0 to 1 over 1 s (waypoints 0, 0.5, 1); arm 1: S from 0 to 0.4 over 0.4 s
  RobotMotionAction m;
  ArmTrajectory a0, a1;
  a0.arm = 0;
  a1.arm = 1;
  for (double t : {0.0, 0.5, 1.0}) a0.points.push_back({t, {t, 0, 0, 0, 0, 0}});
  for (double t : {0.0, 0.4}) a1.points.push_back({t, {t, 0, 0, 0, 0, 0}});
  m.arms = {a0, a1};
  const std::vector<sm::Message> msgs = motoman::TrajectoryMessages(m);
  ASSERT_EQ(msgs.size(), 4u);  // 0, 0.4, 0.5, 1.0
  const auto& p1 = std::get<sm::JointTrajPtFullEx>(msgs[1].body);
  EXPECT_EQ(p1.sequence, 1);
  EXPECT_FLOAT_EQ(p1.groups[0].time, 0.4f);
  EXPECT_FLOAT_EQ(p1.groups[0].pos[0], 0.4f);  // arm 0 interpolated
  EXPECT_FLOAT_EQ(p1.groups[0].vel[0], 1.0f);  // inside a segment of slope 1
  EXPECT_FLOAT_EQ(p1.groups[1].pos[0], 0.4f);  // arm 1's last waypoint
  EXPECT_FLOAT_EQ(p1.groups[1].vel[0], 0.0f);  // ends at rest
  const auto& p3 = std::get<sm::JointTrajPtFullEx>(msgs[3].body);
  EXPECT_FLOAT_EQ(p3.groups[0].pos[0], 1.0f);
  EXPECT_FLOAT_EQ(p3.groups[0].vel[0], 0.0f);
  EXPECT_FLOAT_EQ(p3.groups[1].pos[0], 0.4f);  // held after its end
  const auto& p2 = std::get<sm::JointTrajPtFullEx>(msgs[2].body);
  EXPECT_FLOAT_EQ(p2.groups[0].vel[0], 1.0f);  // waypoint: mean of the slopes 1 and 1
}

TEST_F(Motoman, DryRunValidatesAndLogsButNeverConnects) {
  MotionClientOptions o = ClientOptions();
  o.dry_run = true;
  const MotionResult r = Run(Motion({Move(0, 0.1, 0.3)}), o);
  EXPECT_EQ(r.state, MotionState::kDryRun) << r.reason;
  int would = 0;
  for (const auto& e : r.log) would += e.what.rfind("dry-run: would send", 0) == 0;
  EXPECT_EQ(would, 6);
  EXPECT_EQ(emu_->stats().motion_connections, 0);
  EXPECT_TRUE(r.ToOutcome().ok());
}

TEST_F(Motoman, LimitsAreCheckedBeforeAnythingIsSent) {
  const robot::JointLimit& s = Model().arm(0).limits[0];
  // beyond the joint limit
  ArmTrajectory far = Move(0, 0.1, 0.3);
  far.points.back().q[0] = s.upper + 0.1;
  MotionResult r = Run(Motion({far}));
  EXPECT_EQ(r.state, MotionState::kRefused);
  EXPECT_NE(r.reason.find("is outside"), std::string::npos) << r.reason;
  // faster than the velocity limit
  r = Run(Motion({Move(0, 0.5, 0.5 / (2 * s.velocity))}));
  EXPECT_EQ(r.state, MotionState::kRefused);
  EXPECT_NE(r.reason.find("exceeds its limit"), std::string::npos) << r.reason;
  // not starting where the arm is
  r = Run(Motion({Move(0, 0.1, 0.3, 5, 0.05)}));
  EXPECT_EQ(r.state, MotionState::kRefused);
  EXPECT_NE(r.reason.find("from the arm's position"), std::string::npos) << r.reason;
  // a gripper command (not implemented on the real cell's I/O)
  ArmTrajectory grip = Move(0, 0.1, 0.3);
  grip.points.back().gripper = GripperCommand::kClose;
  r = Run(Motion({grip}));
  EXPECT_EQ(r.state, MotionState::kRefused);
  EXPECT_EQ(r.ToOutcome().status, OutcomeStatus::kRefused);
  EXPECT_EQ(emu_->stats().motion_connections, 0);
}

TEST_F(Motoman, CollidingMotionIsRefusedBeforeAnythingIsSent) {
  // both arms driven to gripper-down poses 2 cm apart over the table centre (the pair
  // robot/collision_test.cpp shows colliding), slowly enough for the velocity limits
  auto down = [](double x) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translate(Eigen::Vector3d(x, 0.0, 0.1));
    t.rotate(Eigen::AngleAxisd(3.14159265358979323846, Eigen::Vector3d::UnitY()));
    return t;
  };
  std::vector<ArmTrajectory> arms;
  for (int a = 0; a < 2; ++a) {
    const robot::IkResult ik = robot::SolveIk(Model(), a, down(a == 0 ? 0.0 : 0.02),
                                              Model().arm(a).home);
    ASSERT_TRUE(ik.ok) << ik.why;
    ArmTrajectory t;
    t.arm = a;
    t.points = {{0.0, Model().arm(a).home}, {20.0, ik.q}};
    arms.push_back(t);
  }
  const MotionResult r = Run(Motion(arms));
  EXPECT_EQ(r.state, MotionState::kRefused);
  EXPECT_EQ(r.reason.rfind("collision: ", 0), 0u) << r.reason;
  EXPECT_EQ(emu_->stats().motion_connections, 0);
}

TEST_F(Motoman, BusyRepliesAreResentWithinTheRetryBudget) {
  emu_->Inject({FaultKind::kBusyStorm, 2, 5});
  const MotionResult r = Run(Motion({Move(0, 0.1, 0.3)}));
  ASSERT_EQ(r.state, MotionState::kDone) << r.reason;
  EXPECT_EQ(r.busy_replies, 5);
  EXPECT_EQ(emu_->stats().busy_replies, 5);
  EXPECT_EQ(emu_->stats().points_received, 6 + 5);
}

TEST_F(Motoman, BusyStormBeyondTheRetriesAborts) {
  emu_->Inject({FaultKind::kBusyStorm, 2, 1000});
  MotionClientOptions o = ClientOptions();
  o.busy_retries = 3;
  const MotionResult r = Run(Motion({Move(0, 0.1, 0.3)}), o);
  EXPECT_EQ(r.state, MotionState::kAborted);
  EXPECT_EQ(r.reason, "JOINT_TRAJ_PT_FULL seq 2 t=0.120: controller still BUSY after 3 resends");
  EXPECT_EQ(r.busy_replies, 4);  // the first try and three resends
  EXPECT_EQ(emu_->stats().busy_replies, 4);
  EXPECT_EQ(emu_->stats().stop_motion, 1);
  EXPECT_EQ(r.ToOutcome().status, OutcomeStatus::kFailed);
  ExpectSafeStopAndNothingReplayed();
}

TEST_F(Motoman, DroppedConnectionMidTrajectoryAborts) {
  emu_->Inject({FaultKind::kDropConnection, 3});
  const MotionResult r = Run(Motion({Move(0, 0.2, 0.6)}));
  EXPECT_EQ(r.state, MotionState::kAborted);
  EXPECT_EQ(r.points_accepted, 3);
  EXPECT_NE(r.reason.find("connection closed by the peer"), std::string::npos) << r.reason;
  ExpectSafeStopAndNothingReplayed();
  // a new request for the same motion is checked afresh; the arm stopped part-way, so the old
  // start no longer fits and nothing is sent
  const double moved = emu_->Positions()[0][0] - Model().arm(0).home[0];
  if (moved > 0.011) {
    const MotionResult again = Run(Motion({Move(0, 0.2, 0.6)}));
    EXPECT_EQ(again.state, MotionState::kRefused) << again.reason;
  }
}

TEST_F(Motoman, AlarmMidTrajectoryAborts) {
  emu_->Inject({FaultKind::kAlarm, 3, 0, 4321});
  const MotionResult r = Run(Motion({Move(0, 0.2, 0.6)}));
  EXPECT_EQ(r.state, MotionState::kAborted);
  // seen either in ROBOT_STATUS or in the NOT_READY answer to the next point
  EXPECT_TRUE(r.reason == "controller alarm (error code 4321)" ||
              r.reason.find("NOT_READY (5001 ALARM)") != std::string::npos)
      << r.reason;
  ExpectSafeStopAndNothingReplayed();
  // the controller refuses before anything is sent while the alarm stands
  const auto q = emu_->Positions();
  ArmTrajectory from_here = Move(0, 0.1, 0.3);
  for (auto& w : from_here.points) w.q[0] += q[0][0] - Model().arm(0).home[0];
  const MotionResult again = Run(Motion({from_here}));
  EXPECT_EQ(again.state, MotionState::kRefused);
  EXPECT_EQ(again.reason, "controller alarm (error code 4321)");
}

TEST_F(Motoman, EStopMidTrajectoryAborts) {
  emu_->Inject({FaultKind::kEStop, 3});
  const MotionResult r = Run(Motion({Move(0, 0.2, 0.6)}));
  EXPECT_EQ(r.state, MotionState::kAborted);
  EXPECT_TRUE(r.reason == "controller e-stop is pressed" ||
              r.reason.find("NOT_READY (5003 ESTOP)") != std::string::npos)
      << r.reason;
  ExpectSafeStopAndNothingReplayed();
}

TEST_F(Motoman, StalledStateStreamAbortsAndStopsTheArm) {
  emu_->Inject({FaultKind::kStallState, 6});  // once every point is queued
  const MotionResult r = Run(Motion({Move(0, 0.3, 2.0)}));
  EXPECT_EQ(r.state, MotionState::kAborted);
  EXPECT_EQ(r.reason.rfind("state stream stale: no feedback for", 0), 0u) << r.reason;
  EXPECT_EQ(emu_->stats().stop_motion, 1);  // the motion link still worked
  ExpectSafeStopAndNothingReplayed();
  EXPECT_LT(emu_->Positions()[0][0], Model().arm(0).home[0] + 0.3 - 0.01);  // stopped short
}

TEST_F(Motoman, MalformedStatePacketAborts) {
  emu_->Inject({FaultKind::kMalformedState, 3});
  const MotionResult r = Run(Motion({Move(0, 0.3, 1.0)}));
  EXPECT_EQ(r.state, MotionState::kAborted);
  EXPECT_NE(r.reason.find("state stream: state 127.0.0.1:"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("length field 9999, expected 12 to 548"), std::string::npos) << r.reason;
  EXPECT_EQ(emu_->stats().stop_motion, 1);
  ExpectSafeStopAndNothingReplayed();
}

TEST_F(Motoman, TruncatedStatePacketAborts) {
  emu_->Inject({FaultKind::kTruncatedState, 3});
  const MotionResult r = Run(Motion({Move(0, 0.3, 1.0)}));
  EXPECT_EQ(r.state, MotionState::kAborted);
  EXPECT_NE(r.reason.find("stream ended inside a frame: 20 of 148 bytes (the peer closed the "
                          "connection)"),
            std::string::npos)
      << r.reason;
  ExpectSafeStopAndNothingReplayed();
}

TEST_F(Motoman, MalformedReplyAborts) {
  emu_->Inject({FaultKind::kMalformedReply, 2});
  const MotionResult r = Run(Motion({Move(0, 0.3, 1.0)}));
  EXPECT_EQ(r.state, MotionState::kAborted);
  EXPECT_NE(r.reason.find("MOTO_MOTION_REPLY: length 68, expected 72 (header 12 + body 60)"),
            std::string::npos)
      << r.reason;
  ExpectSafeStopAndNothingReplayed();
}

TEST_F(Motoman, NoControllerIsAClearFailure) {
  MotionClientOptions o = ClientOptions();
  const int port = emu_->motion_port();
  emu_->Stop();  // both servers gone (the state reader notices too)
  o.port = port;
  const MotionResult r = Run(Motion({Move(0, 0.1, 0.3)}), o);
  EXPECT_NE(r.state, MotionState::kDone);
  EXPECT_FALSE(r.reason.empty());
}

TEST_F(Motoman, StateReaderTracksRateAndStaleness) {
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  motoman::ControllerState s = reader_->Snapshot();
  EXPECT_GT(s.rate_hz, 60);  // configured 100 Hz
  EXPECT_LT(s.rate_hz, 140);
  EXPECT_LT(s.feedback_age, kStale);
  ASSERT_TRUE(s.status);
  EXPECT_EQ(s.status->motion_possible, 1);
  EXPECT_NEAR(s.groups[1].pos[0], Model().arm(1).home[0], 1e-6);
  emu_->Inject({FaultKind::kStallState, 0});
  std::this_thread::sleep_for(std::chrono::milliseconds(250));
  s = reader_->Snapshot();
  EXPECT_GT(s.feedback_age, 0.2);
  EXPECT_EQ(motoman::StateProblem(s, 0.15).rfind("state stream stale", 0), 0u);
}

TEST(StateProblem, NamesEachReason) {
  motoman::ControllerState s;
  s.connected = true;
  s.updates = 3;
  s.feedback_age = 0.01;
  s.status_age = 0.01;
  s.status = sm::RobotStatus{1, 0, 0, 0, 0, 2, 1};
  EXPECT_EQ(motoman::StateProblem(s, 0.5), "");
  s.status->e_stopped = 1;
  EXPECT_EQ(motoman::StateProblem(s, 0.5), "controller e-stop is pressed");
  s.status->e_stopped = 0;
  s.status->in_error = 1;
  s.status->error_code = 77;
  EXPECT_EQ(motoman::StateProblem(s, 0.5), "controller alarm (error code 77)");
  s.status->in_error = 0;
  s.status->drives_powered = 0;
  EXPECT_EQ(motoman::StateProblem(s, 0.5), "servo power is off");
  s.status->drives_powered = 1;
  s.status->motion_possible = 0;
  EXPECT_EQ(motoman::StateProblem(s, 0.5), "controller: motion not possible");
  s.feedback_age = 0.62;
  EXPECT_EQ(motoman::StateProblem(s, 0.5),
            "state stream stale: no feedback for 0.62 s (limit 0.50 s)");
  s.fault = "state x: connection closed by the peer";
  EXPECT_EQ(motoman::StateProblem(s, 0.5), "state stream: state x: connection closed by the peer");
}

}  // namespace
}  // namespace cb::hardware
