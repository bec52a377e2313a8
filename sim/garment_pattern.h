#pragma once
// Garment flat patterns: a planar triangle mesh (the garment laid flat on the table) that the
// cloth simulation uses instead of the rectangular grid. Loaded from OBJ/STL with assimp
// (docs/formats.md, "Garment pattern"); generated from outline polygons by a small mesher
// (clothbench garments make, scenes/garments/). docs/simulation.md, "Garments".

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace cb::sim {

/// A flat garment pattern: vertices in the table plane [m] and counter-clockwise triangles
/// (seen from +z). A valid pattern is one connected, edge-manifold piece without degenerate
/// triangles (CheckPattern).
struct GarmentPattern {
  std::vector<Eigen::Vector2d> vertices;           ///< [m] in the plane of the pattern
  std::vector<std::array<uint32_t, 3>> triangles;  ///< vertex indices, counter-clockwise

  /// Total area [m^2] (sum of the triangle areas).
  double Area() const;
  /// 64-bit FNV-1a digest of the vertex bit patterns and the triangle indices: two patterns
  /// with the same digest have the same topology and rest shape.
  uint64_t Digest() const;
  bool operator==(const GarmentPattern&) const = default;
};

/// Limits of the pattern checks. Constants are sanity limits, not physical truths.
struct PatternCheckOptions {
  /// [m] every vertex's z within this band of the others (docs/formats.md: within 1 mm).
  double planar_tolerance = 0.001;
  /// [m^2] a triangle smaller than this is degenerate: 1e-8 m^2 = 0.01 mm^2, ~1e-4 of a
  /// triangle at the ~1 cm node spacing of the committed patterns.
  double min_triangle_area = 1e-8;
  double min_extent = 0.05;  ///< [m] smallest bounding box side (as ClothMaterial sizes)
  double max_extent = 2.0;   ///< [m] largest bounding box side
  int max_vertices = 40000;  ///< as the 200 x 200 grid limit of ClothMaterial
  bool IsValid(std::string* why) const;
};

/// Checks a pattern: at least one triangle, indices in range, no degenerate triangle (repeated
/// vertex or area below the limit), every edge shared by at most two triangles (edge-manifold),
/// consistently oriented neighbours (a folded-over pattern fails), one connected piece, sane
/// extent and size. Returns "" when valid, else the first problem (without a file name).
std::string CheckPattern(const GarmentPattern& pattern, const PatternCheckOptions& options = {});

/// Loads a flat pattern from an OBJ or STL file (any format assimp reads): every mesh of the
/// file, polygons triangulated, vertices at identical positions merged, unreferenced vertices
/// dropped, triangles turned counter-clockwise seen from +z, z dropped. Throws cb::Error
/// "pattern FILE: problem" for: cannot open file, unreadable file (assimp's message), no mesh,
/// no triangles, not planar, and every CheckPattern problem.
GarmentPattern LoadGarmentPattern(const std::string& path, const PatternCheckOptions& options = {});

/// Writes the pattern as a Wavefront OBJ (v x y 0, f a b c, 1-based), `comment` as a leading
/// "# " line. Throws cb::Error naming the file when it cannot be written.
void WritePatternObj(const std::string& path, const GarmentPattern& pattern,
                     const std::string& comment = "");

/// Area of a simple polygon [m^2] (shoelace; positive for counter-clockwise).
double PolygonArea(const std::vector<Eigen::Vector2d>& polygon);

/// Options of the outline mesher.
struct MeshOutlineOptions {
  /// [m] node spacing: ~1 cm, comparable to the 54 x 45 grid cloth's 9.4 mm (docs/simulation.md).
  double spacing = 0.01;
  /// Interior lattice nodes closer than this fraction of the spacing to the outline are
  /// dropped (the outline has its own nodes): keeps triangles near the border well shaped.
  double border_clearance = 0.5;
  bool IsValid(std::string* why) const;
};

/// Triangulates a simple counter-clockwise polygon: nodes every <= spacing along each side
/// (corners included), interior nodes on an equilateral triangular lattice of that spacing,
/// Delaunay triangulation (Bowyer-Watson, our own), triangles outside the polygon removed.
/// Deterministic. Throws cb::Error when the polygon is not counter-clockwise or the result
/// fails CheckPattern.
GarmentPattern MeshOutline(const std::vector<Eigen::Vector2d>& polygon,
                           const MeshOutlineOptions& options = {});

/// A named garment outline of scenes/garments/ (counter-clockwise, metres, centred).
struct GarmentOutline {
  std::string name;                      ///< "towel", "tshirt", "shorts"
  std::string description;               ///< one line for the OBJ header
  std::vector<Eigen::Vector2d> polygon;  ///< [m] counter-clockwise, seen from +z
};

/// The three garment outlines (thesis 4.6.2, Table 4.5: towel, t-shirt, shorts).
std::vector<GarmentOutline> GarmentOutlines();

}  // namespace cb::sim
