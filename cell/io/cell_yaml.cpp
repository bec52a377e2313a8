#include "cell/io/cell_yaml.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <set>

#include "cell/error.h"
#include "cell/io/camera_yaml.h"

namespace cb::io {
namespace {

namespace fs = std::filesystem;

std::string Where(const std::string& path, const YAML::Node& n) {
  return path + ":" + std::to_string(n.Mark().line + 1);
}

void OnlyKnown(const std::string& path, const YAML::Node& map, const std::set<std::string>& known) {
  for (const auto& kv : map) {
    const std::string key = kv.first.as<std::string>();
    if (known.count(key)) continue;
    std::string list;
    for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
    throw Error(Where(path, kv.first) + ": unknown field '" + key + "' (expected one of: " + list +
                ")");
  }
}

template <class T>
T As(const std::string& path, const YAML::Node& n, const char* field, const char* expected) {
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    throw Error(Where(path, n) + ": field '" + field + "': expected " + expected);
  }
}

std::string Resolve(const std::string& path, const std::string& file) {
  const fs::path p(file);
  return p.is_absolute() ? file : (fs::path(path).parent_path() / p).lexically_normal().string();
}

}  // namespace

void ReadCellYaml(const std::string& path, CellSpec* spec) {
  if (!fs::exists(path)) throw Error(path + ": no such file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw Error(path + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: " + e.msg);
  }
  if (!root.IsMap()) throw Error(path + ": expected a map of cell fields");
  OnlyKnown(path, root, {"backend", "urdf", "camera", "camera_framing", "render_rgb", "sensor",
                         "sensor_seed", "sim"});
  CellSpec s = *spec;
  if (root["backend"]) s.backend = As<std::string>(path, root["backend"], "backend", "a string");
  if (root["urdf"])
    s.urdf = Resolve(path, As<std::string>(path, root["urdf"], "urdf", "a file name"));
  if (root["camera"])
    s.camera = ReadCameraYaml(Resolve(path, As<std::string>(path, root["camera"], "camera",
                                                             "a camera YAML file name")));
  if (root["camera_framing"]) {
    const std::string name = As<std::string>(path, root["camera_framing"], "camera_framing",
                                             "fixed or follow_cloth");
    try {
      s.camera_framing = CameraFramingFromName(name);
    } catch (const Error& e) {
      throw Error(Where(path, root["camera_framing"]) + ": field 'camera_framing': " + e.what());
    }
  }
  if (root["sensor"]) {
    const std::string name =
        As<std::string>(path, root["sensor"], "sensor", "ideal, xtion or stereo-head");
    try {
      s.sensor = SensorKindFromName(name);
    } catch (const Error& e) {
      throw Error(Where(path, root["sensor"]) + ": field 'sensor': " + e.what());
    }
  }
  if (root["sensor_seed"])
    s.sensor_seed = As<std::uint64_t>(path, root["sensor_seed"], "sensor_seed",
                                      "a non-negative whole number");
  if (root["render_rgb"]) s.render_rgb = As<bool>(path, root["render_rgb"], "render_rgb", "true or false");
  if (const YAML::Node sim = root["sim"]) {
    if (!sim.IsMap()) throw Error(Where(path, sim) + ": field 'sim': expected a map");
    OnlyKnown(path, sim, {"freeze_speed", "solver_iterations", "table_size", "grip_normal_force"});
    if (sim["table_size"]) {
      const YAML::Node t = sim["table_size"];
      if (!t.IsSequence() || t.size() != 2)
        throw Error(Where(path, t) + ": field 'sim.table_size': expected [x, y] in metres");
      s.table_size = std::array<double, 2>{As<double>(path, t[0], "sim.table_size", "a length [m]"),
                                           As<double>(path, t[1], "sim.table_size", "a length [m]")};
    }
    if (sim["freeze_speed"])
      s.freeze_speed = As<double>(path, sim["freeze_speed"], "sim.freeze_speed", "a speed [m/s]");
    if (sim["solver_iterations"])
      s.solver_iterations =
          As<int>(path, sim["solver_iterations"], "sim.solver_iterations", "a whole number");
    if (sim["grip_normal_force"])
      s.grip_normal_force = As<double>(path, sim["grip_normal_force"], "sim.grip_normal_force",
                                       "a force [N] (0 = rigid grasps)");
  }
  // the state is the suite's; check the rest with a placeholder state
  CellSpec check = s;
  check.state = {};
  check.state.material = "-";
  std::string why;
  if (!check.IsValid(&why)) throw Error(path + ": " + why);
  *spec = s;
}

}  // namespace cb::io
