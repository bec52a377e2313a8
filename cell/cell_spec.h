#pragma once
// CellSpec: what cell to make (data only; MakeCell in cell_factory/ builds it). The suites
// describe their cells with it and never name a backend type; a cell YAML
// (cell/io/cell_yaml.h, docs/formats.md "Cell YAML") fills the backend part.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "cell/camera_model.h"
#include "cell/hardware_spec.h"

namespace cb {

/// The initial cloth state of a simulated cell.
struct SimStateSpec {
  std::string snapshot;  ///< continue this snapshot (sim/snapshot.h) bit for bit, or ...
  std::string material;  ///< ... a flat cloth of this material YAML at rest on the table
  /// Then this many random grasp-lift-drops (sim/crumple.h defaults) from `drop_seed`.
  int drops = 0;
  std::uint64_t drop_seed = 0;
  /// Then a seeded rigid perturbation in the table plane (sim/perturb.h) of the snapshot.
  std::optional<std::uint64_t> perturb_seed;
};

/// Which depth sensor the cell has (docs/sensors.md). Adding one: a value here, its name in
/// SensorKindName / SensorKindFromName, and its construction in MakeCell.
enum class SensorKind {
  kIdeal,       ///< the exact renderer (sim/render/): the default, unchanged
  kXtion,       ///< Xtion / Kinect-class structured light (sim/sensors/xtion.h)
  kStereoHead,  ///< the thesis's stereo head (2.1.2-2.1.5), simulated (sim/sensors/stereo_head.h)
};
/// "ideal" / "xtion" / "stereo-head".
const char* SensorKindName(SensorKind kind);
/// Parses a sensor name; throws cb::Error naming the accepted names otherwise.
SensorKind SensorKindFromName(std::string_view name);

/// The stereo head's options from the cell YAML (`stereo_head:`, docs/sensors.md); an empty
/// field keeps the preset's value. Data only: sim/sensors/stereo_head.h has the meaning.
struct StereoHeadSpec {
  /// false: the CloPeMa head scaled to 640 px wide (640 x 424, the default, fast);
  /// true: its full 4928 x 3264 (YAML `preset: clopema`; `preset: scaled` is the default).
  bool full_resolution = false;
  std::optional<std::array<int, 2>> resolution;  ///< [px] width, height (focal scales with width)
  std::optional<double> focal;                   ///< [px] at the chosen resolution
  std::optional<double> baseline;                ///< [m]
  std::optional<double> vergence;                ///< [rad] (YAML: vergence_deg in degrees)
  std::array<double, 2> distortion{0, 0};        ///< radial k1, k2 of both lenses
  std::uint32_t texture_seed = 0;                ///< seed of the procedural surface texture
  std::optional<std::array<double, 2>> depth_range;  ///< [m] searched z range, min and max
  /// [grey levels] Gaussian noise on both images (seeded by sensor_seed); 0 = noise-free
  double image_noise = 0.0;
};

struct CellSpec {
  /// "sim"; "hardware" (the physical cell: MotoROS arms, libgphoto2 stereo head); "emulated"
  /// (the hardware path end to end against an emulated controller and cameras driven by the
  /// simulation, docs/hardware.md "The emulated cell").
  std::string backend = "sim";
  std::string urdf;             ///< the arms' URDF; "" = no arms (the pull-only cell)
  std::optional<CameraModel> camera;  ///< the depth camera; empty = the backend's default
  /// Fixed where `camera` says, or moved over the cloth before each capture (sim only).
  CameraFraming camera_framing = CameraFraming::kFixed;
  bool render_rgb = true;       ///< sim: render colour too (perception reads depth and mask)
  SensorKind sensor = SensorKind::kIdeal;  ///< the depth sensor (docs/sensors.md)
  /// Seed of a noisy sensor's random streams (capture k uses a stream from seed and k).
  std::uint64_t sensor_seed = 0;
  /// The stereo head's options (used when sensor is kStereoHead).
  StereoHeadSpec stereo_head;
  /// sim: [m/s] a resting cloth is not stepped while arms move through free space and no node
  /// is faster than this (SimRobotOptions::freeze_speed); empty = the backend's default.
  std::optional<double> freeze_speed;
  std::optional<int> solver_iterations;  ///< sim: position iterations; empty = default
  /// sim: [N] friction-limited grasps (ClothWorldOptions::grip_normal_force); empty = rigid
  std::optional<double> grip_normal_force;
  /// sim: frames carry the simulator's cloth mask (the default); false: no mask, as from a real
  /// cell, so perception finds the cloth from depth (perception/segment/)
  bool simulator_mask = true;
  /// sim: [m] the table top's size (x, y), centred at the origin; empty = the default 1.6 x 1.2
  std::optional<std::array<double, 2>> table_size;
  SimStateSpec state;
  /// The controller, grippers and cameras of "hardware" and "emulated" (cell/hardware_spec.h).
  std::optional<HardwareSpec> hardware;
  bool IsValid(std::string* why) const;
};

}  // namespace cb
