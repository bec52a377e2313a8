// Fuzzes the simple_message decoder of the Motoman controller link (hardware/simple_message/,
// docs/hardware.md). The input is a byte stream from the controller. Contract: DecodeFrame and
// StreamDecoder return messages or throw DecodeError, nothing else; the stream gives the same
// messages and the same error whatever the chunking; every decoded message re-encodes to bytes
// that decode to the same message.

#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "hardware/simple_message/decoder.h"

namespace {

using cb::hardware::sm::DecodeError;
using cb::hardware::sm::Message;
using cb::hardware::sm::StreamDecoder;

struct Decoded {
  std::vector<Message> messages;
  std::optional<std::string> error;
};

// feeds `data` in chunks of `chunk` bytes (0: growing 1, 2, 3, ... 7, 1, ...)
Decoded DecodeStream(const uint8_t* data, size_t size, size_t chunk) {
  StreamDecoder d("fuzz");
  Decoded out;
  size_t pos = 0, k = 0;
  try {
    while (pos < size) {
      const size_t n = std::min(size - pos, chunk ? chunk : 1 + (k++ % 7));
      d.Feed(data + pos, n);
      pos += n;
      while (auto m = d.Next()) out.messages.push_back(*m);
    }
    d.CheckEnd();
  } catch (const DecodeError& e) {
    out.error = e.what();
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    cb::hardware::sm::DecodeFrame(data, size, "fuzz");
  } catch (const DecodeError&) {
  }
  const Decoded whole = DecodeStream(data, size, size ? size : 1);
  const Decoded bytes = DecodeStream(data, size, 1);
  const Decoded mixed = DecodeStream(data, size, 0);
  // an error may be seen earlier with small chunks (the header is checked before the body
  // arrives), so the messages before it agree and the error is the same
  if (whole.messages != bytes.messages || whole.messages != mixed.messages) std::abort();
  if (whole.error != bytes.error || whole.error != mixed.error) std::abort();
  for (const Message& m : whole.messages) {
    const std::vector<uint8_t> b = cb::hardware::sm::Encode(m);
    if (cb::hardware::sm::DecodeFrame(b.data(), b.size(), "re-encoded") != m) std::abort();
  }
  return 0;
}
