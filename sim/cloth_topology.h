#pragma once
// ClothTopology: the nodes, links, masses and triangles of a cloth, made from its material —
// the rectangular grid (no pattern) or a garment's flat-pattern mesh. One place for every
// topology question (links, neighbours, triangles) so that grid and mesh answer them the same
// way. docs/simulation.md, "Garments".

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "sim/cloth_material.h"

namespace cb::sim {

/// The cloth's constant structure. For the grid, node (i, j) has index j * nodes_x + i and the
/// links are in the order ClothWorld has always used (structural, shear, bending), so the grid
/// simulates bit for bit as before.
struct ClothTopology {
  bool grid = true;  ///< a rectangular grid (else a pattern mesh)
  int nodes_x = 0;   ///< grid only: nodes along x
  /// [m] node positions when flat, centred on the origin (grid: as ever; mesh: the pattern
  /// minus its bounding-box centre).
  std::vector<Eigen::Vector2d> rest;
  /// [kg] per node. Grid: total / n each; mesh: lumped, a third of each incident triangle's
  /// share of the total mass (total = mass x layers).
  std::vector<double> mass;
  /// Structural links: grid rows and columns; mesh: every triangle edge (sorted, a < b).
  std::vector<std::array<int, 2>> structural;
  /// Shear links: grid cell diagonals; mesh: none (the triangle edges already resist shear).
  std::vector<std::array<int, 2>> shear;
  /// Bending links: grid distance-2 links along x and y; mesh: the two opposite vertices of
  /// every pair of triangles sharing an edge.
  std::vector<std::array<int, 2>> bending;
  /// Triangles, counter-clockwise seen from +z when flat (grid: two per cell).
  std::vector<std::array<uint32_t, 3>> triangles;

  int NodeCount() const { return static_cast<int>(rest.size()); }
  /// True when nodes a and b are within `rings` link hops of each other over the structural
  /// and shear links (grid: Chebyshev distance, as the 8-neighbour links make it; mesh:
  /// breadth-first hops over triangle edges). `rings` in [0, kMaxRings].
  bool Near(int a, int b, int rings) const;
  static constexpr int kMaxRings = 3;

  /// Mesh only: per node, (neighbour, hops) sorted by neighbour, hops in [1, kMaxRings].
  std::vector<std::vector<std::pair<int, int>>> rings;
};

/// The topology of a valid material (a pattern material needs its pattern_mesh). Throws
/// cb::Error when the material is invalid.
ClothTopology MakeTopology(const ClothMaterial& material);

}  // namespace cb::sim
