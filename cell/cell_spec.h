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
  kStereoHead,  ///< the thesis's stereo head (2.2); named here, not built yet: MakeCell refuses it
};
/// "ideal" / "xtion" / "stereo-head".
const char* SensorKindName(SensorKind kind);
/// Parses a sensor name; throws cb::Error naming the accepted names otherwise.
SensorKind SensorKindFromName(std::string_view name);

struct CellSpec {
  std::string backend = "sim";  ///< "sim" (the hardware backend is not part of this build)
  std::string urdf;             ///< the arms' URDF; "" = no arms (the pull-only cell)
  std::optional<CameraModel> camera;  ///< the depth camera; empty = the backend's default
  /// Fixed where `camera` says, or moved over the cloth before each capture (sim only).
  CameraFraming camera_framing = CameraFraming::kFixed;
  bool render_rgb = true;       ///< sim: render colour too (perception reads depth and mask)
  SensorKind sensor = SensorKind::kIdeal;  ///< the depth sensor (docs/sensors.md)
  /// Seed of a noisy sensor's random streams (capture k uses a stream from seed and k).
  std::uint64_t sensor_seed = 0;
  /// sim: [m/s] a resting cloth is not stepped while arms move through free space and no node
  /// is faster than this (SimRobotOptions::freeze_speed); empty = the backend's default.
  std::optional<double> freeze_speed;
  std::optional<int> solver_iterations;  ///< sim: position iterations; empty = default
  /// sim: [N] friction-limited grasps (ClothWorldOptions::grip_normal_force); empty = rigid
  std::optional<double> grip_normal_force;
  /// sim: [m] the table top's size (x, y), centred at the origin; empty = the default 1.6 x 1.2
  std::optional<std::array<double, 2>> table_size;
  SimStateSpec state;
  bool IsValid(std::string* why) const;
};

}  // namespace cb
