#include "cell/io/hardware_yaml.h"

#include "cell/error.h"
#include "cell/io/yaml_fields.h"

namespace cb::io {
namespace {

using yaml_fields::As;
using yaml_fields::OnlyKnown;
using yaml_fields::Resolve;
using yaml_fields::Where;

HardwareSpec::Camera ReadCamera(const std::string& path, const YAML::Node& n,
                                const std::string& field) {
  if (!n.IsMap()) throw Error(Where(path, n) + ": field '" + field + "': expected a map");
  OnlyKnown(path, n, {"port", "serial", "model"});
  HardwareSpec::Camera c;
  if (n["port"]) c.port = As<std::string>(path, n["port"], field + ".port", "a libgphoto2 port");
  if (n["serial"])
    c.serial = As<std::string>(path, n["serial"], field + ".serial", "a serial number");
  if (n["model"]) c.model = As<std::string>(path, n["model"], field + ".model", "a model name");
  if (c.port.empty() == c.serial.empty())
    throw Error(Where(path, n) + ": field '" + field + "': give exactly one of port and serial");
  return c;
}

}  // namespace

void ReadHardwareYaml(const std::string& path, const YAML::Node& node, HardwareSpec* spec) {
  if (!node.IsMap()) throw Error(Where(path, node) + ": field 'hardware': expected a map");
  OnlyKnown(path, node,
            {"host", "motion_port", "state_port", "io_port", "connect_timeout", "reply_timeout",
             "stale_after", "dry_run", "grippers", "left_camera", "right_camera",
             "stereo_calibration", "capture_timeout", "depth_range", "keep_out"});
  HardwareSpec h = *spec;
  auto num = [&](const char* key, double* out) {
    if (node[key]) *out = As<double>(path, node[key], std::string("hardware.") + key, "a number");
  };
  auto port = [&](const char* key, int* out) {
    if (node[key])
      *out = As<int>(path, node[key], std::string("hardware.") + key, "a port number");
  };
  if (node["host"]) h.host = As<std::string>(path, node["host"], "hardware.host", "a host name");
  port("motion_port", &h.motion_port);
  port("state_port", &h.state_port);
  port("io_port", &h.io_port);
  num("connect_timeout", &h.connect_timeout);
  num("reply_timeout", &h.reply_timeout);
  num("stale_after", &h.stale_after);
  num("capture_timeout", &h.capture_timeout);
  if (node["dry_run"]) h.dry_run = As<bool>(path, node["dry_run"], "hardware.dry_run", "true or false");
  if (const YAML::Node g = node["grippers"]) {
    if (!g.IsSequence())
      throw Error(Where(path, g) + ": field 'hardware.grippers': expected a list, one per arm");
    h.grippers.clear();
    for (size_t i = 0; i < g.size(); ++i) {
      const std::string f = "hardware.grippers[" + std::to_string(i) + "]";
      const YAML::Node e = g[i];
      if (!e.IsMap()) throw Error(Where(path, e) + ": field '" + f + "': expected a map");
      OnlyKnown(path, e, {"output", "close_value", "open_value", "touch_input", "touch_value",
                          "actuation_time"});
      HardwareSpec::Gripper gr;
      if (!e["output"]) throw Error(Where(path, e) + ": field '" + f + "': needs 'output'");
      gr.output = As<int>(path, e["output"], f + ".output", "an I/O address");
      if (e["close_value"]) gr.close_value = As<int>(path, e["close_value"], f + ".close_value", "a whole number");
      if (e["open_value"]) gr.open_value = As<int>(path, e["open_value"], f + ".open_value", "a whole number");
      if (e["touch_input"]) gr.touch_input = As<int>(path, e["touch_input"], f + ".touch_input", "an I/O address");
      if (e["touch_value"]) gr.touch_value = As<int>(path, e["touch_value"], f + ".touch_value", "a whole number");
      if (e["actuation_time"])
        gr.actuation_time = As<double>(path, e["actuation_time"], f + ".actuation_time", "a time [s]");
      h.grippers.push_back(gr);
    }
  }
  if (const YAML::Node k = node["keep_out"]) {
    if (!k.IsSequence())
      throw Error(Where(path, k) + ": field 'hardware.keep_out': expected a list of boxes");
    h.keep_out.clear();
    for (size_t i = 0; i < k.size(); ++i) {
      const std::string f = "hardware.keep_out[" + std::to_string(i) + "]";
      const YAML::Node e = k[i];
      if (!e.IsMap()) throw Error(Where(path, e) + ": field '" + f + "': expected a map");
      OnlyKnown(path, e, {"name", "min", "max"});
      HardwareSpec::KeepOut box;
      box.name = e["name"] ? As<std::string>(path, e["name"], f + ".name", "a name")
                           : "box " + std::to_string(i);
      for (const char* corner : {"min", "max"}) {
        const YAML::Node c = e[corner];
        if (!c || !c.IsSequence() || c.size() != 3)
          throw Error(Where(path, e) + ": field '" + f + "." + corner +
                      "': expected [x, y, z] in metres");
        auto& out = std::string(corner) == "min" ? box.min : box.max;
        for (int j = 0; j < 3; ++j)
          out[j] = As<double>(path, c[j], f + "." + corner, "a coordinate [m]");
      }
      h.keep_out.push_back(box);
    }
  }
  if (node["left_camera"]) h.left_camera = ReadCamera(path, node["left_camera"], "hardware.left_camera");
  if (node["right_camera"])
    h.right_camera = ReadCamera(path, node["right_camera"], "hardware.right_camera");
  if (node["stereo_calibration"])
    h.stereo_calibration = Resolve(path, As<std::string>(path, node["stereo_calibration"],
                                                         "hardware.stereo_calibration",
                                                         "a calibration file name"));
  if (const YAML::Node r = node["depth_range"]) {
    if (!r.IsSequence() || r.size() != 2)
      throw Error(Where(path, r) + ": field 'hardware.depth_range': expected [near, far] in metres");
    h.z_min = As<double>(path, r[0], "hardware.depth_range", "a distance [m]");
    h.z_max = As<double>(path, r[1], "hardware.depth_range", "a distance [m]");
  }
  std::string why;
  if (!h.IsValid(&why)) throw Error(Where(path, node) + ": " + why);
  *spec = h;
}

}  // namespace cb::io
