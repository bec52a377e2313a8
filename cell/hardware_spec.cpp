#include "cell/hardware_spec.h"

#include <cmath>

namespace cb {

bool HardwareSpec::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why) *why = "hardware: " + m;
    return false;
  };
  if (host.empty()) return fail("host is empty");
  for (int p : {motion_port, state_port, io_port})
    if (p < 0 || p > 65535) return fail("ports must be in 0-65535");
  for (double t : {connect_timeout, reply_timeout, stale_after, capture_timeout})
    if (!(std::isfinite(t) && t > 0)) return fail("timeouts must be positive [s]");
  for (size_t i = 0; i < grippers.size(); ++i) {
    const Gripper& g = grippers[i];
    const std::string arm = "grippers[" + std::to_string(i) + "]: ";
    if (g.output < 0) return fail(arm + "output must be an address >= 0");
    if (g.close_value == g.open_value) return fail(arm + "close_value equals open_value");
    if (!(std::isfinite(g.actuation_time) && g.actuation_time >= 0))
      return fail(arm + "actuation_time must be >= 0 [s]");
  }
  for (const KeepOut& k : keep_out)
    for (int i = 0; i < 3; ++i)
      if (!(std::isfinite(k.min[i]) && std::isfinite(k.max[i]) && k.min[i] < k.max[i]))
        return fail("keep_out '" + k.name + "': min must be below max on every axis [m]");
  if (left_camera.has_value() != right_camera.has_value())
    return fail("give both cameras of the stereo head, or neither");
  for (const auto* c : {&left_camera, &right_camera})
    if (*c && (*c)->port.empty() == (*c)->serial.empty())
      return fail("a camera needs exactly one of port and serial");
  if (left_camera && stereo_calibration.empty())
    return fail("the stereo head needs its calibration file (stereo_calibration)");
  if (!(z_min > 0 && z_max > z_min && std::isfinite(z_max)))
    return fail("need 0 < z_min < z_max [m]");
  return true;
}

}  // namespace cb
