#include "hardware/net/tcp.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

#include "cell/error.h"

namespace cb::hardware::net {

namespace {

using Clock = std::chrono::steady_clock;

std::string Errno() { return std::strerror(errno); }

int Millis(double seconds) { return seconds <= 0 ? 0 : static_cast<int>(seconds * 1e3 + 0.999); }

double SecondsLeft(Clock::time_point deadline) {
  return std::chrono::duration<double>(deadline - Clock::now()).count();
}

void SetNonBlocking(int fd) { fcntl(fd, F_SETFL, fcntl(fd, F_GETFL, 0) | O_NONBLOCK); }

}  // namespace

TcpStream::TcpStream(TcpStream&& o) noexcept : fd_(o.fd_), peer_(std::move(o.peer_)) {
  o.fd_ = -1;
}

TcpStream& TcpStream::operator=(TcpStream&& o) noexcept {
  if (this != &o) {
    Close();
    fd_ = o.fd_;
    peer_ = std::move(o.peer_);
    o.fd_ = -1;
  }
  return *this;
}

TcpStream::~TcpStream() { Close(); }

void TcpStream::Close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void TcpStream::Shutdown() {
  if (fd_ >= 0) ::shutdown(fd_, SHUT_RDWR);
}

TcpStream TcpStream::Connect(const std::string& host, int port, double timeout,
                             const std::string& name) {
  const std::string peer = name + " " + host + ":" + std::to_string(port);
  if (port <= 0 || port > 65535) throw cb::Error(peer + ": connect: port out of range");
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  const int gai = getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &res);
  if (gai != 0 || res == nullptr)
    throw cb::Error(peer + ": connect: cannot resolve host: " + gai_strerror(gai));
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    freeaddrinfo(res);
    throw cb::Error(peer + ": connect: socket: " + Errno());
  }
  SetNonBlocking(fd);
  int rc = ::connect(fd, res->ai_addr, res->ai_addrlen);
  freeaddrinfo(res);
  if (rc != 0 && errno != EINPROGRESS) {
    const std::string e = Errno();
    ::close(fd);
    throw cb::Error(peer + ": connect: " + e);
  }
  if (rc != 0) {
    pollfd p{fd, POLLOUT, 0};
    rc = ::poll(&p, 1, Millis(timeout));
    if (rc == 0) {
      ::close(fd);
      throw cb::Error(peer + ": connect: no answer within " + std::to_string(timeout) + " s");
    }
    int err = 0;
    socklen_t len = sizeof(err);
    getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len);
    if (rc < 0 || err != 0) {
      ::close(fd);
      throw cb::Error(peer + ": connect: " + std::strerror(rc < 0 ? errno : err));
    }
  }
  const int one = 1;  // small request/reply messages: no Nagle delay
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
  return TcpStream(fd, peer);
}

void TcpStream::WriteAll(const uint8_t* data, size_t size, double timeout) {
  if (fd_ < 0) throw cb::Error(peer_ + ": write: not connected");
  const Clock::time_point deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout));
  size_t done = 0;
  while (done < size) {
    const ssize_t n = ::send(fd_, data + done, size - done, MSG_NOSIGNAL);
    if (n > 0) {
      done += static_cast<size_t>(n);
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)
      throw cb::Error(peer_ + ": write: " + Errno());
    const double left = SecondsLeft(deadline);
    if (left <= 0)
      throw cb::Error(peer_ + ": write: timed out after " + std::to_string(timeout) + " s");
    pollfd p{fd_, POLLOUT, 0};
    ::poll(&p, 1, Millis(left));
  }
}

ReadStatus TcpStream::ReadSome(uint8_t* buffer, size_t capacity, double timeout, size_t* got) {
  *got = 0;
  if (fd_ < 0) return ReadStatus::kClosed;
  pollfd p{fd_, POLLIN, 0};
  int rc;
  do {
    rc = ::poll(&p, 1, Millis(timeout));
  } while (rc < 0 && errno == EINTR);
  if (rc < 0) throw cb::Error(peer_ + ": read: " + Errno());
  if (rc == 0) return ReadStatus::kTimeout;
  const ssize_t n = ::recv(fd_, buffer, capacity, 0);
  if (n > 0) {
    *got = static_cast<size_t>(n);
    return ReadStatus::kData;
  }
  if (n == 0 || errno == ECONNRESET || errno == EPIPE || errno == ENOTCONN)
    return ReadStatus::kClosed;
  if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return ReadStatus::kTimeout;
  throw cb::Error(peer_ + ": read: " + Errno());
}

TcpListener::TcpListener(int port, const std::string& name) : name_(name) {
  fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw cb::Error(name + ": listen: socket: " + Errno());
  const int one = 1;
  setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0 || ::listen(fd_, 4) != 0) {
    const std::string e = Errno();
    Close();
    throw cb::Error(name + ": listen on 127.0.0.1:" + std::to_string(port) + ": " + e);
  }
  socklen_t len = sizeof(a);
  getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
  port_ = ntohs(a.sin_port);
  SetNonBlocking(fd_);
}

TcpListener::~TcpListener() { Close(); }

void TcpListener::Close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

TcpStream TcpListener::Accept(double timeout) {
  if (fd_ < 0) return {};
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, Millis(timeout)) <= 0) return {};
  const int fd = ::accept4(fd_, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
  if (fd < 0) return {};
  const int one = 1;
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
  return TcpStream(fd, name_ + " client");
}

}  // namespace cb::hardware::net
