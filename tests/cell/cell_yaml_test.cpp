// The cell YAML: the committed file reads, fields override, relative paths resolve against the
// file's folder, and every mistake names the file, the line and the field.

#include "cell/io/cell_yaml.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cell/error.h"
#include "cell/io/camera_yaml.h"

namespace cb::io {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path Dir() {
  const fs::path d = fs::temp_directory_path() / "cb_cell_yaml_test" /
                     ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string Write(const fs::path& file, const std::string& text) {
  std::ofstream(file) << text;
  return file.string();
}

std::string ErrorOf(const std::string& path) {
  CellSpec s;
  try {
    ReadCellYaml(path, &s);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(CellYaml, TheCommittedCellReads) {
  CellSpec s;
  s.urdf = "keep.urdf";
  ReadCellYaml(std::string(CB_SOURCE_DIR) + "/scenes/cells/sim.yaml", &s);
  EXPECT_EQ(s.backend, "sim");
  EXPECT_FALSE(s.render_rgb);
  ASSERT_TRUE(s.freeze_speed.has_value());
  EXPECT_DOUBLE_EQ(*s.freeze_speed, 0.001);
  EXPECT_EQ(s.urdf, "keep.urdf");  // not in the file: kept
  EXPECT_FALSE(s.solver_iterations.has_value());
}

TEST(CellYaml, RelativePathsAreTakenFromTheFilesFolder) {
  const fs::path d = Dir();
  fs::create_directories(d / "cam");
  WriteCameraYaml((d / "cam" / "c.yaml").string(), CameraModel::DefaultOverhead(320, 240));
  const std::string f = Write(d / "cell.yaml",
                              "urdf: arms/robot.urdf\ncamera: cam/c.yaml\n"
                              "sim: {solver_iterations: 12}\n");
  CellSpec s;
  ReadCellYaml(f, &s);
  EXPECT_EQ(s.urdf, (d / "arms" / "robot.urdf").string());
  ASSERT_TRUE(s.camera.has_value());
  EXPECT_EQ(s.camera->width, 320);
  EXPECT_EQ(s.solver_iterations, 12);
}

TEST(CellYaml, MistakesNameTheFileLineAndField) {
  const fs::path d = Dir();
  std::string f = Write(d / "a.yaml", "backend: sim\ncolour: red\n");
  EXPECT_EQ(ErrorOf(f), f + ":2: unknown field 'colour' (expected one of: backend, camera, "
                            "camera_framing, hardware, render_rgb, sensor, sensor_seed, sim, "
                            "stereo_head, urdf)");
  f = Write(d / "b.yaml", "sim:\n  freeze_speed: fast\n");
  EXPECT_EQ(ErrorOf(f), f + ":2: field 'sim.freeze_speed': expected a speed [m/s]");
  f = Write(d / "c.yaml", "backend: hardware\n");
  EXPECT_EQ(ErrorOf(f), f + ": backend 'hardware' needs a 'hardware' section (controller, "
                            "grippers, cameras)");
  f = Write(d / "c2.yaml", "backend: robot\n");
  EXPECT_EQ(ErrorOf(f), f + ": backend must be 'sim', 'hardware' or 'emulated', got 'robot'");
  f = Write(d / "d.yaml", "sim:\n  solver_iterations: 0\n");
  EXPECT_EQ(ErrorOf(f), f + ": solver_iterations must be in [1, 1000]");
  f = Write(d / "e.yaml", "backend: [sim\n");
  EXPECT_THAT(ErrorOf(f), HasSubstr(f + ":"));
  EXPECT_THAT(ErrorOf(f), HasSubstr("malformed YAML"));
  EXPECT_EQ(ErrorOf((d / "absent.yaml").string()), (d / "absent.yaml").string() + ": no such file");
  f = Write(d / "g.yaml", "camera: nowhere.yaml\n");
  EXPECT_THAT(ErrorOf(f), HasSubstr("nowhere.yaml"));
  f = Write(d / "h.yaml", "camera_framing: orbit\n");
  EXPECT_EQ(ErrorOf(f), f + ":1: field 'camera_framing': camera framing 'orbit': expected fixed "
                            "or follow_cloth");
  f = Write(d / "i.yaml", "sim: {table_size: [4]}\n");
  EXPECT_THAT(ErrorOf(f), HasSubstr(f + ":1: field 'sim.table_size': expected [x, y] in metres"));
  f = Write(d / "j.yaml", "sim: {table_size: [4, -1]}\n");
  EXPECT_EQ(ErrorOf(f), f + ": table_size must be two lengths in (0, 100) m");
}

// Friction-limited grasps (docs/simulation.md "Grasps with friction"): sim.grip_normal_force.
TEST(CellYaml, GripNormalForceIsReadAndChecked) {
  CellSpec s;
  EXPECT_FALSE(s.grip_normal_force.has_value());  // rigid grasps unless asked
  ReadCellYaml(Write(Dir() / "grip.yaml", "sim: {grip_normal_force: 4}\n"), &s);
  ASSERT_TRUE(s.grip_normal_force.has_value());
  EXPECT_DOUBLE_EQ(*s.grip_normal_force, 4.0);
  const std::string f = Write(Dir() / "grip_bad.yaml", "sim: {grip_normal_force: -1}\n");
  EXPECT_EQ(ErrorOf(f), f + ": grip_normal_force must be >= 0 N");
}

TEST(CellYaml, FramingAndTableSizeAreRead) {
  const std::string f =
      Write(Dir() / "k.yaml", "camera_framing: follow_cloth\nsim: {table_size: [3.5, 2.5]}\n");
  CellSpec s;
  ReadCellYaml(f, &s);
  EXPECT_EQ(s.camera_framing, CameraFraming::kFollowCloth);
  ASSERT_TRUE(s.table_size.has_value());
  EXPECT_DOUBLE_EQ((*s.table_size)[0], 3.5);
  EXPECT_DOUBLE_EQ((*s.table_size)[1], 2.5);
}

// docs/sensors.md: the sensor is chosen by name; the default stays the ideal renderer.
TEST(CellYaml, SensorIsReadAndDefaultsToIdeal) {
  const fs::path d = Dir();
  CellSpec s;
  ReadCellYaml(Write(d / "none.yaml", "backend: sim\n"), &s);
  EXPECT_EQ(s.sensor, SensorKind::kIdeal);
  EXPECT_EQ(s.sensor_seed, 0u);
  ReadCellYaml(Write(d / "x.yaml", "sensor: xtion\nsensor_seed: 42\n"), &s);
  EXPECT_EQ(s.sensor, SensorKind::kXtion);
  EXPECT_EQ(s.sensor_seed, 42u);
  ReadCellYaml(Write(d / "s.yaml", "sensor: stereo-head\n"), &s);
  EXPECT_EQ(s.sensor, SensorKind::kStereoHead);
  EXPECT_FALSE(s.stereo_head.full_resolution);
  ReadCellYaml(Write(d / "i.yaml", "sensor: ideal\n"), &s);
  EXPECT_EQ(s.sensor, SensorKind::kIdeal);
}

TEST(CellYaml, BadSensorNamesTheFileAndTheField) {
  const fs::path d = Dir();
  std::string f = Write(d / "a.yaml", "backend: sim\nsensor: kinect9\n");
  EXPECT_EQ(ErrorOf(f), f + ":2: field 'sensor': unknown sensor 'kinect9' (expected ideal, xtion "
                            "or stereo-head)");
  f = Write(d / "b.yaml", "sensor: [xtion]\n");
  EXPECT_EQ(ErrorOf(f), f + ":1: field 'sensor': expected ideal, xtion or stereo-head");
  f = Write(d / "c.yaml", "sensor_seed: lots\n");
  EXPECT_EQ(ErrorOf(f), f + ":1: field 'sensor_seed': expected a non-negative whole number");
}

TEST(CellYaml, StereoHeadOptionsAreRead) {
  const fs::path d = Dir();
  CellSpec s;
  ReadCellYaml(Write(d / "h.yaml",
                     "sensor: stereo-head\n"
                     "stereo_head:\n"
                     "  preset: clopema\n"
                     "  resolution: [1232, 816]\n"
                     "  focal: 1500\n"
                     "  baseline: 0.25\n"
                     "  vergence_deg: 10\n"
                     "  distortion: [-0.05, 0.01]\n"
                     "  texture_seed: 7\n"
                     "  depth_range: [0.5, 1.5]\n"
                     "  image_noise: 1.5\n"),
               &s);
  const StereoHeadSpec& h = s.stereo_head;
  EXPECT_TRUE(h.full_resolution);
  EXPECT_EQ((*h.resolution)[0], 1232);
  EXPECT_EQ((*h.resolution)[1], 816);
  EXPECT_EQ(*h.focal, 1500);
  EXPECT_EQ(*h.baseline, 0.25);
  EXPECT_NEAR(*h.vergence, 10 * 3.14159265358979323846 / 180, 1e-15);
  EXPECT_EQ(h.distortion[0], -0.05);
  EXPECT_EQ(h.distortion[1], 0.01);
  EXPECT_EQ(h.texture_seed, 7u);
  EXPECT_EQ((*h.depth_range)[1], 1.5);
  EXPECT_EQ(h.image_noise, 1.5);
}

TEST(CellYaml, BadStereoHeadOptionsNameTheFileLineAndField) {
  const fs::path d = Dir();
  const std::string head = "sensor: stereo-head\nstereo_head:\n";
  std::string f = Write(d / "a.yaml", head + "  baseline: -0.2\n");
  EXPECT_EQ(ErrorOf(f), f + ":3: field 'stereo_head.baseline': expected a length > 0 [m]");
  f = Write(d / "b.yaml", head + "  resolution: [640]\n");
  EXPECT_EQ(ErrorOf(f), f + ":3: field 'stereo_head.resolution': expected [width, height] in "
                            "pixels, each in [16, 8192]");
  f = Write(d / "c.yaml", head + "  resolution: [99999, 480]\n");
  EXPECT_EQ(ErrorOf(f), f + ":3: field 'stereo_head.resolution': expected [width, height] in "
                            "pixels, each in [16, 8192]");
  f = Write(d / "d.yaml", head + "  preset: kinect\n");
  EXPECT_EQ(ErrorOf(f), f + ":3: field 'stereo_head.preset': unknown preset 'kinect' (expected "
                            "scaled or clopema)");
  f = Write(d / "e.yaml", head + "  vergence_deg: 90\n");
  EXPECT_EQ(ErrorOf(f), f + ":3: field 'stereo_head.vergence_deg': expected an angle in (-60, "
                            "60) degrees");
  f = Write(d / "f.yaml", head + "  focal: 500\n  distortion: [0.1, x]\n");
  EXPECT_EQ(ErrorOf(f), f + ":4: field 'stereo_head.distortion': expected [k1, k2], each in "
                            "(-1, 1)");
  f = Write(d / "g.yaml", head + "  depth_range: [1.4, 0.6]\n");
  EXPECT_EQ(ErrorOf(f), f + ":3: field 'stereo_head.depth_range': expected [min, max] in "
                            "metres, 0 < min < max");
  f = Write(d / "h.yaml", head + "  lens: nikkor\n");
  EXPECT_EQ(ErrorOf(f), f + ":3: unknown field 'lens' (expected one of: baseline, depth_range, "
                            "distortion, focal, image_noise, preset, resolution, texture_seed, "
                            "vergence_deg)");
  f = Write(d / "j.yaml", head + "  image_noise: -1\n");
  EXPECT_EQ(ErrorOf(f), f + ":3: field 'stereo_head.image_noise': expected a standard deviation "
                            "in [0, 64] grey levels");
  f = Write(d / "i.yaml", "sensor: xtion\nstereo_head:\n  baseline: 0.2\n");
  EXPECT_EQ(ErrorOf(f), f + ":3: field 'stereo_head': only for sensor: stereo-head");
}

TEST(CellYaml, HardwareSectionIsRead) {
  const fs::path d = Dir();
  CellSpec s;
  ReadCellYaml(Write(d / "hw.yaml",
                     "backend: hardware\n"
                     "hardware:\n"
                     "  host: 10.0.0.2\n"
                     "  reply_timeout: 2.5\n"
                     "  dry_run: true\n"
                     "  grippers:\n"
                     "    - {output: 10010, touch_input: 27010}\n"
                     "    - {output: 10011, touch_input: 27011, actuation_time: 0.2}\n"
                     "  left_camera: {port: 'usb:001,005'}\n"
                     "  right_camera: {serial: '6032451'}\n"
                     "  stereo_calibration: head.yaml\n"
                     "  depth_range: [0.6, 1.4]\n"
                     "  keep_out:\n"
                     "    - {name: head, min: [-0.3, -0.2, 0.9], max: [0.3, 0.2, 1.2]}\n"),
               &s);
  EXPECT_EQ(s.backend, "hardware");
  ASSERT_TRUE(s.hardware.has_value());
  const HardwareSpec& h = *s.hardware;
  EXPECT_EQ(h.host, "10.0.0.2");
  EXPECT_EQ(h.motion_port, 50240);  // MotoROS's defaults where not given
  EXPECT_EQ(h.io_port, 50242);
  EXPECT_DOUBLE_EQ(h.reply_timeout, 2.5);
  EXPECT_TRUE(h.dry_run);
  ASSERT_EQ(h.grippers.size(), 2u);
  EXPECT_EQ(h.grippers[1].touch_input, 27011);
  EXPECT_DOUBLE_EQ(h.grippers[1].actuation_time, 0.2);
  EXPECT_EQ(h.left_camera->port, "usb:001,005");
  EXPECT_EQ(h.right_camera->serial, "6032451");
  EXPECT_EQ(h.stereo_calibration, (d / "head.yaml").string());  // relative to the YAML
  EXPECT_DOUBLE_EQ(h.z_max, 1.4);
  ASSERT_EQ(h.keep_out.size(), 1u);
  EXPECT_EQ(h.keep_out[0].name, "head");
  EXPECT_DOUBLE_EQ(h.keep_out[0].max[2], 1.2);
}

TEST(CellYaml, HardwareMistakesNameTheFileLineAndField) {
  const fs::path d = Dir();
  std::string f = Write(d / "a.yaml", "hardware:\n  motion_port: fifty\n");
  EXPECT_EQ(ErrorOf(f), f + ":2: field 'hardware.motion_port': expected a port number");
  f = Write(d / "b.yaml", "hardware:\n  grippers:\n    - {touch_input: 3}\n");
  EXPECT_EQ(ErrorOf(f), f + ":3: field 'hardware.grippers[0]': needs 'output'");
  f = Write(d / "c.yaml", "hardware:\n  left_camera: {port: 'disk:/a', serial: '1'}\n");
  EXPECT_EQ(ErrorOf(f), f + ":2: field 'hardware.left_camera': give exactly one of port and "
                            "serial");
  f = Write(d / "d.yaml", "hardware:\n  left_camera: {port: 'disk:/a'}\n");
  EXPECT_EQ(ErrorOf(f), f + ":2: hardware: give both cameras of the stereo head, or neither");
  f = Write(d / "k.yaml", "hardware:\n  keep_out:\n    - {min: [0, 0, 1], max: [1, 1, 0.5]}\n");
  EXPECT_EQ(ErrorOf(f), f + ":2: hardware: keep_out 'box 0': min must be below max on every "
                            "axis [m]");
  f = Write(d / "e.yaml", "hardware:\n  gripper: []\n");
  EXPECT_NE(ErrorOf(f).find(f + ":2: unknown field 'gripper'"), std::string::npos) << ErrorOf(f);
}

TEST(SensorKind, NamesRoundTrip) {
  for (SensorKind k : {SensorKind::kIdeal, SensorKind::kXtion, SensorKind::kStereoHead})
    EXPECT_EQ(SensorKindFromName(SensorKindName(k)), k);
  EXPECT_THROW(SensorKindFromName("Xtion"), Error);
}

}  // namespace
}  // namespace cb::io
