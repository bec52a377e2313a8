#include "cell_factory/make_cell.h"

#include <chrono>

#include <unistd.h>

#include <atomic>
#include <filesystem>

#include "cell/error.h"
#include "hardware/camera/stereo_head.h"
#include "hardware/cell/hardware_cell.h"
#include "hardware/emulated/emulated_cell.h"
#include "perception/stereo/chessboard_calibration.h"
#include "sim/cloth_material.h"
#include "sim/crumple.h"
#include "sim/perturb.h"
#include "sim/sim_cell.h"
#include "sim/snapshot.h"

namespace cb {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

// The stereo head of the cell YAML's `stereo_head:` (docs/sensors.md): the preset, then each
// field given.
sim::StereoHeadOptions StereoOptions(const StereoHeadSpec& h) {
  sim::StereoHeadOptions o;
  const sim::StereoHeadGeometry full = sim::StereoHeadGeometry::ClopemaHead();
  sim::StereoHeadGeometry g = h.full_resolution ? full : o.geometry;
  if (h.resolution) {
    g = full.Scaled((*h.resolution)[0]);
    g.height = (*h.resolution)[1];
  }
  if (h.focal) g.focal = *h.focal;
  if (h.baseline) g.baseline = *h.baseline;
  if (h.vergence) g.vergence = *h.vergence;
  g.k1 = h.distortion[0];
  g.k2 = h.distortion[1];
  o.geometry = g;
  o.render.texture.seed = h.texture_seed;
  o.image_noise = h.image_noise;
  if (h.depth_range) {
    o.min_depth = (*h.depth_range)[0];
    o.max_depth = (*h.depth_range)[1];
  }
  return o;
}

sim::SimCellOptions SimOptions(const CellSpec& spec) {
  sim::SimCellOptions o;
  o.urdf = spec.urdf;
  if (spec.camera) o.camera = *spec.camera;
  // the xtion's own VGA intrinsics where the default overhead camera stands (docs/sensors.md)
  if (!spec.camera && spec.sensor == SensorKind::kXtion)
    o.camera = sim::XtionCamera(o.camera.world_T_camera);
  o.framing = spec.camera_framing;
  o.render.render_rgb = spec.render_rgb;
  o.sensor = spec.sensor;
  o.sensor_seed = spec.sensor_seed;
  if (spec.sensor == SensorKind::kStereoHead) {
    o.stereo = StereoOptions(spec.stereo_head);
    o.stereo.seed = spec.sensor_seed;
  }
  if (spec.freeze_speed) o.robot.freeze_speed = *spec.freeze_speed;
  if (spec.solver_iterations) o.world.solver_iterations = *spec.solver_iterations;
  if (spec.grip_normal_force) o.world.grip_normal_force = *spec.grip_normal_force;
  o.simulator_mask = spec.simulator_mask;
  if (spec.table_size) {
    o.world.table_size_x = (*spec.table_size)[0];
    o.world.table_size_y = (*spec.table_size)[1];
  }
  return o;
}

// The simulated cell in its initial state; what was done to prepare it goes to `made`.
std::unique_ptr<sim::SimCell> PrepareSimCell(const CellSpec& spec, MadeCell* out) {
  const sim::SimCellOptions options = SimOptions(spec);
  const SimStateSpec& st = spec.state;
  MadeCell& made = *out;
  std::unique_ptr<sim::SimCell> cell;
  if (!st.snapshot.empty()) {
    sim::Snapshot snap = sim::LoadSnapshot(st.snapshot);
    if (st.perturb_seed) {
      sim::Perturbation p;
      p.seed = *st.perturb_seed;
      sim::PerturbState(&snap.state, &p);
      made.preparation["perturbation"] = {{"seed", p.seed},
                                          {"rotation_deg", p.rotation * kRadToDeg},
                                          {"shift", {p.shift.x(), p.shift.y()}}};
    }
    cell = std::make_unique<sim::SimCell>(snap, options);
  } else {
    cell = std::make_unique<sim::SimCell>(sim::LoadMaterialYaml(st.material), options);
  }
  if (st.drops > 0) {
    const auto t0 = std::chrono::steady_clock::now();
    sim::CrumpleOptions drop;
    drop.drops = st.drops;
    drop.seed = st.drop_seed;
    const sim::CrumpleResult r = sim::Crumple(&cell->world(), drop);
    if (!r.ok) throw Error("sim cell: preparing the state: drop: " + r.reason);
    nlohmann::json drops = nlohmann::json::array();
    for (const auto& d : r.drops)
      drops.push_back({{"grasp_point", {d.grasp_point.x(), d.grasp_point.y(), d.grasp_point.z()}},
                       {"lift_height", d.lift_height},
                       {"sideways", {d.sideways.x(), d.sideways.y()}}});
    made.preparation["drop"] = {
        {"drops", drops},
        {"sim_time_s", r.sim_time},
        {"timings",
         {{"wall_ms", std::chrono::duration<double, std::milli>(
                          std::chrono::steady_clock::now() - t0).count()}}}};
  }
  return cell;
}

MadeCell MakeSimCell(const CellSpec& spec) {
  MadeCell made;
  made.cell = PrepareSimCell(spec, &made);
  return made;
}

// The physical cell: the MotoROS clients and the stereo head (docs/hardware.md).
MadeCell MakeHardwareCell(const CellSpec& spec) {
  const HardwareSpec& h = *spec.hardware;
  if (spec.sensor != SensorKind::kStereoHead)
    throw Error("cell spec: the hardware cell's sensor is the stereo head (sensor: stereo-head); "
                "'" + std::string(SensorKindName(spec.sensor)) + "' has no hardware backend");
  if (!h.left_camera)
    throw Error("cell spec: the hardware cell needs its cameras (hardware.left_camera, "
                "hardware.right_camera, hardware.stereo_calibration)");
  if (!spec.camera)
    throw Error("cell spec: the hardware cell needs the left camera's pose in the world (camera: "
                "a camera YAML from the hand-eye calibration, docs/operator.md)");
  hardware::camera::StereoHeadOptions ho;
  ho.left = {h.left_camera->port, h.left_camera->serial, h.left_camera->model};
  ho.right = {h.right_camera->port, h.right_camera->serial, h.right_camera->model};
  ho.timeout = std::chrono::milliseconds(static_cast<int>(1000 * h.capture_timeout));
  ho.calibration = perception::stereo::LoadStereoCalibration(h.stereo_calibration);
  ho.world_T_left = spec.camera->world_T_camera;
  ho.stereo.z_min = h.z_min;
  ho.stereo.z_max = h.z_max;
  MadeCell made;
  made.cell = std::make_unique<hardware::HardwareCell>(
      h, spec.urdf, std::make_unique<hardware::camera::StereoHeadSensor>(ho));
  return made;
}

// The hardware path against the emulated controller and cameras, the simulation as the plant.
MadeCell MakeEmulatedCell(const CellSpec& spec) {
  if (spec.urdf.empty()) throw Error("cell spec: the emulated cell needs arms (urdf)");
  if (spec.sensor != SensorKind::kStereoHead)
    throw Error("cell spec: the emulated cell's cameras serve the simulated stereo head's pairs "
                "(sensor: stereo-head)");
  if (spec.camera_framing != CameraFraming::kFixed)
    throw Error("cell spec: the emulated cell's head is fixed (camera_framing: fixed), as the "
                "real head's calibration is");
  MadeCell made;
  std::unique_ptr<sim::SimCell> sim = PrepareSimCell(spec, &made);
  static std::atomic<int> counter{0};
  const std::filesystem::path work =
      std::filesystem::temp_directory_path() /
      ("clothbench_emulated_" + std::to_string(::getpid()) + "_" + std::to_string(++counter));
  made.cell = std::make_unique<hardware::EmulatedCell>(
      std::move(sim), spec.hardware.value_or(HardwareSpec{}), spec.urdf, work);
  return made;
}

}  // namespace

MadeCell MakeCell(const CellSpec& spec) {
  std::string why;
  if (!spec.IsValid(&why)) throw Error("cell spec: " + why);
  if (spec.backend == "hardware") return MakeHardwareCell(spec);
  if (spec.backend == "emulated") return MakeEmulatedCell(spec);
  return MakeSimCell(spec);
}

}  // namespace cb
