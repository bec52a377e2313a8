#pragma once
// The referee: figures about the cloth that no perception method computes, from the simulator's
// ground truth (cell/ground_truth.h: node positions, triangles, thickness, flat area). Every
// suite records them at every iteration beside the methods' own measures, so that a method is
// judged by what the cloth did, not by what its own detector reports (docs/referee.md derives
// each figure and its tests).
//
//   coverage          area of the table the cloth covers (its projection, each point once)
//                     over the flat cloth's area: 1 for a flat sheet, < 1 when piled or folded
//   layered_fraction  area covered by two or more layers, over the flat area (folds, piles)
//   wrinkle height    at each table point, the top layer's height above where that layer would
//                     rest if every layer under it lay flat: z_top - (t/2 + (k - 1) t) for k
//                     layers of thickness t (nodes are the sheet's mid-surface); its maximum, and
//                     the area above `wrinkle_height` (the thesis's 0.5 cm halting scale, 3.6)
//   global flatness   the global instability measure (perception/flatness) on an ideal render
//                     of the whole cloth: noise-free depth of the top surface through a camera
//                     of the cell's intrinsics re-centred straight above the cloth, so the cloth
//                     is always in view (the thesis's range map from all particles, 3.3)

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "cell/camera_model.h"
#include "cell/frame.h"
#include "cell/ground_truth.h"
#include "perception/flatness/flatness.h"

namespace cb::bench {

/// The cloth as the referee sees it: its nodes in world coordinates (z up, table at z = 0).
struct RefereeCloth {
  std::vector<Eigen::Vector3d> nodes;
  std::vector<std::array<uint32_t, 3>> triangles;
  double thickness = 0;  ///< [m] of the sheet (layer spacing; nodes rest at half of it)
  double flat_area = 0;  ///< [m^2] area of the cloth laid flat
  /// True when there are triangles, every index is in range, thickness >= 0, flat area > 0.
  bool IsValid(std::string* why) const;
};

/// The ground truth's cloth; nullopt when the truth has no triangles or no thickness.
std::optional<RefereeCloth> RefereeClothOf(const GroundTruth& truth);

struct RefereeOptions {
  /// [m] pitch of the table-plane grid on which layers and heights are sampled: 2 mm is a fifth
  /// of the simulated node spacing (9.6 mm) and well under the 5 mm wrinkle scale.
  double grid = 0.002;
  /// [m] a point is wrinkled when the top layer stands this far above its resting height (thesis
  /// 3.6 halts when no wrinkle of 0.5 cm remains).
  double wrinkle_height = 0.005;
  /// The ideal camera's intrinsics and height above the table (its x, y follow the cloth; its
  /// orientation is straight down). Default: the cell's default overhead camera.
  CameraModel camera = CameraModel::DefaultOverhead();
  /// The global measure's options for a noise-free render.
  perception::FlatnessOptions flatness;
  /// Scale of global_percent (the perception calibration's, so both read on one scale).
  perception::FlatnessCalibration calibration = perception::DefaultFlatnessCalibration();
  bool IsValid(std::string* why) const;
};

/// The referee's figures of one cloth state. NaN where undefined (global flatness without a
/// usable window).
struct RefereeFigures {
  double projected_area = 0;      ///< [m^2] table area the cloth covers
  double coverage = 0;            ///< projected_area / flat_area
  double layered_fraction = 0;    ///< area with >= 2 layers / flat_area
  int max_layers = 0;             ///< most layers over one grid point
  double max_wrinkle_height = 0;  ///< [m] largest height of the top layer above its rest
  double wrinkled_fraction = 0;   ///< area with wrinkle height > options.wrinkle_height / flat_area
  double global_instability = 0;  ///< [nats] on the ideal full-cloth render
  double global_percent = 0;      ///< ToPercent of it on the calibration's scale
};

/// Judges one cloth state. Throws cb::Error for an invalid state or options.
RefereeFigures Judge(const RefereeCloth& cloth, const RefereeOptions& options = {});

/// The ideal render the global figure is taken on: the top surface's depth and a cloth mask
/// through `intrinsics` placed straight above the centre of the cloth's bounding box at the
/// intrinsics' height (its world_T_camera translation z), looking down. Exact: every pixel
/// centre's depth is interpolated in 1/z across the nearest triangle (perspective-correct).
Frame IdealClothRender(const RefereeCloth& cloth, const CameraModel& intrinsics);

/// The figures as a JSON object (field names as in RefereeFigures; NaN as null), and back.
nlohmann::json RefereeToJson(const RefereeFigures& figures);
/// Throws cb::Error "<where>: field '<name>': <problem>" for a missing or mistyped field.
RefereeFigures RefereeFromJson(const nlohmann::json& j, const std::string& where);

}  // namespace cb::bench
