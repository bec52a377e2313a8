#include "hardware/simple_message/decoder.h"

#include <cmath>

#include "hardware/simple_message/wire_format.h"

namespace cb::hardware::sm {

using wire::GetF32;
using wire::GetI32;

const char* ToString(DecodeFault f) {
  switch (f) {
    case DecodeFault::kBadLength: return "bad length";
    case DecodeFault::kUnknownType: return "unknown type";
    case DecodeFault::kBadHeader: return "bad header";
    case DecodeFault::kSizeMismatch: return "size mismatch";
    case DecodeFault::kBadValue: return "bad value";
    case DecodeFault::kTruncated: return "truncated";
  }
  return "?";
}

namespace {

[[noreturn]] void Fail(DecodeFault f, const std::string& source, const std::string& what) {
  throw DecodeError(f, source + ": " + what);
}

/// Checks the length field alone.
void CheckLength(int32_t length, const std::string& source) {
  if (length < kHeaderBytes || length > kMaxLength)
    Fail(DecodeFault::kBadLength, source,
         "length field " + std::to_string(length) + ", expected " +
             std::to_string(kHeaderBytes) + " to " + std::to_string(kMaxLength));
}

bool KnownType(int32_t t) {
  switch (static_cast<MsgType>(t)) {
    case MsgType::kJointPosition: case MsgType::kRobotStatus: case MsgType::kJointTrajPtFull:
    case MsgType::kJointFeedback: case MsgType::kMotoMotionCtrl: case MsgType::kMotoMotionReply:
    case MsgType::kJointTrajPtFullEx: case MsgType::kJointFeedbackEx:
    case MsgType::kMotoReadSingleIo: case MsgType::kMotoReadSingleIoReply:
    case MsgType::kMotoWriteSingleIo: case MsgType::kMotoWriteSingleIoReply:
      return true;
  }
  return false;
}

/// Body size of a fixed-size type; -1 for JOINT_TRAJ_PT_FULL_EX (depends on its group count).
int32_t FixedBodyBytes(MsgType t) {
  switch (t) {
    case MsgType::kJointPosition: return 4 + 4 * kMaxJoints;
    case MsgType::kRobotStatus: return 7 * 4;
    case MsgType::kJointTrajPtFull: return 4 + kGroupPointBytes;
    case MsgType::kJointFeedback: return kGroupPointBytes;
    case MsgType::kMotoMotionCtrl: return 12 + 4 * kMaxJoints;
    case MsgType::kMotoMotionReply: return 20 + 4 * kMaxJoints;
    case MsgType::kJointTrajPtFullEx: return -1;
    case MsgType::kJointFeedbackEx: return 4 + kMaxGroups * kGroupPointBytes;
    case MsgType::kMotoReadSingleIo: return 4;
    case MsgType::kMotoReadSingleIoReply: return 8;
    case MsgType::kMotoWriteSingleIo: return 8;
    case MsgType::kMotoWriteSingleIoReply: return 4;
  }
  return -1;
}

/// Checks the header (and, for fixed-size types, the length): `p` points at msg_type.
MsgType CheckHeader(int32_t length, const uint8_t* p, const std::string& source) {
  const int32_t type = GetI32(p), comm = GetI32(p + 4), reply = GetI32(p + 8);
  if (!KnownType(type))
    Fail(DecodeFault::kUnknownType, source, "unknown message type " + std::to_string(type));
  const std::string name = TypeName(type);
  if (comm < 1 || comm > 3)
    Fail(DecodeFault::kBadHeader, source,
         name + ": comm_type " + std::to_string(comm) + ", expected 1 (topic), 2 (request) "
                "or 3 (reply)");
  if (reply < 0 || reply > 2)
    Fail(DecodeFault::kBadHeader, source,
         name + ": reply_code " + std::to_string(reply) + ", expected 0, 1 or 2");
  const MsgType t = static_cast<MsgType>(type);
  const int32_t body = FixedBodyBytes(t);
  if (body >= 0 && length != kHeaderBytes + body)
    Fail(DecodeFault::kSizeMismatch, source,
         name + ": length " + std::to_string(length) + ", expected " +
             std::to_string(kHeaderBytes + body) + " (header 12 + body " + std::to_string(body) +
             ")");
  return t;
}

/// Reads the body fields in order, checking values.
class Reader {
 public:
  Reader(const uint8_t* p, std::string context) : p_(p), context_(std::move(context)) {}
  int32_t I32() {
    const int32_t v = GetI32(p_);
    p_ += 4;
    return v;
  }
  float F32(const char* field, int index = -1) {
    const float v = GetF32(p_);
    p_ += 4;
    if (!std::isfinite(v))
      Fail(DecodeFault::kBadValue, context_,
           std::string(field) + (index >= 0 ? "[" + std::to_string(index) + "]" : "") +
               " is not finite");
    return v;
  }
  JointArray Joints(const char* field) {
    JointArray a;
    for (int i = 0; i < kMaxJoints; ++i) a[i] = F32(field, i);
    return a;
  }
  int32_t ValidFields() {
    const int32_t v = I32();
    if ((v & ~kValidAll) != 0)
      Fail(DecodeFault::kBadValue, context_,
           "valid_fields " + std::to_string(v) + " has bits outside 0x0f");
    return v;
  }
  GroupPoint Group() {
    GroupPoint g;
    g.group = I32();
    g.valid_fields = ValidFields();
    g.time = F32("time");
    g.pos = Joints("pos");
    g.vel = Joints("vel");
    g.acc = Joints("acc");
    return g;
  }
  void Skip(size_t n) { p_ += n; }
  void SetContext(std::string c) { context_ = std::move(c); }

 private:
  const uint8_t* p_;
  std::string context_;
};

int32_t GroupCount(int32_t n, const std::string& source, const std::string& name) {
  if (n < 1 || n > kMaxGroups)
    Fail(DecodeFault::kBadValue, source,
         name + ": number_of_valid_groups " + std::to_string(n) + ", expected 1 to " +
             std::to_string(kMaxGroups));
  return n;
}

}  // namespace

Message DecodeFrame(const uint8_t* data, size_t size, const std::string& source) {
  if (size < 4)
    Fail(DecodeFault::kTruncated, source,
         "frame of " + std::to_string(size) + " bytes has no complete length field");
  const int32_t length = GetI32(data);
  CheckLength(length, source);
  if (size < 4 + static_cast<size_t>(kHeaderBytes))
    Fail(DecodeFault::kTruncated, source,
         "frame of " + std::to_string(size) + " bytes has no complete header");
  const MsgType type = CheckHeader(length, data + 4, source);
  const std::string name = TypeName(static_cast<int32_t>(type));
  if (size != 4 + static_cast<size_t>(length))
    Fail(size < 4 + static_cast<size_t>(length) ? DecodeFault::kTruncated
                                                 : DecodeFault::kSizeMismatch,
         source,
         name + ": frame of " + std::to_string(size) + " bytes, length field says " +
             std::to_string(4 + length));

  Message m;
  m.comm = static_cast<CommType>(GetI32(data + 8));
  m.reply = static_cast<ReplyCode>(GetI32(data + 12));
  const int32_t body_bytes = length - kHeaderBytes;
  Reader r(data + 16, source + ": " + name);
  switch (type) {
    case MsgType::kJointPosition: {
      JointPosition b;
      b.sequence = r.I32();
      b.joints = r.Joints("joints");
      m.body = b;
      break;
    }
    case MsgType::kRobotStatus: {
      RobotStatus b;
      b.drives_powered = r.I32();
      b.e_stopped = r.I32();
      b.error_code = r.I32();
      b.in_error = r.I32();
      b.in_motion = r.I32();
      b.mode = r.I32();
      b.motion_possible = r.I32();
      m.body = b;
      break;
    }
    case MsgType::kJointTrajPtFull: {
      JointTrajPtFull b;
      b.group = r.I32();
      b.sequence = r.I32();
      b.valid_fields = r.ValidFields();
      b.time = r.F32("time");
      b.pos = r.Joints("pos");
      b.vel = r.Joints("vel");
      b.acc = r.Joints("acc");
      m.body = b;
      break;
    }
    case MsgType::kJointFeedback: {
      const GroupPoint g = r.Group();
      m.body = JointFeedback{g.group, g.valid_fields, g.time, g.pos, g.vel, g.acc};
      break;
    }
    case MsgType::kMotoMotionCtrl: {
      MotionCtrl b;
      b.group = r.I32();
      b.sequence = r.I32();
      b.command = r.I32();
      b.data = r.Joints("data");
      m.body = b;
      break;
    }
    case MsgType::kMotoMotionReply: {
      MotionReply b;
      b.group = r.I32();
      b.sequence = r.I32();
      b.command = r.I32();
      b.result = r.I32();
      b.subcode = r.I32();
      b.data = r.Joints("data");
      m.body = b;
      break;
    }
    case MsgType::kJointTrajPtFullEx: {
      // the body holds exactly the valid groups, or all four slots (MotoROS accepts both)
      if (body_bytes < 8)
        Fail(DecodeFault::kSizeMismatch, source,
             name + ": body of " + std::to_string(body_bytes) + " bytes, expected at least 8");
      JointTrajPtFullEx b;
      const int32_t n = GroupCount(r.I32(), source, name);
      const int32_t compact = 8 + n * kGroupPointBytes, full = 8 + kMaxGroups * kGroupPointBytes;
      if (body_bytes != compact && body_bytes != full)
        Fail(DecodeFault::kSizeMismatch, source,
             name + ": body of " + std::to_string(body_bytes) + " bytes for " +
                 std::to_string(n) + " groups, expected " + std::to_string(compact) + " or " +
                 std::to_string(full));
      b.sequence = r.I32();
      for (int i = 0; i < n; ++i) {
        r.SetContext(source + ": " + name + ": group slot " + std::to_string(i));
        b.groups.push_back(r.Group());
      }
      m.body = b;
      break;
    }
    case MsgType::kJointFeedbackEx: {
      JointFeedbackEx b;
      const int32_t n = GroupCount(r.I32(), source, name);
      for (int i = 0; i < n; ++i) {
        r.SetContext(source + ": " + name + ": group slot " + std::to_string(i));
        b.groups.push_back(r.Group());
      }
      m.body = b;  // the unused slots are not read
      break;
    }
    case MsgType::kMotoReadSingleIo:
      m.body = ReadSingleIo{r.I32()};
      break;
    case MsgType::kMotoReadSingleIoReply: {
      ReadSingleIoReply b;
      b.value = r.I32();
      b.result = r.I32();
      m.body = b;
      break;
    }
    case MsgType::kMotoWriteSingleIo: {
      WriteSingleIo b;
      b.address = r.I32();
      b.value = r.I32();
      m.body = b;
      break;
    }
    case MsgType::kMotoWriteSingleIoReply:
      m.body = WriteSingleIoReply{r.I32()};
      break;
  }
  return m;
}

void StreamDecoder::Feed(const uint8_t* data, size_t size) {
  if (start_ > 0 && start_ == buffer_.size()) {
    buffer_.clear();
    start_ = 0;
  } else if (start_ > 4096) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start_));
    start_ = 0;
  }
  buffer_.insert(buffer_.end(), data, data + size);
}

std::optional<Message> StreamDecoder::Next() {
  if (error_) throw *error_;
  try {
    const size_t avail = buffer_.size() - start_;
    if (avail < 4) return std::nullopt;
    const uint8_t* p = buffer_.data() + start_;
    const int32_t length = GetI32(p);
    CheckLength(length, source_);
    // the header is checked as soon as it is here, without waiting for the body
    if (avail >= 4 + static_cast<size_t>(kHeaderBytes)) CheckHeader(length, p + 4, source_);
    const size_t frame = 4 + static_cast<size_t>(length);
    if (avail < frame) return std::nullopt;
    Message m = DecodeFrame(p, frame, source_);
    start_ += frame;
    return m;
  } catch (const DecodeError& e) {
    error_ = e;
    throw;
  }
}

void StreamDecoder::CheckEnd() const {
  if (error_) throw *error_;
  const size_t avail = buffered();
  if (avail == 0) return;
  std::string expected;
  if (avail >= 4) {
    const int32_t length = GetI32(buffer_.data() + start_);
    expected = " of " + std::to_string(4 + static_cast<int64_t>(length));
  }
  throw DecodeError(DecodeFault::kTruncated, source_ + ": stream ended inside a frame: " +
                                                 std::to_string(avail) + expected + " bytes");
}

}  // namespace cb::hardware::sm
