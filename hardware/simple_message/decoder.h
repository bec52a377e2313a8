#pragma once
// Strict decoding of simple_message frames (docs/hardware.md): a frame whose length, type,
// header or values do not fit the subset of hardware/simple_message/simple_message.h is an
// error naming the source and what was wrong, never a guess.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cell/error.h"
#include "hardware/simple_message/simple_message.h"

namespace cb::hardware::sm {

/// What was wrong with a frame.
enum class DecodeFault {
  kBadLength,     ///< length field negative, shorter than the header or over kMaxLength
  kUnknownType,   ///< msg_type outside the subset
  kBadHeader,     ///< comm_type or reply_code outside their enums
  kSizeMismatch,  ///< length does not match the type's body size
  kBadValue,      ///< a field out of range (group count, valid_fields bits, non-finite float)
  kTruncated,     ///< the stream ended inside a frame
};

/// "bad length", "unknown type", ...
const char* ToString(DecodeFault fault);

/// A decoding error: a cb::Error whose message names the source, with the kind of fault.
class DecodeError : public cb::Error {
 public:
  DecodeError(DecodeFault fault, const std::string& what) : cb::Error(what), fault_(fault) {}
  DecodeFault fault() const { return fault_; }

 private:
  DecodeFault fault_;
};

/// Decodes one whole frame (length prefix included, nothing after it). Throws DecodeError
/// "<source>: <problem>", e.g. "state 127.0.0.1:50241: JOINT_FEEDBACK: length 100, expected
/// 144 (header 12 + body 132)".
Message DecodeFrame(const uint8_t* data, size_t size, const std::string& source);

/// Splits a byte stream (arriving in arbitrary chunks) into messages. After a DecodeError the
/// stream cannot be resynchronised (the length framing is lost): every later Next() throws the
/// same error again.
class StreamDecoder {
 public:
  explicit StreamDecoder(std::string source) : source_(std::move(source)) {}
  /// Appends received bytes.
  void Feed(const uint8_t* data, size_t size);
  /// The next complete message, nullopt when more bytes are needed; throws DecodeError as soon
  /// as a frame's length field or header is wrong (without waiting for its body).
  std::optional<Message> Next();
  /// Call when the stream has ended: throws DecodeError (kTruncated, "... stream ended inside
  /// a frame: 40 of 144 bytes") when a partial frame is buffered.
  void CheckEnd() const;
  /// Bytes buffered, not yet part of a returned message.
  size_t buffered() const { return buffer_.size() - start_; }
  const std::string& source() const { return source_; }

 private:
  std::string source_;
  std::vector<uint8_t> buffer_;
  size_t start_ = 0;
  std::optional<DecodeError> error_;
};

}  // namespace cb::hardware::sm
