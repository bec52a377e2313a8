#pragma once
// ClothMaterial: the const description of a cloth (the "model" of the model/data split) — a
// rectangular grid, or a garment's flat pattern (sim/garment_pattern.h) — and its YAML preset
// files (scenes/materials/*.yaml, scenes/garments/*.yaml, format in docs/formats.md).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim/garment_pattern.h"

namespace cb::sim {

/// A mass-spring cloth (thesis 3.3: particles bound by structural, shear and bending
/// constraints, with table friction): a rectangular grid, or with `pattern_mesh` a garment's
/// flat-pattern mesh (then size_x, size_y, nodes_x, nodes_y and shear_stiffness are unused;
/// docs/simulation.md, "Garments"). Stiffnesses are Bullet's link stiffness kLST in [0, 1]
/// (1 = as stiff as the position solver can make a link in one iteration).
struct ClothMaterial {
  std::string name = "cotton";  ///< preset name, stored in snapshots and manifests
  double size_x = 0.5;          ///< [m] along world x when flat (our choice: about 0.5 x 0.4 m)
  double size_y = 0.4;          ///< [m] along world y when flat
  int nodes_x = 54;             ///< nodes along x (thesis Fig. 3.3: 54 x 45 particles)
  int nodes_y = 45;             ///< nodes along y
  double mass = 0.08;           ///< [kg] total; a 0.2 m^2 cotton towel at ~400 g/m^2
  double stretch_stiffness = 1.0;   ///< structural links (kLST); cotton barely stretches
  double shear_stiffness = 0.6;     ///< diagonal links (kLST)
  double bending_stiffness = 0.08;  ///< distance-2 links (kLST); low: cloth folds easily
  double damping = 0.01;            ///< Bullet kDP velocity damping per step, [0, 1)
  double thickness = 0.003;         ///< [m]; the table contact margin is half of it
  /// [m] fold layers are kept at least this far apart when self-collision is on; about 0.85
  /// node spacings so that a node cannot slip through the gap between four nodes of a layer.
  double self_collision_distance = 0.008;
  double friction_static = 0.6;   ///< cloth-table static friction (cotton on wood ~0.5-0.7)
  double friction_kinetic = 0.5;  ///< cloth-table kinetic friction (Bullet kDF)
  /// Fabric layers simulated as one sheet (a garment's front and back lying on each other):
  /// `mass` and `thickness` are per layer, the sheet has layers x each (docs/simulation.md,
  /// "Garments": the single-sheet simplification).
  int layers = 1;
  /// Where the flat pattern was loaded from (YAML key `pattern`, resolved against the YAML
  /// file's folder); informational: the mesh itself identifies the garment. Empty: the grid.
  std::string pattern;
  /// The flat pattern (set by LoadMaterialYaml or a snapshot); null: the rectangular grid.
  std::shared_ptr<const GarmentPattern> pattern_mesh;

  /// Spacing between neighbouring nodes along x and y [m] (grid only).
  double SpacingX() const { return size_x / (nodes_x - 1); }
  double SpacingY() const { return size_y / (nodes_y - 1); }
  /// Grid: nodes_x * nodes_y; pattern: its vertex count.
  int NodeCount() const {
    return pattern_mesh ? static_cast<int>(pattern_mesh->vertices.size()) : nodes_x * nodes_y;
  }
  /// [m^2] of one layer when flat: size_x * size_y, or the pattern's area.
  double FlatArea() const { return pattern_mesh ? pattern_mesh->Area() : size_x * size_y; }
  /// [kg] of the simulated sheet: mass x layers.
  double TotalMass() const { return mass * layers; }
  /// [m] of the simulated sheet: thickness x layers (the table contact is at half of it).
  double TotalThickness() const { return thickness * layers; }

  /// Sizes and counts positive and sane, stiffnesses in [0, 1], friction static >= kinetic,
  /// layers in [1, 4], a set `pattern` path has its mesh, the mesh passes CheckPattern.
  bool IsValid(std::string* why) const;
  /// 64-bit FNV-1a digest of every field that changes the simulation (bit patterns of the
  /// doubles; with a pattern: its Digest() instead of the grid fields, not its path): two
  /// materials with the same fingerprint simulate identically. Grid materials with one layer
  /// hash exactly as before patterns existed (committed snapshots stay valid).
  uint64_t Fingerprint() const;
  /// Equal simulation fields and equal pattern meshes (the pattern path is not compared).
  bool operator==(const ClothMaterial& o) const;
};

/// Reads a material preset. Throws cb::Error "FILE:LINE: problem" for malformed YAML, unknown
/// keys, wrong types or out-of-range values (the first problem found; see CheckMaterialYaml).
/// A `pattern` key loads the pattern (relative paths from the YAML file's folder); its errors
/// read "FILE:LINE: pattern PATTERN_FILE: problem".
ClothMaterial LoadMaterialYaml(const std::string& path);

/// How CheckMaterialYamlText treats a `pattern` key.
struct MaterialYamlOptions {
  std::string base_dir;      ///< folder a relative pattern path is resolved against ("": cwd)
  bool load_pattern = true;  ///< false: record the path only (a snapshot carries the mesh)
};

/// Checks a material preset without throwing: every problem as "FILE:LINE: problem", empty when
/// the file is a valid material. `material` (optional) receives the parsed values.
std::vector<std::string> CheckMaterialYaml(const std::string& path,
                                           ClothMaterial* material = nullptr);

/// As CheckMaterialYaml, for YAML text; `source` names it in messages (e.g. the snapshot file).
std::vector<std::string> CheckMaterialYamlText(const std::string& text, const std::string& source,
                                               ClothMaterial* material = nullptr,
                                               const MaterialYamlOptions& options = {});

/// The material as YAML text (LoadMaterialYaml reads it back to an equal material). Grid
/// fields are omitted for a pattern material; `layers` and `pattern` appear only when set, so
/// a one-layer grid material writes exactly the text it always did.
std::string MaterialToYaml(const ClothMaterial& material);

}  // namespace cb::sim
