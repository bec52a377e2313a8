// Garments (thesis 4.6.2): flat-pattern meshes, their loader, topology, simulation and
// snapshots. The committed patterns are scenes/garments/{towel,tshirt,shorts}.{obj,yaml}.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "cell/error.h"
#include "sim/cloth_topology.h"
#include "sim/cloth_world.h"
#include "sim/crumple.h"
#include "sim/garment_pattern.h"
#include "sim/snapshot.h"

namespace cb::sim {
namespace {

namespace fs = std::filesystem;

const fs::path kGarments = fs::path(CB_SOURCE_DIR) / "scenes" / "garments";

std::string Tmp(const std::string& name) { return (fs::temp_directory_path() / name).string(); }

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = Tmp(name);
  std::ofstream(path, std::ios::trunc) << text;
  return path;
}

std::string Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

ClothMaterial Garment(const std::string& name) {
  return LoadMaterialYaml((kGarments / (name + ".yaml")).string());
}

const GarmentOutline& Outline(const std::string& name) {
  static const std::vector<GarmentOutline> kAll = GarmentOutlines();
  for (const auto& g : kAll)
    if (g.name == name) return g;
  throw Error("no outline " + name);
}

std::string LoadError(const std::string& path) {
  try {
    LoadGarmentPattern(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

// A unit square of two triangles, drawn with 0.1 m sides:
//   3 --- 2
//   |  /  |
//   0 --- 1
GarmentPattern Square() {
  GarmentPattern p;
  p.vertices = {{0, 0}, {0.1, 0}, {0.1, 0.1}, {0, 0.1}};
  p.triangles = {{0, 1, 2}, {0, 2, 3}};
  return p;
}

// --- the committed garments -------------------------------------------------------------------

// Each garment loads: node count near area / (sqrt(3)/2 spacing^2) (the triangular lattice's
// density), pattern area = the outline polygon's area (shoelace) within 1 %, inside the default
// camera's view, and a realistic areal density per layer.
TEST(GarmentTest, CommittedGarmentsLoad) {
  struct Want {
    const char* name;
    int layers;
    double density_lo, density_hi;  // [kg/m^2] per layer
  };
  for (const Want& w : {Want{"towel", 1, 0.30, 0.60}, Want{"tshirt", 2, 0.12, 0.20},
                        Want{"shorts", 2, 0.20, 0.45}}) {
    SCOPED_TRACE(w.name);
    const ClothMaterial m = Garment(w.name);
    ASSERT_TRUE(m.pattern_mesh);
    EXPECT_EQ(m.name, w.name);
    EXPECT_EQ(m.layers, w.layers);
    EXPECT_EQ(m.pattern, (kGarments / (std::string(w.name) + ".obj")).lexically_normal().string());
    const double area = PolygonArea(Outline(w.name).polygon);
    EXPECT_NEAR(m.pattern_mesh->Area(), area, 0.01 * area);
    const double lattice = area / (std::sqrt(3.0) / 2 * 0.01 * 0.01);
    EXPECT_GT(m.NodeCount(), 0.9 * lattice);
    EXPECT_LT(m.NodeCount(), 1.2 * lattice);
    EXPECT_GT(m.mass / area, w.density_lo);
    EXPECT_LT(m.mass / area, w.density_hi);
    const ClothTopology t = MakeTopology(m);
    Eigen::Vector2d lo = t.rest[0], hi = lo;
    for (const auto& r : t.rest) lo = lo.cwiseMin(r), hi = hi.cwiseMax(r);
    EXPECT_LT(hi.x(), 0.58);  // default camera: |x| < 0.58, |y| < 0.43 m on the table
    EXPECT_GT(lo.x(), -0.58);
    EXPECT_LT(hi.y(), 0.43);
    EXPECT_GT(lo.y(), -0.43);
    // lumped masses add up to the sheet's mass
    double sum = 0;
    for (double x : t.mass) sum += x;
    EXPECT_NEAR(sum, m.TotalMass(), 1e-12);
  }
  const ClothMaterial towel = Garment("towel"), tshirt = Garment("tshirt");
  EXPECT_NEAR(tshirt.TotalThickness(), 2 * tshirt.thickness, 1e-15);
  // the t-shirt is 0.7 x 0.6 m, the towel 0.5 x 0.5 m
  const ClothTopology tt = MakeTopology(tshirt), tw = MakeTopology(towel);
  auto extent = [](const ClothTopology& t) {
    Eigen::Vector2d lo = t.rest[0], hi = lo;
    for (const auto& r : t.rest) lo = lo.cwiseMin(r), hi = hi.cwiseMax(r);
    return Eigen::Vector2d(hi - lo);
  };
  EXPECT_NEAR(extent(tt).x(), 0.70, 1e-6);
  EXPECT_NEAR(extent(tt).y(), 0.60, 1e-6);
  EXPECT_NEAR(extent(tw).x(), 0.50, 1e-6);
}

// The committed OBJ files are what the generator makes today (same nodes in the same order,
// same triangles): `clothbench garments make` reproduces them.
TEST(GarmentTest, CommittedPatternsMatchTheGenerator) {
  for (const auto& g : GarmentOutlines()) {
    SCOPED_TRACE(g.name);
    const GarmentPattern made = MeshOutline(g.polygon);
    const GarmentPattern file = LoadGarmentPattern((kGarments / (g.name + ".obj")).string());
    ASSERT_EQ(file.vertices.size(), made.vertices.size());
    EXPECT_EQ(file.triangles, made.triangles);
    double err = 0;
    for (size_t k = 0; k < made.vertices.size(); ++k)
      err = std::max(err, (file.vertices[k] - made.vertices[k]).norm());
    EXPECT_LT(err, 1e-6);  // the OBJ stores micrometres, assimp reads floats
  }
}

// As for the grid cloth: a flat garment dropped 5 cm comes to rest within the settle cap,
// every node above the table and back at its contact height, and stays at rest.
TEST(GarmentTest, FlatGarmentDropComesToRestOnTheTable) {
  for (const char* name : {"towel", "tshirt", "shorts"}) {
    SCOPED_TRACE(name);
    const ClothMaterial m = Garment(name);
    ClothWorld w(m, {}, 0.05);
    SettleOptions so;  // 5 mm/s over 0.1 s, 3 s cap
    ClothHealth h;
    const SettleStatus st = w.Settle(so, &h);
    ASSERT_TRUE(h.ok) << h.reason;
    EXPECT_TRUE(st.settled) << "max speed " << st.max_speed;
    EXPECT_LT(st.time, 1.0);
    const float contact = static_cast<float>(m.TotalThickness() / 2);
    const auto before = w.NodePositions();
    ASSERT_TRUE(w.Step(120).ok);  // 0.5 s more
    const auto after = w.NodePositions();
    for (size_t k = 0; k < after.size(); ++k) {
      EXPECT_NEAR(after[k].z(), contact, 0.001) << "node " << k;
      EXPECT_LT((after[k] - before[k]).norm(), 0.0025f) << "node " << k;  // < 5 mm/s
    }
    // it lands where it was dropped, flat: structural links at their rest lengths
    EXPECT_LT(MeanStretch(m, after), 0.002);
    EXPECT_EQ(LayerPenetration(m, after, 0.003), 0.0);
  }
}

// A crumpled garment (one random grasp-lift-drop) stays healthy: on the table, in view, not
// torn, with the same number of nodes.
TEST(GarmentTest, CrumpledGarmentsStayHealthy) {
  for (const char* name : {"towel", "tshirt", "shorts"}) {
    SCOPED_TRACE(name);
    const ClothMaterial m = Garment(name);
    const Snapshot s = MakeCrumpled(m, 7, 1);
    ASSERT_EQ(s.state.positions.size(), static_cast<size_t>(m.NodeCount()));
    Eigen::Vector3f lo = s.state.positions[0], hi = lo;
    for (const auto& p : s.state.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    EXPECT_GT(lo.z(), -0.001f);
    EXPECT_LT(hi.z(), 0.15f);
    EXPECT_GT(lo.x(), -0.8f);  // on the 1.6 x 1.2 m table
    EXPECT_LT(hi.x(), 0.8f);
    EXPECT_GT(lo.y(), -0.6f);
    EXPECT_LT(hi.y(), 0.6f);
    EXPECT_GT(hi.z(), 0.004f + static_cast<float>(m.TotalThickness()));  // it did crumple
    EXPECT_LT(MeanStretch(m, s.state.positions), 0.05);
    auto w = WorldFromSnapshot(s);
    EXPECT_TRUE(w->Health().ok) << w->Health().reason;
    EXPECT_TRUE(w->Step(24).ok);
  }
}

// --- snapshots ---------------------------------------------------------------------------------

TEST(GarmentTest, SnapshotRoundTripIsBitIdentical) {
  const ClothMaterial m = Garment("tshirt");
  ClothWorld a(m, {}, 0.05);
  ASSERT_TRUE(a.Step(40).ok);  // mid-fall: positions, velocities, contacts all non-trivial
  const std::string path = Tmp("cb_garment_roundtrip.snap");
  SaveSnapshot(path, a);
  const Snapshot s = LoadSnapshot(path);
  EXPECT_EQ(s.material, m);
  EXPECT_EQ(s.material.Fingerprint(), m.Fingerprint());
  EXPECT_EQ(s.material.pattern, m.pattern);
  EXPECT_EQ(*s.material.pattern_mesh, *m.pattern_mesh);  // carried in the file
  auto b = WorldFromSnapshot(s);
  ASSERT_TRUE(a.Step(100).ok);
  ASSERT_TRUE(b->Step(100).ok);
  const auto pa = a.NodePositions(), pb = b->NodePositions();
  const auto va = a.NodeVelocities(), vb = b->NodeVelocities();
  EXPECT_EQ(0, std::memcmp(pa.data(), pb.data(), pa.size() * sizeof(pa[0])));
  EXPECT_EQ(0, std::memcmp(va.data(), vb.data(), va.size() * sizeof(va[0])));
  const std::string again = Tmp("cb_garment_again.snap");
  SaveSnapshot(path, a);
  SaveSnapshot(again, *b);
  EXPECT_EQ(Read(path), Read(again));
  EXPECT_EQ(LoadSnapshotFor(path, m).positions.size(), static_cast<size_t>(m.NodeCount()));
}

TEST(GarmentTest, SnapshotOfAnotherGarmentIsRefused) {
  const ClothMaterial tshirt = Garment("tshirt"), shorts = Garment("shorts");
  const std::string path = Tmp("cb_garment_tshirt.snap");
  SaveSnapshot(path, ClothWorld(tshirt));
  try {
    LoadSnapshotFor(path, shorts);
    FAIL();
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("snapshot " + path + ": made with material 'tshirt' (fingerprint ", 0), 0u)
        << msg;
    EXPECT_NE(msg.find(", pattern " + tshirt.pattern + "), expected 'shorts'"), std::string::npos)
        << msg;
    EXPECT_NE(msg.find(", pattern " + shorts.pattern + ")"), std::string::npos) << msg;
  }
  // nor by the grid cloth, nor a grid snapshot by a garment
  EXPECT_THROW(LoadSnapshotFor(path, ClothMaterial{}), Error);
  const std::string grid = Tmp("cb_garment_grid.snap");
  SaveSnapshot(grid, ClothWorld(ClothMaterial{}));
  EXPECT_THROW(LoadSnapshotFor(grid, tshirt), Error);
  // the same garment with another mesh (one vertex moved 1 mm) is another garment
  auto moved = std::make_shared<GarmentPattern>(*tshirt.pattern_mesh);
  moved->vertices[100].x() += 0.001;
  ClothMaterial other = tshirt;
  other.pattern_mesh = moved;
  EXPECT_NE(other.Fingerprint(), tshirt.Fingerprint());
  EXPECT_THROW(LoadSnapshotFor(path, other), Error);
}

// --- the loader's checks ------------------------------------------------------------------------

TEST(GarmentTest, MalformedPatternsGiveExactErrors) {
  EXPECT_EQ(LoadError("/nonexistent/pattern.obj"),
            "pattern /nonexistent/pattern.obj: cannot open file");
  // a tetrahedron: a closed 3D mesh, not a flat pattern
  const std::string tet = Write("cb_tet.obj",
                                "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0 0 0.1\n"
                                "f 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n");
  EXPECT_EQ(LoadError(tet), "pattern " + tet +
                                ": not planar: z spans 0.1 m (a flat pattern lies in the x-y "
                                "plane, all z within 0.001 m)");
  const std::string nofaces = Write("cb_nofaces.obj", "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\n");
  EXPECT_EQ(LoadError(nofaces),
            "pattern " + nofaces + ": no triangles (the file has only points or lines)");
  const std::string lines = Write("cb_lines.obj", "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nl 1 2 3\n");
  EXPECT_EQ(LoadError(lines),
            "pattern " + lines + ": no triangles (the file has only points or lines)");
  const std::string nomesh = Write("cb_nomesh.obj", "# a pattern file with no geometry\no empty\n");
  EXPECT_EQ(LoadError(nomesh), "pattern " + nomesh + ": no mesh");
  const std::string junk = Write("cb_junk.txt", "hello world\n");
  EXPECT_EQ(LoadError(junk).rfind("pattern " + junk + ": cannot read: ", 0), 0u) << LoadError(junk);
  const std::string degenerate = Write(
      "cb_degenerate.obj", "v 0 0 0\nv 0.1 0 0\nv 0.1 0.1 0\nv 0.2 0.2 0\nf 1 2 3\nf 1 3 4\n");
  EXPECT_EQ(LoadError(degenerate),
            "pattern " + degenerate + ": triangle 1 is degenerate (area 0 m^2 < 1e-08)");
  // three triangles on the edge (1, 2)
  const std::string fan = Write("cb_fan.obj",
                                "v 0 0 0\nv 0.1 0 0\nv 0.05 0.1 0\nv 0.05 -0.1 0\nv 0.05 0.2 0\n"
                                "f 1 2 3\nf 2 1 4\nf 1 2 5\n");
  EXPECT_EQ(LoadError(fan),
            "pattern " + fan + ": non-manifold edge (0, 1): shared by more than two triangles");
  const std::string two = Write("cb_two.obj",
                                "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\n"
                                "v 0.5 0 0\nv 0.6 0 0\nv 0.5 0.1 0\nf 1 2 3\nf 4 5 6\n");
  EXPECT_EQ(LoadError(two), "pattern " + two +
                                ": 2 disconnected parts (a pattern must be one piece; model "
                                "front and back with 'layers')");
  // through a material file: the YAML's file and line, then the pattern's error
  const std::string yaml = Write("cb_missing_pattern.yaml", "name: x\npattern: missing.obj\n");
  try {
    LoadMaterialYaml(yaml);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), yaml + ":2: pattern " +
                                         (fs::path(yaml).parent_path() / "missing.obj").string() +
                                         ": cannot open file");
  }
}

// The smallest form of an input of fuzz/garment_pattern_fuzz.cpp (docs/fuzzing.md): a face
// index out of range after a second group. assimp 5.2 leaks the mesh it was building there
// (fuzz/lsan.supp); what the reader owes is a cb::Error naming the file.
TEST(GarmentTest, OutOfRangeFaceIndexIsAnError) {
  const std::string obj =
      Write("cb_bad_index.obj", "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nf 1 2 3\ng x\nf 1 2 9\n");
  EXPECT_EQ(LoadError(obj), "pattern " + obj + ": cannot read: OBJ: vertex index out of range");
}

TEST(GarmentTest, PatternChecks) {
  EXPECT_EQ(CheckPattern(Square()), "");
  GarmentPattern p = Square();
  p.triangles[1] = {0, 3, 2};  // clockwise
  EXPECT_EQ(CheckPattern(p), "triangle 1 is clockwise");
  // a flap folded back over the square: triangle (1, 2, 4) with 4 inside the square lies on
  // the same side of the edge (1, 2) as triangle 0
  p = Square();
  p.vertices.push_back({0.07, 0.03});
  p.triangles.push_back({1, 2, 4});
  EXPECT_EQ(CheckPattern(p),
            "triangles 0 and 2 overlap at edge (1, 2): the pattern folds over itself");
  p = Square();
  p.triangles.push_back({0, 1, 2});
  EXPECT_EQ(CheckPattern(p), "non-manifold edge (0, 2): shared by more than two triangles");
  p = Square();
  p.vertices.push_back({0.05, 0.05});
  EXPECT_EQ(CheckPattern(p), "vertex 4 is not used by any triangle");
  p = Square();
  for (auto& v : p.vertices) v *= 0.1;  // 1 cm: in millimetres by mistake, or a toy
  EXPECT_EQ(CheckPattern(p), "extent 0.01 x 0.01 m is outside [0.05, 2] m (units must be metres)");
  EXPECT_EQ(CheckPattern(GarmentPattern{}), "no triangles");
}

// An STL pattern (ASCII, clockwise from +z) loads as the same square, turned counter-clockwise.
TEST(GarmentTest, StlLoads) {
  const std::string stl = Write("cb_square.stl",
                                "solid s\n"
                                "facet normal 0 0 -1\nouter loop\nvertex 0 0 0\nvertex 0.1 0.1 0\n"
                                "vertex 0.1 0 0\nendloop\nendfacet\n"
                                "facet normal 0 0 -1\nouter loop\nvertex 0 0 0\nvertex 0 0.1 0\n"
                                "vertex 0.1 0.1 0\nendloop\nendfacet\nendsolid s\n");
  const GarmentPattern p = LoadGarmentPattern(stl);
  EXPECT_EQ(p.vertices.size(), 4u);
  EXPECT_EQ(p.triangles.size(), 2u);
  EXPECT_NEAR(p.Area(), 0.01, 1e-9);
  EXPECT_EQ(CheckPattern(p), "");
}

// --- topology ------------------------------------------------------------------------------------

// The two-triangle square: 5 edges, one bending link between the corners opposite the shared
// diagonal (1 and 3), lumped masses a third of each triangle's share.
TEST(GarmentTest, MeshTopologyOfASquare) {
  ClothMaterial m;
  m.name = "square";
  m.mass = 0.03;
  m.layers = 2;
  m.pattern = "square";
  m.pattern_mesh = std::make_shared<GarmentPattern>(Square());
  const ClothTopology t = MakeTopology(m);
  EXPECT_FALSE(t.grid);
  using L = std::array<int, 2>;
  EXPECT_EQ(t.structural, (std::vector<L>{{0, 1}, {0, 2}, {0, 3}, {1, 2}, {2, 3}}));
  EXPECT_EQ(t.bending, (std::vector<L>{{1, 3}}));
  EXPECT_TRUE(t.shear.empty());
  // sheet 0.06 kg; each triangle 0.03 kg, a third to each corner: 0 and 2 are in both
  EXPECT_NEAR(t.mass[0], 0.02, 1e-15);
  EXPECT_NEAR(t.mass[1], 0.01, 1e-15);
  EXPECT_NEAR(t.mass[2], 0.02, 1e-15);
  EXPECT_NEAR(t.mass[3], 0.01, 1e-15);
  // centred on its bounding box
  EXPECT_NEAR(t.rest[0].x(), -0.05, 1e-15);
  EXPECT_NEAR(t.rest[2].y(), 0.05, 1e-15);
  EXPECT_TRUE(t.Near(1, 3, 2));
  EXPECT_FALSE(t.Near(1, 3, 1));
  EXPECT_TRUE(t.Near(0, 2, 1));
  ClothMaterial nameless = m;
  nameless.pattern.clear();
  std::string why;
  EXPECT_FALSE(nameless.IsValid(&why));
  EXPECT_EQ(why, "material: a pattern mesh needs its pattern (file path or name)");
  ClothWorld w(m);
  EXPECT_EQ(w.NodeCount(), 4);
  EXPECT_EQ(w.Triangles(), m.pattern_mesh->triangles);
  EXPECT_NEAR(w.NodePositions()[0].z(), 0.5 * m.TotalThickness(), 1e-9);
}

// The grid topology is the historical one: link counts, triangles, ring neighbourhoods as
// Chebyshev distance (the 8-neighbour structural + shear links).
TEST(GarmentTest, GridTopologyIsTheHistoricalGrid) {
  ClothMaterial m;
  const ClothTopology t = MakeTopology(m);
  const int nx = 54, ny = 45;
  EXPECT_TRUE(t.grid);
  EXPECT_EQ(t.NodeCount(), nx * ny);
  EXPECT_EQ(t.structural.size(), static_cast<size_t>((nx - 1) * ny + nx * (ny - 1)));
  EXPECT_EQ(t.shear.size(), static_cast<size_t>(2 * (nx - 1) * (ny - 1)));
  EXPECT_EQ(t.bending.size(), static_cast<size_t>((nx - 2) * ny + nx * (ny - 2)));
  EXPECT_EQ(t.structural[0], (std::array<int, 2>{0, 1}));
  EXPECT_EQ(t.structural[1], (std::array<int, 2>{0, nx}));
  EXPECT_EQ(t.triangles[0], (std::array<uint32_t, 3>{0, 1, nx + 1}));
  EXPECT_EQ(t.triangles[1], (std::array<uint32_t, 3>{0, nx + 1, nx}));
  EXPECT_NEAR(t.rest[nx * ny - 1].x(), 0.25, 1e-15);
  EXPECT_NEAR(t.rest[nx * ny - 1].y(), 0.2, 1e-15);
  EXPECT_EQ(t.mass[0], 0.08 / (nx * ny));
  EXPECT_TRUE(t.Near(0, 2 * nx + 2, 2));
  EXPECT_FALSE(t.Near(0, 3, 2));
  // one-layer grid materials write the YAML they always did (committed snapshots embed it)
  const std::string yaml = MaterialToYaml(m);
  EXPECT_EQ(yaml.find("layers"), std::string::npos);
  EXPECT_EQ(yaml.find("pattern"), std::string::npos);
}

// Mesh versions of the metrics: a towel scaled by 1.1 stretches every link by 10 %; folded in
// half along x (right half mirrored onto the left, 1 mm above), every node farther than the
// exclusion rings from the fold has a node of the other layer within 1 cm.
TEST(GarmentTest, MeshMetrics) {
  const ClothMaterial m = Garment("towel");
  const ClothTopology t = MakeTopology(m);
  std::vector<Eigen::Vector3f> flat, big, folded;
  for (const auto& r : t.rest) {
    flat.emplace_back(r.x(), r.y(), 0.f);
    big.emplace_back(1.1 * r.x(), 1.1 * r.y(), 0.f);
    folded.emplace_back(r.x() > 0 ? -r.x() : r.x(), r.y(), r.x() > 0 ? 0.001f : 0.f);
  }
  EXPECT_NEAR(MeanStretch(m, flat), 0.0, 1e-6);
  EXPECT_NEAR(MeanStretch(m, big), 0.1, 1e-5);
  EXPECT_EQ(LayerPenetration(m, flat, 0.01), 0.0);
  // 3 rings reach at most 3 cm from a node; nodes with |x| > 3.5 cm are 86 % of the towel
  const double folded_share = LayerPenetration(m, folded, 0.01);
  EXPECT_GT(folded_share, 0.84);
  EXPECT_LT(folded_share, 1.0);
}

// Self-collision works on a mesh (neighbours = two link-hop rings): the towel folded in half,
// the top layer 1 mm above the bottom one, is pushed apart within a few steps.
TEST(GarmentTest, SelfCollisionSeparatesAFoldedGarment) {
  const ClothMaterial m = Garment("towel");
  ClothWorldOptions o;
  o.self_collision = SelfCollision::kNodeNode;
  ClothWorld w(m, o);
  ClothState s = w.State();
  const float contact = static_cast<float>(m.TotalThickness() / 2);
  for (auto& p : s.positions)
    if (p.x() > 0) p = Eigen::Vector3f(-p.x(), p.y(), contact + 0.001f);
  w.SetState(s);
  const double before = LayerPenetration(m, w.NodePositions(), 0.003);
  EXPECT_GT(before, 0.5);
  ASSERT_TRUE(w.Step(12).ok) << w.Health().reason;
  EXPECT_LT(LayerPenetration(m, w.NodePositions(), 0.003), 0.02);
}

TEST(GarmentTest, MaterialYamlWithPattern) {
  const ClothMaterial m = Garment("shorts");
  // round trip through YAML text (the path is absolute-free only when loaded relatively)
  ClothMaterial back;
  EXPECT_TRUE(CheckMaterialYamlText(MaterialToYaml(m), "mem", &back).empty());
  EXPECT_EQ(back, m);
  EXPECT_EQ(back.Fingerprint(), m.Fingerprint());
  // grid keys make no sense with a pattern; layers has a range
  const std::string obj = (kGarments / "towel.obj").string();
  const std::string bad =
      Write("cb_bad_garment.yaml", "name: g\npattern: " + obj + "\nnodes_x: 10\nlayers: 9\n");
  const std::vector<std::string> e = CheckMaterialYaml(bad);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0],
            bad + ":3: 'nodes_x' has no meaning with a pattern (the mesh sets size and nodes)");
  EXPECT_EQ(e[1], bad + ":4: 'layers' = 9 is outside [1, 4]");
}

}  // namespace
}  // namespace cb::sim
