#pragma once
// ClothMaterial: the const description of a rectangular cloth (the "model" of the model/data
// split), and its YAML preset files (scenes/materials/*.yaml, format in docs/formats.md).

#include <cstdint>
#include <string>
#include <vector>

namespace cb::sim {

/// A rectangular mass-spring cloth (thesis 3.3: particles bound by structural, shear and bending
/// constraints, with table friction). Stiffnesses are Bullet's link stiffness kLST in [0, 1]
/// (1 = as stiff as the position solver can make a link in one iteration).
struct ClothMaterial {
  std::string name = "cotton";  ///< preset name, stored in snapshots and manifests
  double size_x = 0.5;          ///< [m] along world x when flat (issue item 3: about 0.5 x 0.4 m)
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

  /// Spacing between neighbouring nodes along x and y [m].
  double SpacingX() const { return size_x / (nodes_x - 1); }
  double SpacingY() const { return size_y / (nodes_y - 1); }
  int NodeCount() const { return nodes_x * nodes_y; }

  /// Sizes and counts positive and sane, stiffnesses in [0, 1], friction static >= kinetic.
  bool IsValid(std::string* why) const;
  /// 64-bit FNV-1a digest of every field (bit patterns of the doubles): two materials with the
  /// same fingerprint simulate identically.
  uint64_t Fingerprint() const;
  bool operator==(const ClothMaterial&) const = default;
};

/// Reads a material preset. Throws cb::Error "FILE:LINE: problem" for malformed YAML, unknown
/// keys, wrong types or out-of-range values (the first problem found; see CheckMaterialYaml).
ClothMaterial LoadMaterialYaml(const std::string& path);

/// Checks a material preset without throwing: every problem as "FILE:LINE: problem", empty when
/// the file is a valid material. `material` (optional) receives the parsed values.
std::vector<std::string> CheckMaterialYaml(const std::string& path,
                                           ClothMaterial* material = nullptr);

/// As CheckMaterialYaml, for YAML text; `source` names it in messages (e.g. the snapshot file).
std::vector<std::string> CheckMaterialYamlText(const std::string& text, const std::string& source,
                                               ClothMaterial* material = nullptr);

/// The material as YAML text (LoadMaterialYaml reads it back to an equal material).
std::string MaterialToYaml(const ClothMaterial& material);

}  // namespace cb::sim
