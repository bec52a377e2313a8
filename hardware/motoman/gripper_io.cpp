#include "hardware/motoman/gripper_io.h"

#include <chrono>
#include <cmath>
#include <thread>

#include "cell/error.h"

namespace cb::hardware::motoman {

bool IoClientOptions::IsValid(std::string* why) const {
  if (host.empty() || port <= 0 || port > 65535 || !(connect_timeout > 0) ||
      !(reply_timeout > 0)) {
    if (why) *why = "I/O client: need a host, a port in 1-65535 and positive timeouts";
    return false;
  }
  return true;
}

IoClient::IoClient(IoClientOptions options) : options_(std::move(options)) {
  std::string why;
  if (!options_.IsValid(&why)) throw Error(why);
}

sm::Message IoClient::Exchange(const sm::Message& request, const std::string& what) {
  const std::string server = "I/O " + options_.host + ":" + std::to_string(options_.port);
  try {
    if (!link_ || !link_->is_open())
      link_.emplace(net::TcpStream::Connect(options_.host, options_.port,
                                            options_.connect_timeout, "I/O"));
    link_->Send(request, options_.reply_timeout);
    std::optional<sm::Message> reply = link_->Receive(options_.reply_timeout);
    if (!reply) {
      link_.reset();  // a late reply must not be taken for the next request's
      throw Error(server + ": " + what + ": no reply within " +
                  std::to_string(options_.reply_timeout) + " s");
    }
    return *reply;
  } catch (const sm::ConnectionClosed& e) {
    link_.reset();
    throw Error(server + ": " + what + ": " + e.what());
  } catch (const Error& e) {
    link_.reset();
    const std::string m = e.what();
    throw Error(m.rfind(server, 0) == 0 ? m : server + ": " + what + ": " + m);
  }
}

template <class ReplyBody>
ReplyBody IoClient::Ask(const sm::Message& request, const std::string& what) {
  const sm::Message m = Exchange(request, what);
  const auto* r = std::get_if<ReplyBody>(&m.body);
  const std::string server = "I/O " + options_.host + ":" + std::to_string(options_.port);
  if (!r) {
    link_.reset();  // out of step with the server: the next request reconnects
    throw Error(server + ": " + what + ": the server sent " +
                sm::TypeName(static_cast<int32_t>(sm::TypeOf(m.body))) + " instead of its reply");
  }
  if (r->result != static_cast<int32_t>(sm::IoResult::kSuccess))
    throw Error(server + ": " + what + ": controller replied FAILURE (result " +
                std::to_string(r->result) + ")");
  return *r;
}

int32_t IoClient::Read(int32_t address) {
  return Ask<sm::ReadSingleIoReply>(sm::Request(sm::ReadSingleIo{address}),
                                    "MOTO_READ_SINGLE_IO address " + std::to_string(address))
      .value;
}

void IoClient::Write(int32_t address, int32_t value) {
  Ask<sm::WriteSingleIoReply>(sm::Request(sm::WriteSingleIo{address, value}),
                              "MOTO_WRITE_SINGLE_IO address " + std::to_string(address) + " = " +
                                  std::to_string(value));
}

bool GripperChannel::IsValid(std::string* why) const {
  if (output < 0 || !(actuation_time >= 0 && std::isfinite(actuation_time)) ||
      close_value == open_value) {
    if (why)
      *why = "gripper channel: needs an output address >= 0, different open and close values "
             "and a finite actuation time >= 0";
    return false;
  }
  return true;
}

GripperIo::GripperIo(IoClient* io, std::vector<GripperChannel> channels)
    : io_(io), channels_(std::move(channels)) {
  for (size_t i = 0; i < channels_.size(); ++i) {
    std::string why;
    if (!channels_[i].IsValid(&why)) throw Error("arm " + std::to_string(i) + ": " + why);
  }
}

const GripperChannel& GripperIo::Channel(int arm) const {
  if (arm < 0 || arm >= arms()) throw Error("no gripper channel for arm " + std::to_string(arm));
  return channels_[arm];
}

void GripperIo::Command(int arm, GripperCommand command) {
  if (command == GripperCommand::kNone) return;
  const GripperChannel& c = Channel(arm);
  io_->Write(c.output, command == GripperCommand::kClose ? c.close_value : c.open_value);
  std::this_thread::sleep_for(std::chrono::duration<double>(c.actuation_time));
}

bool GripperIo::Touch(int arm) {
  const GripperChannel& c = Channel(arm);
  if (c.touch_input < 0) return false;
  return io_->Read(c.touch_input) == c.touch_value;
}

}  // namespace cb::hardware::motoman
