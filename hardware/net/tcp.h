#pragma once
// Minimal POSIX TCP with timeouts on connect, read, write and accept (no extra library): what
// the MotoROS clients and the emulated controller need (docs/hardware.md). Errors are cb::Error
// naming the peer ("motion 127.0.0.1:50240: connect: Connection refused").

#include <cstddef>
#include <cstdint>
#include <string>

namespace cb::hardware::net {

/// What a read returned.
enum class ReadStatus { kData, kTimeout, kClosed };

/// A connected stream socket; move-only, closed on destruction.
class TcpStream {
 public:
  TcpStream() = default;
  TcpStream(int fd, std::string peer) : fd_(fd), peer_(std::move(peer)) {}
  TcpStream(TcpStream&& o) noexcept;
  TcpStream& operator=(TcpStream&& o) noexcept;
  TcpStream(const TcpStream&) = delete;
  TcpStream& operator=(const TcpStream&) = delete;
  ~TcpStream();

  /// Connects within `timeout` [s]; throws cb::Error "<name> host:port: connect: ..." on
  /// refusal, timeout or a bad address. `name` says which link it is ("motion", "state").
  static TcpStream Connect(const std::string& host, int port, double timeout,
                           const std::string& name);

  /// Writes all bytes within `timeout` [s] in total; throws cb::Error on timeout or a closed
  /// peer (never raises SIGPIPE).
  void WriteAll(const uint8_t* data, size_t size, double timeout);
  /// Reads what is available (at most `capacity`), waiting at most `timeout` [s]; `*got` is the
  /// byte count for kData. Throws cb::Error on a socket error (reset counts as kClosed).
  ReadStatus ReadSome(uint8_t* buffer, size_t capacity, double timeout, size_t* got);
  /// Closes both directions now (a blocked reader in another thread wakes with kClosed).
  void Shutdown();
  void Close();
  bool is_open() const { return fd_ >= 0; }
  /// "motion 127.0.0.1:50240" for messages.
  const std::string& peer() const { return peer_; }

 private:
  int fd_ = -1;
  std::string peer_;
};

/// A listening socket on 127.0.0.1 (port 0: an ephemeral port, see port()).
class TcpListener {
 public:
  explicit TcpListener(int port, const std::string& name);
  ~TcpListener();
  TcpListener(const TcpListener&) = delete;
  TcpListener& operator=(const TcpListener&) = delete;
  int port() const { return port_; }
  /// Waits up to `timeout` [s] for a client; an unopened stream when none came.
  TcpStream Accept(double timeout);
  void Close();

 private:
  int fd_ = -1;
  int port_ = 0;
  std::string name_;
};

}  // namespace cb::hardware::net
