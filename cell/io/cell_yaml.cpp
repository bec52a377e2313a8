#include "cell/io/cell_yaml.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "cell/error.h"
#include "cell/io/camera_yaml.h"
#include "cell/io/hardware_yaml.h"
#include "cell/io/yaml_fields.h"

namespace cb::io {
namespace {

namespace fs = std::filesystem;
using yaml_fields::As;
using yaml_fields::OnlyKnown;
using yaml_fields::Resolve;
using yaml_fields::Where;

// `stereo_head:` (docs/sensors.md); each value is checked at its own line.
void ReadStereoHead(const std::string& path, const YAML::Node& h, CellSpec* s) {
  if (s->sensor != SensorKind::kStereoHead)
    throw Error(Where(path, h) + ": field 'stereo_head': only for sensor: stereo-head");
  if (!h.IsMap()) throw Error(Where(path, h) + ": field 'stereo_head': expected a map");
  OnlyKnown(path, h, {"preset", "resolution", "focal", "baseline", "vergence_deg", "distortion",
                      "texture_seed", "depth_range", "image_noise"});
  StereoHeadSpec& o = s->stereo_head;
  auto positive = [&](const char* key, const char* field, const char* what) {
    const double v = As<double>(path, h[key], field, what);
    if (!(std::isfinite(v) && v > 0)) throw Error(Where(path, h[key]) + ": field '" + field +
                                                  "': expected " + what);
    return v;
  };
  if (h["preset"]) {
    const std::string p = As<std::string>(path, h["preset"], "stereo_head.preset",
                                          "scaled or clopema");
    if (p != "scaled" && p != "clopema")
      throw Error(Where(path, h["preset"]) + ": field 'stereo_head.preset': unknown preset '" +
                  p + "' (expected scaled or clopema)");
    o.full_resolution = p == "clopema";
  }
  if (const YAML::Node r = h["resolution"]) {
    const char* what = "[width, height] in pixels, each in [16, 8192]";
    if (!r.IsSequence() || r.size() != 2)
      throw Error(Where(path, r) + ": field 'stereo_head.resolution': expected " + what);
    std::array<int, 2> wh{};
    for (int k = 0; k < 2; ++k) {
      wh[k] = As<int>(path, r[k], "stereo_head.resolution", what);
      if (wh[k] < 16 || wh[k] > 8192)
        throw Error(Where(path, r) + ": field 'stereo_head.resolution': expected " + what);
    }
    o.resolution = wh;
  }
  if (h["focal"]) o.focal = positive("focal", "stereo_head.focal", "a focal length > 0 [px]");
  if (h["baseline"])
    o.baseline = positive("baseline", "stereo_head.baseline", "a length > 0 [m]");
  if (h["vergence_deg"]) {
    const char* what = "an angle in (-60, 60) degrees";
    const double v = As<double>(path, h["vergence_deg"], "stereo_head.vergence_deg", what);
    if (!(std::abs(v) < 60))
      throw Error(Where(path, h["vergence_deg"]) +
                  ": field 'stereo_head.vergence_deg': expected " + what);
    o.vergence = v * 3.14159265358979323846 / 180.0;
  }
  if (const YAML::Node d = h["distortion"]) {
    const char* what = "[k1, k2], each in (-1, 1)";
    if (!d.IsSequence() || d.size() != 2)
      throw Error(Where(path, d) + ": field 'stereo_head.distortion': expected " + what);
    for (int k = 0; k < 2; ++k) {
      o.distortion[k] = As<double>(path, d[k], "stereo_head.distortion", what);
      if (!(std::abs(o.distortion[k]) < 1))
        throw Error(Where(path, d) + ": field 'stereo_head.distortion': expected " + what);
    }
  }
  if (h["texture_seed"])
    o.texture_seed = As<std::uint32_t>(path, h["texture_seed"], "stereo_head.texture_seed",
                                       "a whole number in [0, 4294967295]");
  if (h["image_noise"]) {
    const char* what = "a standard deviation in [0, 64] grey levels";
    const double v = As<double>(path, h["image_noise"], "stereo_head.image_noise", what);
    if (!(v >= 0 && v <= 64))
      throw Error(Where(path, h["image_noise"]) + ": field 'stereo_head.image_noise': expected " +
                  what);
    o.image_noise = v;
  }
  if (const YAML::Node z = h["depth_range"]) {
    const char* what = "[min, max] in metres, 0 < min < max";
    if (!z.IsSequence() || z.size() != 2)
      throw Error(Where(path, z) + ": field 'stereo_head.depth_range': expected " + what);
    const double a = As<double>(path, z[0], "stereo_head.depth_range", what);
    const double b = As<double>(path, z[1], "stereo_head.depth_range", what);
    if (!(std::isfinite(a) && std::isfinite(b) && a > 0 && b > a))
      throw Error(Where(path, z) + ": field 'stereo_head.depth_range': expected " + what);
    o.depth_range = std::array<double, 2>{a, b};
  }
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
                         "sensor_seed", "sim", "hardware", "stereo_head"});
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
  if (const YAML::Node h = root["stereo_head"]) ReadStereoHead(path, h, &s);
  if (root["render_rgb"]) s.render_rgb = As<bool>(path, root["render_rgb"], "render_rgb", "true or false");
  if (const YAML::Node sim = root["sim"]) {
    if (!sim.IsMap()) throw Error(Where(path, sim) + ": field 'sim': expected a map");
    OnlyKnown(path, sim, {"freeze_speed", "solver_iterations", "table_size", "grip_normal_force",
                          "mask"});
    if (sim["mask"]) s.simulator_mask = As<bool>(path, sim["mask"], "sim.mask", "true or false");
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
  if (const YAML::Node hw = root["hardware"]) {
    HardwareSpec h = s.hardware.value_or(HardwareSpec{});
    ReadHardwareYaml(path, hw, &h);
    s.hardware = h;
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
