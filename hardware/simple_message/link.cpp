#include "hardware/simple_message/link.h"

#include <chrono>

namespace cb::hardware::sm {

void Link::Send(const Message& m, double timeout) { SendRaw(Encode(m), timeout); }

void Link::SendRaw(const std::vector<uint8_t>& bytes, double timeout) {
  stream_.WriteAll(bytes.data(), bytes.size(), timeout);
}

std::optional<Message> Link::Receive(double timeout) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout));
  uint8_t buffer[1024];
  for (;;) {
    if (auto m = decoder_.Next()) return m;
    const double left = std::chrono::duration<double>(deadline - Clock::now()).count();
    if (left <= 0) return std::nullopt;
    size_t got = 0;
    const net::ReadStatus s = stream_.ReadSome(buffer, sizeof(buffer), left, &got);
    if (s == net::ReadStatus::kTimeout) return std::nullopt;
    if (s == net::ReadStatus::kClosed) {
      if (decoder_.buffered() > 0) {
        try {
          decoder_.CheckEnd();
        } catch (const DecodeError& e) {
          throw ConnectionClosed(std::string(e.what()) + " (the peer closed the connection)");
        }
      }
      throw ConnectionClosed(peer() + ": connection closed by the peer");
    }
    decoder_.Feed(buffer, got);
  }
}

}  // namespace cb::hardware::sm
