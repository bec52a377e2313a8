#pragma once
// The grippers through the controller's I/O (thesis 2.1.2 and 4.6.1: the CloPeMa grippers are
// opened and closed by controller outputs, and their tactile sensor tells whether cloth is
// held). MotoROS serves single I/O elements on its I/O port (50242 in motoman_driver's
// io_relay) with MOTO_READ_SINGLE_IO / MOTO_WRITE_SINGLE_IO (docs/hardware.md, "Grippers").
// Which output closes which gripper and which input is its touch signal is configuration:
// a cell YAML names the addresses, as the pendant shows them.

#include <optional>
#include <string>
#include <vector>

#include "cell/action.h"
#include "hardware/simple_message/link.h"

namespace cb::hardware::motoman {

struct IoClientOptions {
  std::string host = "127.0.0.1";
  int port = 50242;              ///< MotoROS I/O server
  double connect_timeout = 2.0;  ///< [s]
  double reply_timeout = 1.0;    ///< [s]
  bool IsValid(std::string* why) const;
};

/// One request, one reply, on a connection opened on first use and closed on any fault (the
/// next call reconnects). Every failure is a cb::Error naming the server, the address and the
/// problem: "I/O 127.0.0.1:50242: MOTO_WRITE_SINGLE_IO address 10010: controller replied
/// FAILURE".
class IoClient {
 public:
  explicit IoClient(IoClientOptions options);
  int32_t Read(int32_t address);
  void Write(int32_t address, int32_t value);
  const IoClientOptions& options() const { return options_; }

 private:
  sm::Message Exchange(const sm::Message& request, const std::string& what);
  /// The request's reply of type ReplyBody with result SUCCESS, or a cb::Error.
  template <class ReplyBody>
  ReplyBody Ask(const sm::Message& request, const std::string& what);
  IoClientOptions options_;
  std::optional<sm::Link> link_;
};

/// One gripper's wiring.
struct GripperChannel {
  int32_t output = -1;       ///< the output that drives the fingers
  int32_t close_value = 1;   ///< written to close
  int32_t open_value = 0;    ///< written to open
  int32_t touch_input = -1;  ///< the tactile sensor's input; -1 = none (touch always false)
  int32_t touch_value = 1;   ///< the input's value while cloth is between the fingers
  double actuation_time = 0.5;  ///< [s] to wait after a command before the fingers are there
  bool IsValid(std::string* why) const;
};

/// The grippers of a cell, arm i on channel i.
class GripperIo {
 public:
  GripperIo(IoClient* io, std::vector<GripperChannel> channels);  ///< io not owned
  /// Opens or closes arm `arm`'s gripper and waits its actuation time; kNone does nothing.
  /// Throws cb::Error (the I/O's, or "no gripper channel for arm 2").
  void Command(int arm, GripperCommand command);
  /// The tactile signal now: cloth between the fingers.
  bool Touch(int arm);
  int arms() const { return static_cast<int>(channels_.size()); }

 private:
  const GripperChannel& Channel(int arm) const;
  IoClient* io_;
  std::vector<GripperChannel> channels_;
};

}  // namespace cb::hardware::motoman
