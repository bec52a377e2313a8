// The simple_message codec (hardware/simple_message/, docs/hardware.md): every type survives an
// encode/decode round trip, one frame matches bytes computed by hand from the layout, a stream
// fed one byte at a time yields the same messages, and each malformation is a DecodeError
// naming the source and the problem.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <optional>

#include "hardware/simple_message/decoder.h"
#include "hardware/simple_message/simple_message.h"

namespace cb::hardware::sm {
namespace {

JointArray Ramp(float base) {
  JointArray a;
  for (int i = 0; i < kMaxJoints; ++i) a[i] = base + 0.125f * static_cast<float>(i);
  return a;
}

GroupPoint Point(int group, float t) {
  return {group, kValidAll, t, Ramp(0.5f * group), Ramp(-1.0f), Ramp(2.0f)};
}

std::vector<Message> OneOfEach() {
  return {
      Topic(JointPosition{3, Ramp(0.25f)}),
      Topic(RobotStatus{1, 0, 4321, 1, 0, 2, 0}),
      Request(JointTrajPtFull{1, 5, kValidTime | kValidPosition, 1.5f, Ramp(0.1f), Ramp(0.2f),
                              Ramp(0.3f)}),
      Topic(JointFeedback{0, kValidTime | kValidPosition | kValidVelocity, 12.25f, Ramp(-0.5f),
                          Ramp(0.0f), JointArray{}}),
      Request(MotionCtrl{1, 9, static_cast<int32_t>(Command::kStartTrajMode), JointArray{}}),
      Reply(MotionReply{0, 9, static_cast<int32_t>(Command::kStartTrajMode),
                        static_cast<int32_t>(Result::kNotReady), subcode::kNotReadyEstop,
                        JointArray{}},
            ReplyCode::kFailure),
      Request(JointTrajPtFullEx{4, {Point(0, 2.0f), Point(1, 2.0f)}}),
      Topic(JointFeedbackEx{{Point(0, 0.04f), Point(1, 0.04f), Point(3, 0.04f)}}),
      Request(ReadSingleIo{27010}),
      Reply(ReadSingleIoReply{1, static_cast<int32_t>(IoResult::kSuccess)}),
      Request(WriteSingleIo{10010, 1}),
      Reply(WriteSingleIoReply{static_cast<int32_t>(IoResult::kFailure)}, ReplyCode::kFailure),
  };
}

TEST(SimpleMessage, EveryTypeSurvivesARoundTrip) {
  for (const Message& m : OneOfEach()) {
    const std::vector<uint8_t> bytes = Encode(m);
    const Message back = DecodeFrame(bytes.data(), bytes.size(), "test");
    EXPECT_EQ(back, m) << TypeName(static_cast<int32_t>(TypeOf(m.body)));
  }
}

TEST(SimpleMessage, FrameLengthsFollowTheLayouts) {
  // length field = 12 (header) + body; bodies from the MotoROS layouts (docs/hardware.md)
  const std::vector<size_t> expected = {4 + 12 + 44,  4 + 12 + 28,  4 + 12 + 136,
                                        4 + 12 + 132, 4 + 12 + 52,  4 + 12 + 60,
                                        4 + 12 + 8 + 2 * 132, 4 + 12 + 4 + 4 * 132,
                                        4 + 12 + 4,   4 + 12 + 8,   4 + 12 + 8,
                                        4 + 12 + 4};
  const std::vector<Message> all = OneOfEach();
  for (size_t i = 0; i < all.size(); ++i) EXPECT_EQ(Encode(all[i]).size(), expected[i]) << i;
}

TEST(SimpleMessage, WriteSingleIoMatchesHandComputedBytes) {
  // length 20, type 2005, request, reply code 0, address 10010 (0x271a), value 1
  const std::vector<uint8_t> expected = {20, 0, 0, 0, 0xd5, 0x07, 0, 0, 2, 0, 0, 0, 0, 0, 0, 0,
                                         0x1a, 0x27, 0, 0, 1, 0, 0, 0};
  EXPECT_EQ(Encode(Request(WriteSingleIo{10010, 1})), expected);
}

TEST(SimpleMessage, CheckMotionReadyMatchesHandComputedBytes) {
  // MOTO_MOTION_CTRL (2001 = 0x07d1), request (2), reply code 0, group 0, sequence 7,
  // CHECK_MOTION_READY (200101 = 0x00030da5), data[10] zero; length 12 + 52 = 64 = 0x40
  std::vector<uint8_t> want = {0x40, 0, 0, 0, 0xd1, 0x07, 0, 0, 2, 0, 0, 0, 0, 0, 0, 0,
                               0,    0, 0, 0, 7,    0,    0, 0, 0xa5, 0x0d, 0x03, 0};
  want.resize(want.size() + 40, 0);
  const Message m =
      Request(MotionCtrl{0, 7, static_cast<int32_t>(Command::kCheckMotionReady), JointArray{}});
  EXPECT_EQ(Encode(m), want);
}

TEST(SimpleMessage, RobotStatusFieldsAreInTheProtocolsOrder) {
  // length 12 + 28 = 40, type 13, topic; then drives_powered, e_stopped, error_code, in_error,
  // in_motion, mode, motion_possible
  const std::vector<uint8_t> b = Encode(Topic(RobotStatus{1, 0, 0x1234, 1, 0, 2, -1}));
  const std::vector<uint8_t> want = {40, 0, 0, 0, 13, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0,
                                     1, 0, 0, 0, 0, 0, 0, 0, 0x34, 0x12, 0, 0, 1, 0, 0, 0,
                                     0, 0, 0, 0, 2, 0, 0, 0, 0xff, 0xff, 0xff, 0xff};
  EXPECT_EQ(b, want);
}

TEST(SimpleMessage, TrajectoryPointFloatsAreLittleEndianIeee) {
  JointTrajPtFull p;
  p.group = 1;
  p.sequence = 258;  // 0x0102
  p.time = 0.5f;     // 0x3f000000
  p.pos[0] = -1.5f;  // 0xbfc00000
  p.vel[9] = 1.0f;   // 0x3f800000
  const std::vector<uint8_t> b = Encode(Request(p));
  ASSERT_EQ(b.size(), 152u);
  const uint8_t group[] = {1, 0, 0, 0}, seq[] = {2, 1, 0, 0}, valid[] = {15, 0, 0, 0},
                time[] = {0, 0, 0, 0x3f}, pos0[] = {0, 0, 0xc0, 0xbf}, vel9[] = {0, 0, 0x80, 0x3f};
  EXPECT_EQ(std::memcmp(b.data() + 16, group, 4), 0);
  EXPECT_EQ(std::memcmp(b.data() + 20, seq, 4), 0);
  EXPECT_EQ(std::memcmp(b.data() + 24, valid, 4), 0);
  EXPECT_EQ(std::memcmp(b.data() + 28, time, 4), 0);
  EXPECT_EQ(std::memcmp(b.data() + 32, pos0, 4), 0);
  EXPECT_EQ(std::memcmp(b.data() + 32 + 40 + 36, vel9, 4), 0);
}

TEST(SimpleMessage, StreamFedOneByteAtATimeYieldsEveryMessage) {
  std::vector<uint8_t> stream;
  const std::vector<Message> all = OneOfEach();
  for (const Message& m : all) {
    const std::vector<uint8_t> b = Encode(m);
    stream.insert(stream.end(), b.begin(), b.end());
  }
  StreamDecoder d("stream");
  std::vector<Message> got;
  for (uint8_t byte : stream) {
    d.Feed(&byte, 1);
    while (auto m = d.Next()) got.push_back(*m);
  }
  EXPECT_EQ(got, all);
  EXPECT_EQ(d.buffered(), 0u);
  EXPECT_NO_THROW(d.CheckEnd());
}

TEST(SimpleMessage, StreamInOneChunkYieldsEveryMessage) {
  std::vector<uint8_t> stream;
  const std::vector<Message> all = OneOfEach();
  for (const Message& m : all) {
    const std::vector<uint8_t> b = Encode(m);
    stream.insert(stream.end(), b.begin(), b.end());
  }
  StreamDecoder d("stream");
  d.Feed(stream.data(), stream.size());
  std::vector<Message> got;
  while (auto m = d.Next()) got.push_back(*m);
  EXPECT_EQ(got, all);
}

TEST(SimpleMessage, FullFourSlotTrajectoryExIsAccepted) {
  // MotoROS accepts a JOINT_TRAJ_PT_FULL_EX body of all four slots whatever the group count
  std::vector<uint8_t> b = Encode(Request(JointTrajPtFullEx{2, {Point(0, 1.0f)}}));
  b.resize(b.size() + 3 * kGroupPointBytes, 0);
  const int32_t length = static_cast<int32_t>(b.size() - 4);
  std::memcpy(b.data(), &length, 4);  // the test host is little-endian (x86-64)
  const Message m = DecodeFrame(b.data(), b.size(), "test");
  EXPECT_EQ(std::get<JointTrajPtFullEx>(m.body).groups.size(), 1u);
}

// --- malformations: each names the source and what was wrong ---

void SetI32(std::vector<uint8_t>* b, size_t offset, int32_t v) {
  for (int i = 0; i < 4; ++i) (*b)[offset + i] = static_cast<uint8_t>(static_cast<uint32_t>(v) >> (8 * i));
}

void ExpectFault(const std::vector<uint8_t>& b, DecodeFault fault, const std::string& message,
                 std::optional<DecodeFault> stream_fault = std::nullopt) {
  try {
    DecodeFrame(b.data(), b.size(), "ctrl");
    ADD_FAILURE() << "no error, expected: " << message;
  } catch (const DecodeError& e) {
    EXPECT_EQ(e.fault(), fault) << e.what();
    EXPECT_EQ(std::string(e.what()), message);
  }
  // the stream decoder gives the same error, one byte at a time
  StreamDecoder d("ctrl");
  try {
    for (uint8_t byte : b) {
      d.Feed(&byte, 1);
      while (d.Next()) {
      }
    }
    d.CheckEnd();
    ADD_FAILURE() << "stream: no error, expected: " << message;
  } catch (const DecodeError& e) {
    EXPECT_EQ(e.fault(), stream_fault.value_or(fault)) << e.what();
  }
}

std::vector<uint8_t> Status() { return Encode(Topic(RobotStatus{1, 0, 0, 0, 0, 2, 1})); }

TEST(SimpleMessageMalformed, NegativeLength) {
  std::vector<uint8_t> b = Status();
  SetI32(&b, 0, -5);
  ExpectFault(b, DecodeFault::kBadLength, "ctrl: length field -5, expected 12 to 548");
}

TEST(SimpleMessageMalformed, LengthTooLarge) {
  std::vector<uint8_t> b = Status();
  SetI32(&b, 0, 1 << 30);
  ExpectFault(b, DecodeFault::kBadLength, "ctrl: length field 1073741824, expected 12 to 548");
}

TEST(SimpleMessageMalformed, LengthNotMatchingTheType) {
  std::vector<uint8_t> b = Status();
  SetI32(&b, 0, 36);  // 4 bytes short of ROBOT_STATUS
  b.resize(40);
  ExpectFault(b, DecodeFault::kSizeMismatch,
              "ctrl: ROBOT_STATUS: length 36, expected 40 (header 12 + body 28)");
}

TEST(SimpleMessageMalformed, UnknownType) {
  std::vector<uint8_t> b = Status();
  SetI32(&b, 4, 11);  // JOINT_TRAJ_PT: a real type, but outside the subset
  ExpectFault(b, DecodeFault::kUnknownType, "ctrl: unknown message type 11");
}

TEST(SimpleMessageMalformed, BadCommType) {
  std::vector<uint8_t> b = Status();
  SetI32(&b, 8, 0);
  ExpectFault(b, DecodeFault::kBadHeader,
              "ctrl: ROBOT_STATUS: comm_type 0, expected 1 (topic), 2 (request) or 3 (reply)");
}

TEST(SimpleMessageMalformed, BadReplyCode) {
  std::vector<uint8_t> b = Status();
  SetI32(&b, 12, 7);
  ExpectFault(b, DecodeFault::kBadHeader, "ctrl: ROBOT_STATUS: reply_code 7, expected 0, 1 or 2");
}

TEST(SimpleMessageMalformed, Truncated) {
  std::vector<uint8_t> b = Status();
  b.resize(30);
  ExpectFault(b, DecodeFault::kTruncated,
              "ctrl: ROBOT_STATUS: frame of 30 bytes, length field says 44");
  StreamDecoder d("state");
  d.Feed(b.data(), b.size());
  EXPECT_FALSE(d.Next());
  try {
    d.CheckEnd();
    ADD_FAILURE();
  } catch (const DecodeError& e) {
    EXPECT_EQ(std::string(e.what()), "state: stream ended inside a frame: 30 of 44 bytes");
  }
}

TEST(SimpleMessageMalformed, TrailingBytesInAFrame) {
  std::vector<uint8_t> b = Status();
  b.push_back(0);
  ExpectFault(b, DecodeFault::kSizeMismatch,
              "ctrl: ROBOT_STATUS: frame of 45 bytes, length field says 44",
              DecodeFault::kTruncated);  // a stream sees a good frame, then a partial one
}

TEST(SimpleMessageMalformed, NonFiniteJoint) {
  JointFeedback f;
  f.pos[3] = std::numeric_limits<float>::quiet_NaN();
  const std::vector<uint8_t> b = Encode(Topic(f));
  ExpectFault(b, DecodeFault::kBadValue, "ctrl: JOINT_FEEDBACK: pos[3] is not finite");
}

TEST(SimpleMessageMalformed, ValidFieldsOutsideTheMask) {
  JointTrajPtFull p;
  p.valid_fields = 0x10;
  const std::vector<uint8_t> b = Encode(Request(p));
  ExpectFault(b, DecodeFault::kBadValue,
              "ctrl: JOINT_TRAJ_PT_FULL: valid_fields 16 has bits outside 0x0f");
}

TEST(SimpleMessageMalformed, ExGroupCount) {
  std::vector<uint8_t> b = Encode(Topic(JointFeedbackEx{{Point(0, 0)}}));
  SetI32(&b, 16, 5);
  ExpectFault(b, DecodeFault::kBadValue,
              "ctrl: JOINT_FEEDBACK_EX: number_of_valid_groups 5, expected 1 to 4");
  std::vector<uint8_t> t = Encode(Request(JointTrajPtFullEx{0, {Point(0, 0), Point(1, 0)}}));
  SetI32(&t, 16, 3);  // says three groups, carries two
  ExpectFault(t, DecodeFault::kSizeMismatch,
              "ctrl: JOINT_TRAJ_PT_FULL_EX: body of 272 bytes for 3 groups, expected 404 or 536");
}

TEST(SimpleMessageMalformed, StreamStaysFailedAfterAnError) {
  std::vector<uint8_t> b = Status();
  SetI32(&b, 4, 99);
  const std::vector<uint8_t> good = Status();
  StreamDecoder d("state");
  d.Feed(b.data(), b.size());
  d.Feed(good.data(), good.size());
  EXPECT_THROW(d.Next(), DecodeError);
  EXPECT_THROW(d.Next(), DecodeError);  // no resynchronising on the good frame after it
  EXPECT_THROW(d.CheckEnd(), DecodeError);
}

TEST(SimpleMessageMalformed, BadLengthIsReportedBeforeTheBodyArrives) {
  std::vector<uint8_t> b(4);
  SetI32(&b, 0, 100000);
  StreamDecoder d("state");
  d.Feed(b.data(), b.size());
  EXPECT_THROW(d.Next(), DecodeError);
}

TEST(SimpleMessage, EncodeRefusesAnExWithoutGroups) {
  EXPECT_THROW(Encode(Request(JointTrajPtFullEx{0, {}})), cb::Error);
  std::vector<GroupPoint> five(5);
  EXPECT_THROW(Encode(Topic(JointFeedbackEx{five})), cb::Error);
}

TEST(SimpleMessage, DescribesResults) {
  EXPECT_EQ(DescribeResult(0, 0), "SUCCESS");
  EXPECT_EQ(DescribeResult(1, 0), "BUSY");
  EXPECT_EQ(DescribeResult(3, 3011), "INVALID (3011 INVALID_DATA_START_POS)");
  EXPECT_EQ(DescribeResult(5, 5003), "NOT_READY (5003 ESTOP)");
  EXPECT_EQ(DescribeResult(9, 12), "result 9 (subcode 12)");
  EXPECT_EQ(CommandName(200121), "START_TRAJ_MODE");
  EXPECT_EQ(TypeName(2017), "JOINT_FEEDBACK_EX");
}

}  // namespace
}  // namespace cb::hardware::sm
