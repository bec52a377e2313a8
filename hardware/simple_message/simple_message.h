#pragma once
// The subset of the ROS-Industrial simple_message protocol that MotoROS (the DX100 controller's
// ROS server, thesis 2.1.3) speaks: typed messages and their little-endian wire form.
// docs/hardware.md lists every layout and the public sources they follow.
//
// A frame on the wire: int32 length (of header + body, the length field excluded), then the
// header (int32 msg_type, comm_type, reply_code), then the body. Every field is a
// little-endian int32 or IEEE-754 float32. Joint values are radians (and rad/s, rad/s^2) on the
// wire too; the float32 rounding is the only conversion.

#include <array>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace cb::hardware::sm {

/// Message types implemented (the numbers of the protocol).
enum class MsgType : int32_t {
  kJointPosition = 10,
  kRobotStatus = 13,
  kJointTrajPtFull = 14,
  kJointFeedback = 15,
  kMotoMotionCtrl = 2001,
  kMotoMotionReply = 2002,
  kMotoReadSingleIo = 2003,
  kMotoReadSingleIoReply = 2004,
  kMotoWriteSingleIo = 2005,
  kMotoWriteSingleIoReply = 2006,
  kJointTrajPtFullEx = 2016,
  kJointFeedbackEx = 2017,
};

enum class CommType : int32_t { kInvalid = 0, kTopic = 1, kRequest = 2, kReply = 3 };
enum class ReplyCode : int32_t { kInvalid = 0, kSuccess = 1, kFailure = 2 };

/// MOTO_MOTION_CTRL commands.
enum class Command : int32_t {
  kCheckMotionReady = 200101,
  kStopMotion = 200111,
  kStartTrajMode = 200121,
  kStopTrajMode = 200122,
};

/// MOTO_MOTION_REPLY results: 0 success, 1 busy (resend the same message), others abort.
enum class Result : int32_t {
  kSuccess = 0,
  kBusy = 1,
  kFailure = 2,
  kInvalid = 3,
  kAlarm = 4,
  kNotReady = 5,
  kMpFailure = 6,
};

/// Subcodes of an INVALID (3000-3017) or NOT_READY (5000-5012) result.
namespace subcode {
constexpr int32_t kInvalidUnspecified = 3000, kInvalidMsgSize = 3001, kInvalidMsgHeader = 3002,
                  kInvalidMsgType = 3003, kInvalidGroupNo = 3004, kInvalidSequence = 3005,
                  kInvalidCommand = 3006, kInvalidData = 3010, kInvalidDataStartPos = 3011,
                  kInvalidDataPosition = 3012, kInvalidDataSpeed = 3013,
                  kInvalidDataAccel = 3014, kInvalidDataInsufficient = 3015,
                  kInvalidDataTime = 3016;
constexpr int32_t kNotReadyUnspecified = 5000, kNotReadyAlarm = 5001, kNotReadyError = 5002,
                  kNotReadyEstop = 5003, kNotReadyNotPlay = 5004, kNotReadyNotRemote = 5005,
                  kNotReadyServoOff = 5006, kNotReadyHold = 5007, kNotReadyNotStarted = 5008,
                  kNotReadyWaitingRos = 5009;
}  // namespace subcode

/// valid_fields bits of trajectory points and feedback.
constexpr int32_t kValidTime = 1, kValidPosition = 2, kValidVelocity = 4, kValidAcceleration = 8;
constexpr int32_t kValidAll = kValidTime | kValidPosition | kValidVelocity | kValidAcceleration;

constexpr int kMaxJoints = 10;  ///< joint slots per group on the wire
constexpr int kMaxGroups = 4;   ///< control groups of a multi-group (_EX) message
using JointArray = std::array<float, kMaxJoints>;

/// JOINT_POSITION (10): sequence, joints[10].
struct JointPosition {
  int32_t sequence = 0;
  JointArray joints{};
  bool operator==(const JointPosition&) const = default;
};

/// ROBOT_STATUS (13). Tri-states are -1 unknown, 0 false, 1 true; mode -1 unknown, 1 manual
/// (teach), 2 auto (play).
struct RobotStatus {
  int32_t drives_powered = -1;
  int32_t e_stopped = -1;
  int32_t error_code = 0;  ///< the controller's alarm code
  int32_t in_error = -1;
  int32_t in_motion = -1;
  int32_t mode = -1;
  int32_t motion_possible = -1;
  bool operator==(const RobotStatus&) const = default;
};

/// JOINT_TRAJ_PT_FULL (14): one point of a streamed trajectory of one group.
struct JointTrajPtFull {
  int32_t group = 0;     ///< robot_id / control group, 0 = first
  int32_t sequence = 0;  ///< 0 = first point, which must be where the robot is
  int32_t valid_fields = kValidAll;
  float time = 0;  ///< [s] from the start of the trajectory
  JointArray pos{}, vel{}, acc{};
  bool operator==(const JointTrajPtFull&) const = default;
};

/// JOINT_FEEDBACK (15): one group's state.
struct JointFeedback {
  int32_t group = 0;
  int32_t valid_fields = kValidTime | kValidPosition;
  float time = 0;  ///< [s]
  JointArray pos{}, vel{}, acc{};
  bool operator==(const JointFeedback&) const = default;
};

/// MOTO_MOTION_CTRL (2001): a command; data is unused by the commands here.
struct MotionCtrl {
  int32_t group = 0;
  int32_t sequence = 0;
  int32_t command = 0;  ///< a Command
  JointArray data{};
  bool operator==(const MotionCtrl&) const = default;
};

/// MOTO_MOTION_REPLY (2002): the answer to a MOTION_CTRL or a trajectory point; `command` is
/// the command answered, or the message type (14, 2016) for a trajectory point.
struct MotionReply {
  int32_t group = 0;
  int32_t sequence = 0;
  int32_t command = 0;
  int32_t result = 0;  ///< a Result
  int32_t subcode = 0;
  JointArray data{};
  bool operator==(const MotionReply&) const = default;
};

/// I/O replies' result_code: 0 failure, 1 success (motoman_driver's io_ctrl_reply).
enum class IoResult : int32_t { kFailure = 0, kSuccess = 1 };

/// MOTO_READ_SINGLE_IO (2003): read the I/O element at `address` (the controller's plain
/// base-10 address, as the pendant shows it). Served on MotoROS's I/O port (50242).
struct ReadSingleIo {
  int32_t address = 0;
  bool operator==(const ReadSingleIo&) const = default;
};

/// MOTO_READ_SINGLE_IO_REPLY (2004).
struct ReadSingleIoReply {
  int32_t value = 0;
  int32_t result = 0;  ///< an IoResult
  bool operator==(const ReadSingleIoReply&) const = default;
};

/// MOTO_WRITE_SINGLE_IO (2005): set the I/O element at `address` to `value`.
struct WriteSingleIo {
  int32_t address = 0;
  int32_t value = 0;
  bool operator==(const WriteSingleIo&) const = default;
};

/// MOTO_WRITE_SINGLE_IO_REPLY (2006).
struct WriteSingleIoReply {
  int32_t result = 0;  ///< an IoResult
  bool operator==(const WriteSingleIoReply&) const = default;
};

/// One group's part of a multi-group point or feedback (JOINT_TRAJ_PT_FULL_EX / _FEEDBACK_EX).
struct GroupPoint {
  int32_t group = 0;
  int32_t valid_fields = kValidAll;
  float time = 0;  ///< [s]
  JointArray pos{}, vel{}, acc{};
  bool operator==(const GroupPoint&) const = default;
};

/// JOINT_TRAJ_PT_FULL_EX (2016): number_of_valid_groups, sequence, then that many GroupPoints
/// (132 bytes each). The body holds exactly the valid groups, or all four slots.
struct JointTrajPtFullEx {
  int32_t sequence = 0;
  std::vector<GroupPoint> groups;  ///< 1 to 4
  bool operator==(const JointTrajPtFullEx&) const = default;
};

/// JOINT_FEEDBACK_EX (2017): number_of_valid_groups, then always four GroupPoint slots (the
/// unused ones zero).
struct JointFeedbackEx {
  std::vector<GroupPoint> groups;  ///< 1 to 4
  bool operator==(const JointFeedbackEx&) const = default;
};

using Body = std::variant<JointPosition, RobotStatus, JointTrajPtFull, JointFeedback, MotionCtrl,
                          MotionReply, JointTrajPtFullEx, JointFeedbackEx, ReadSingleIo,
                          ReadSingleIoReply, WriteSingleIo, WriteSingleIoReply>;

/// A message: header fields and a typed body (the body's type gives msg_type).
struct Message {
  CommType comm = CommType::kTopic;
  ReplyCode reply = ReplyCode::kInvalid;
  Body body;
  bool operator==(const Message&) const = default;
};

/// Convenience constructors: a topic (reply code INVALID, as MotoROS sends them), a request,
/// a reply (reply code SUCCESS unless given).
Message Topic(Body body);
Message Request(Body body);
Message Reply(Body body, ReplyCode code = ReplyCode::kSuccess);

/// The message type of a body.
MsgType TypeOf(const Body& body);
/// "JOINT_FEEDBACK", "MOTO_MOTION_REPLY", ...; "type 42" for a number outside the subset.
std::string TypeName(int32_t msg_type);
/// "CHECK_MOTION_READY", ...; "command 7" otherwise.
std::string CommandName(int32_t command);
/// A reply's result and subcode in words: "SUCCESS", "BUSY", "INVALID (3011
/// INVALID_DATA_START_POS)", "NOT_READY (5001 ALARM)", "result 9 (subcode 0)".
std::string DescribeResult(int32_t result, int32_t subcode);

/// Length of the fixed header (msg_type, comm_type, reply_code).
constexpr int32_t kHeaderBytes = 12;
/// Largest length field accepted: no message of the subset is longer (JOINT_TRAJ_PT_FULL_EX
/// with four groups is 12 + 8 + 4 x 132 = 548).
constexpr int32_t kMaxLength = 548;
/// Bytes of one GroupPoint on the wire: group, valid_fields, time, 30 floats.
constexpr int32_t kGroupPointBytes = 132;

/// Encodes a whole frame (length prefix included). Throws cb::Error for a body the wire cannot
/// carry (an _EX message with 0 or more than 4 groups).
std::vector<uint8_t> Encode(const Message& message);

}  // namespace cb::hardware::sm
