#pragma once
// A simple_message connection: a TCP stream with its stream decoder (docs/hardware.md). Used by
// the controller clients and by the emulated controller alike.

#include <optional>

#include "hardware/net/tcp.h"
#include "hardware/simple_message/decoder.h"

namespace cb::hardware::sm {

/// Why Receive() stopped: the peer closed the connection (between frames or inside one).
class ConnectionClosed : public cb::Error {
 public:
  using cb::Error::Error;
};

class Link {
 public:
  Link() : decoder_("") {}
  explicit Link(net::TcpStream stream)
      : stream_(std::move(stream)), decoder_(stream_.peer()) {}

  /// Encodes and writes one message within `timeout` [s]; throws cb::Error.
  void Send(const Message& m, double timeout);
  /// Writes raw bytes (the emulator's malformed-packet faults).
  void SendRaw(const std::vector<uint8_t>& bytes, double timeout);
  /// The next message, waiting at most `timeout` [s] for it; nullopt on timeout. Throws
  /// DecodeError for a malformed frame, ConnectionClosed when the peer closed (the message
  /// says whether a frame was cut: "... closed the connection inside a frame: 40 of 44 bytes").
  std::optional<Message> Receive(double timeout);
  bool is_open() const { return stream_.is_open(); }
  const std::string& peer() const { return stream_.peer(); }
  /// Wakes a Receive() blocked in another thread (it then throws ConnectionClosed).
  void Shutdown() { stream_.Shutdown(); }
  void Close() { stream_.Close(); }

 private:
  net::TcpStream stream_;
  StreamDecoder decoder_;
};

}  // namespace cb::hardware::sm
