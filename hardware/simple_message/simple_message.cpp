#include "hardware/simple_message/simple_message.h"

#include <iterator>

#include "cell/error.h"
#include "hardware/simple_message/wire_format.h"

namespace cb::hardware::sm {

using wire::PutF32;
using wire::PutI32;

Message Topic(Body body) { return {CommType::kTopic, ReplyCode::kInvalid, std::move(body)}; }
Message Request(Body body) { return {CommType::kRequest, ReplyCode::kInvalid, std::move(body)}; }
Message Reply(Body body, ReplyCode code) { return {CommType::kReply, code, std::move(body)}; }

MsgType TypeOf(const Body& body) {
  static constexpr MsgType kTypes[] = {
      MsgType::kJointPosition,  MsgType::kRobotStatus,     MsgType::kJointTrajPtFull,
      MsgType::kJointFeedback,  MsgType::kMotoMotionCtrl,  MsgType::kMotoMotionReply,
      MsgType::kJointTrajPtFullEx, MsgType::kJointFeedbackEx, MsgType::kMotoReadSingleIo,
      MsgType::kMotoReadSingleIoReply, MsgType::kMotoWriteSingleIo,
      MsgType::kMotoWriteSingleIoReply};
  static_assert(std::size(kTypes) == std::variant_size_v<Body>);
  return kTypes[body.index()];
}

std::string TypeName(int32_t t) {
  switch (static_cast<MsgType>(t)) {
    case MsgType::kJointPosition: return "JOINT_POSITION";
    case MsgType::kRobotStatus: return "ROBOT_STATUS";
    case MsgType::kJointTrajPtFull: return "JOINT_TRAJ_PT_FULL";
    case MsgType::kJointFeedback: return "JOINT_FEEDBACK";
    case MsgType::kMotoMotionCtrl: return "MOTO_MOTION_CTRL";
    case MsgType::kMotoMotionReply: return "MOTO_MOTION_REPLY";
    case MsgType::kJointTrajPtFullEx: return "JOINT_TRAJ_PT_FULL_EX";
    case MsgType::kJointFeedbackEx: return "JOINT_FEEDBACK_EX";
    case MsgType::kMotoReadSingleIo: return "MOTO_READ_SINGLE_IO";
    case MsgType::kMotoReadSingleIoReply: return "MOTO_READ_SINGLE_IO_REPLY";
    case MsgType::kMotoWriteSingleIo: return "MOTO_WRITE_SINGLE_IO";
    case MsgType::kMotoWriteSingleIoReply: return "MOTO_WRITE_SINGLE_IO_REPLY";
  }
  return "type " + std::to_string(t);
}

std::string CommandName(int32_t c) {
  switch (static_cast<Command>(c)) {
    case Command::kCheckMotionReady: return "CHECK_MOTION_READY";
    case Command::kStopMotion: return "STOP_MOTION";
    case Command::kStartTrajMode: return "START_TRAJ_MODE";
    case Command::kStopTrajMode: return "STOP_TRAJ_MODE";
  }
  if (c == static_cast<int32_t>(MsgType::kJointTrajPtFull) ||
      c == static_cast<int32_t>(MsgType::kJointTrajPtFullEx))
    return TypeName(c);
  return "command " + std::to_string(c);
}

namespace {

const char* SubcodeName(int32_t s) {
  switch (s) {
    case subcode::kInvalidUnspecified: return "INVALID_UNSPECIFIED";
    case subcode::kInvalidMsgSize: return "INVALID_MSGSIZE";
    case subcode::kInvalidMsgHeader: return "INVALID_MSGHEADER";
    case subcode::kInvalidMsgType: return "INVALID_MSGTYPE";
    case subcode::kInvalidGroupNo: return "INVALID_GROUPNO";
    case subcode::kInvalidSequence: return "INVALID_SEQUENCE";
    case subcode::kInvalidCommand: return "INVALID_COMMAND";
    case subcode::kInvalidData: return "INVALID_DATA";
    case subcode::kInvalidDataStartPos: return "INVALID_DATA_START_POS";
    case subcode::kInvalidDataPosition: return "INVALID_DATA_POSITION";
    case subcode::kInvalidDataSpeed: return "INVALID_DATA_SPEED";
    case subcode::kInvalidDataAccel: return "INVALID_DATA_ACCEL";
    case subcode::kInvalidDataInsufficient: return "INVALID_DATA_INSUFFICIENT";
    case subcode::kInvalidDataTime: return "INVALID_DATA_TIME";
    case subcode::kNotReadyUnspecified: return "UNSPECIFIED";
    case subcode::kNotReadyAlarm: return "ALARM";
    case subcode::kNotReadyError: return "ERROR";
    case subcode::kNotReadyEstop: return "ESTOP";
    case subcode::kNotReadyNotPlay: return "NOT_PLAY";
    case subcode::kNotReadyNotRemote: return "NOT_REMOTE";
    case subcode::kNotReadyServoOff: return "SERVO_OFF";
    case subcode::kNotReadyHold: return "HOLD";
    case subcode::kNotReadyNotStarted: return "NOT_STARTED";
    case subcode::kNotReadyWaitingRos: return "WAITING_ROS";
  }
  return nullptr;
}

const char* ResultName(int32_t r) {
  switch (static_cast<Result>(r)) {
    case Result::kSuccess: return "SUCCESS";
    case Result::kBusy: return "BUSY";
    case Result::kFailure: return "FAILURE";
    case Result::kInvalid: return "INVALID";
    case Result::kAlarm: return "ALARM";
    case Result::kNotReady: return "NOT_READY";
    case Result::kMpFailure: return "MP_FAILURE";
  }
  return nullptr;
}

void PutJoints(std::vector<uint8_t>* out, const JointArray& a) {
  for (float v : a) PutF32(out, v);
}

void PutGroupPoint(std::vector<uint8_t>* out, const GroupPoint& g) {
  PutI32(out, g.group);
  PutI32(out, g.valid_fields);
  PutF32(out, g.time);
  PutJoints(out, g.pos);
  PutJoints(out, g.vel);
  PutJoints(out, g.acc);
}

void CheckGroupCount(size_t n, const char* type) {
  if (n < 1 || n > static_cast<size_t>(kMaxGroups))
    throw cb::Error(std::string("simple_message encode: ") + type + ": " + std::to_string(n) +
                    " groups, expected 1 to " + std::to_string(kMaxGroups));
}

struct BodyWriter {
  std::vector<uint8_t>* out;
  void operator()(const JointPosition& m) const {
    PutI32(out, m.sequence);
    PutJoints(out, m.joints);
  }
  void operator()(const RobotStatus& m) const {
    for (int32_t v : {m.drives_powered, m.e_stopped, m.error_code, m.in_error, m.in_motion,
                      m.mode, m.motion_possible})
      PutI32(out, v);
  }
  void operator()(const JointTrajPtFull& m) const {
    PutI32(out, m.group);
    PutI32(out, m.sequence);
    PutI32(out, m.valid_fields);
    PutF32(out, m.time);
    PutJoints(out, m.pos);
    PutJoints(out, m.vel);
    PutJoints(out, m.acc);
  }
  void operator()(const JointFeedback& m) const {
    PutGroupPoint(out, {m.group, m.valid_fields, m.time, m.pos, m.vel, m.acc});
  }
  void operator()(const MotionCtrl& m) const {
    PutI32(out, m.group);
    PutI32(out, m.sequence);
    PutI32(out, m.command);
    PutJoints(out, m.data);
  }
  void operator()(const MotionReply& m) const {
    for (int32_t v : {m.group, m.sequence, m.command, m.result, m.subcode}) PutI32(out, v);
    PutJoints(out, m.data);
  }
  void operator()(const JointTrajPtFullEx& m) const {
    CheckGroupCount(m.groups.size(), "JOINT_TRAJ_PT_FULL_EX");
    PutI32(out, static_cast<int32_t>(m.groups.size()));
    PutI32(out, m.sequence);
    for (const GroupPoint& g : m.groups) PutGroupPoint(out, g);  // only the valid groups
  }
  void operator()(const JointFeedbackEx& m) const {
    CheckGroupCount(m.groups.size(), "JOINT_FEEDBACK_EX");
    PutI32(out, static_cast<int32_t>(m.groups.size()));
    for (const GroupPoint& g : m.groups) PutGroupPoint(out, g);
    // MotoROS always sends all four slots, the unused ones zero
    out->resize(out->size() + (kMaxGroups - m.groups.size()) * kGroupPointBytes, 0);
  }
  void operator()(const ReadSingleIo& m) const { PutI32(out, m.address); }
  void operator()(const ReadSingleIoReply& m) const {
    PutI32(out, m.value);
    PutI32(out, m.result);
  }
  void operator()(const WriteSingleIo& m) const {
    PutI32(out, m.address);
    PutI32(out, m.value);
  }
  void operator()(const WriteSingleIoReply& m) const { PutI32(out, m.result); }
};

}  // namespace

std::string DescribeResult(int32_t result, int32_t sub) {
  const char* r = ResultName(result);
  std::string s = r ? r : "result " + std::to_string(result);
  if (result == static_cast<int32_t>(Result::kSuccess) ||
      (result == static_cast<int32_t>(Result::kBusy) && sub == 0))
    return s;
  const char* n = SubcodeName(sub);
  if (r == nullptr) return s + " (subcode " + std::to_string(sub) + ")";
  return s + " (" + std::to_string(sub) + (n ? std::string(" ") + n : std::string()) + ")";
}

std::vector<uint8_t> Encode(const Message& m) {
  std::vector<uint8_t> out;
  out.reserve(16 + kMaxLength);
  PutI32(&out, 0);  // length, patched below
  PutI32(&out, static_cast<int32_t>(TypeOf(m.body)));
  PutI32(&out, static_cast<int32_t>(m.comm));
  PutI32(&out, static_cast<int32_t>(m.reply));
  std::visit(BodyWriter{&out}, m.body);
  const uint32_t length = static_cast<uint32_t>(out.size() - 4);
  for (int i = 0; i < 4; ++i) out[i] = static_cast<uint8_t>(length >> (8 * i));
  return out;
}

}  // namespace cb::hardware::sm
