#include "sim/garment_pattern.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>

#include "cell/error.h"

namespace cb::sim {
namespace {

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

double SignedArea(const GarmentPattern& p, const std::array<uint32_t, 3>& t) {
  return 0.5 * Cross(p.vertices[t[0]], p.vertices[t[1]], p.vertices[t[2]]);
}

// Union-find with path halving (connected parts of a pattern).
int Find(std::vector<int>& parent, int a) {
  while (parent[a] != a) a = parent[a] = parent[parent[a]];
  return a;
}

bool InsidePolygon(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  return in;
}

double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

}  // namespace

double GarmentPattern::Area() const {
  double a = 0;
  for (const auto& t : triangles) a += std::abs(SignedArea(*this, t));
  return a;
}

uint64_t GarmentPattern::Digest() const {
  uint64_t h = 1469598103934665603ull;  // FNV-1a 64 offset basis
  auto mix = [&h](const void* p, size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (size_t k = 0; k < n; ++k) h = (h ^ b[k]) * 1099511628211ull;  // FNV prime
  };
  const uint64_t nv = vertices.size(), nt = triangles.size();
  mix(&nv, sizeof(nv));
  for (const auto& v : vertices) mix(v.data(), 2 * sizeof(double));
  mix(&nt, sizeof(nt));
  for (const auto& t : triangles) mix(t.data(), 3 * sizeof(uint32_t));
  return h;
}

bool PatternCheckOptions::IsValid(std::string* why) const {
  auto fail = [why](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(planar_tolerance >= 0)) return fail("pattern checks: planar_tolerance must be >= 0");
  if (!(min_triangle_area >= 0)) return fail("pattern checks: min_triangle_area must be >= 0");
  if (!(min_extent >= 0 && max_extent > min_extent))
    return fail("pattern checks: need 0 <= min_extent < max_extent");
  if (max_vertices < 3) return fail("pattern checks: max_vertices must be >= 3");
  return true;
}

std::string CheckPattern(const GarmentPattern& p, const PatternCheckOptions& o) {
  const size_t n = p.vertices.size();
  if (p.triangles.empty()) return "no triangles";
  if (n > static_cast<size_t>(o.max_vertices))
    return std::to_string(n) + " vertices, more than the limit of " +
           std::to_string(o.max_vertices);
  for (const auto& v : p.vertices)
    if (!std::isfinite(v.x()) || !std::isfinite(v.y())) return "non-finite vertex coordinate";
  std::vector<char> used(n, 0);
  // directed edge (a, b) -> triangle; a second triangle with the same direction means the
  // neighbours are oriented oppositely: the pattern folds over itself
  std::map<std::pair<uint32_t, uint32_t>, size_t> directed;
  std::map<std::pair<uint32_t, uint32_t>, int> uses;
  // edge-manifold first: in the plane, a third triangle on an edge always also overlaps one
  // of the other two, and "non-manifold" is the clearer message
  for (const auto& t : p.triangles)
    for (int e = 0; e < 3; ++e) {
      const uint32_t u = std::min(t[e], t[(e + 1) % 3]), v = std::max(t[e], t[(e + 1) % 3]);
      if (u != v && ++uses[{u, v}] > 2)
        return "non-manifold edge (" + std::to_string(u) + ", " + std::to_string(v) +
               "): shared by more than two triangles";
    }
  for (size_t k = 0; k < p.triangles.size(); ++k) {
    const auto& t = p.triangles[k];
    for (uint32_t i : t)
      if (i >= n)
        return "triangle " + std::to_string(k) + " refers to vertex " + std::to_string(i) + " of " +
               std::to_string(n);
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      return "triangle " + std::to_string(k) + " is degenerate (repeated vertex)";
    const double a = SignedArea(p, t);
    if (std::abs(a) < o.min_triangle_area)
      return "triangle " + std::to_string(k) + " is degenerate (area " + Num(std::abs(a)) +
             " m^2 < " + Num(o.min_triangle_area) + ")";
    if (a < 0) return "triangle " + std::to_string(k) + " is clockwise";
    for (int e = 0; e < 3; ++e) {
      const uint32_t u = t[e], v = t[(e + 1) % 3];
      used[u] = 1;
      const auto [it, fresh] = directed.emplace(std::make_pair(u, v), k);
      if (!fresh)
        return "triangles " + std::to_string(it->second) + " and " + std::to_string(k) +
               " overlap at edge (" + std::to_string(u) + ", " + std::to_string(v) +
               "): the pattern folds over itself";
    }
  }
  for (size_t i = 0; i < n; ++i)
    if (!used[i]) return "vertex " + std::to_string(i) + " is not used by any triangle";
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (const auto& t : p.triangles) {
    parent[Find(parent, t[1])] = Find(parent, t[0]);
    parent[Find(parent, t[2])] = Find(parent, t[0]);
  }
  int parts = 0;
  for (size_t i = 0; i < n; ++i) parts += Find(parent, static_cast<int>(i)) == static_cast<int>(i);
  if (parts > 1)
    return std::to_string(parts) +
           " disconnected parts (a pattern must be one piece; model front and back with "
           "'layers')";
  Eigen::Vector2d lo = p.vertices[0], hi = lo;
  for (const auto& v : p.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const Eigen::Vector2d ext = hi - lo;
  if (ext.minCoeff() < o.min_extent || ext.maxCoeff() > o.max_extent)
    return "extent " + Num(ext.x()) + " x " + Num(ext.y()) + " m is outside [" + Num(o.min_extent) +
           ", " + Num(o.max_extent) + "] m (units must be metres)";
  return "";
}

GarmentPattern LoadGarmentPattern(const std::string& path, const PatternCheckOptions& o) {
  const std::string pre = "pattern " + path + ": ";
  std::string why;
  if (!o.IsValid(&why)) throw Error(why);
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe || std::filesystem::is_directory(path)) throw Error(pre + "cannot open file");
  }
  Assimp::Importer importer;
  // only triangulation: no vertex joining (we merge ourselves, in a defined order), no
  // degenerate removal (our checks report them)
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate);
  if (!scene) {
    const std::string err = importer.GetErrorString();
    // assimp refuses an OBJ without faces as having no meshes
    if (err.find("o meshes") != std::string::npos || err.find("o mesh") != std::string::npos)
      throw Error(pre + "no mesh (" + err + ")");
    throw Error(pre + "cannot read: " + err);
  }
  if (scene->mNumMeshes == 0) throw Error(pre + "no mesh");
  // merge identical positions in order of first appearance (a std::map: deterministic)
  std::map<std::array<float, 3>, uint32_t> index;
  std::vector<std::array<float, 3>> xyz;
  std::vector<std::array<uint32_t, 3>> tris;
  for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
    const aiMesh* mesh = scene->mMeshes[mi];
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines are not cloth
      std::array<uint32_t, 3> t;
      for (int c = 0; c < 3; ++c) {
        const aiVector3D& v = mesh->mVertices[face.mIndices[c]];
        const std::array<float, 3> key = {v.x, v.y, v.z};
        const auto [it, fresh] = index.emplace(key, static_cast<uint32_t>(xyz.size()));
        if (fresh) xyz.push_back(key);
        t[c] = it->second;
      }
      tris.push_back(t);
    }
  }
  if (tris.empty()) throw Error(pre + "no triangles (the file has only points or lines)");
  float zlo = xyz[0][2], zhi = zlo;
  for (const auto& v : xyz) zlo = std::min(zlo, v[2]), zhi = std::max(zhi, v[2]);
  if (!(static_cast<double>(zhi) - zlo <= o.planar_tolerance))
    throw Error(pre + "not planar: z spans " + Num(static_cast<double>(zhi) - zlo) +
                " m (a flat pattern lies in the x-y plane, all z within " +
                Num(o.planar_tolerance) + " m)");
  GarmentPattern p;
  p.vertices.reserve(xyz.size());
  for (const auto& v : xyz) p.vertices.emplace_back(v[0], v[1]);
  p.triangles = std::move(tris);
  // counter-clockwise seen from +z (a file may wind either way; a mixed winding, i.e. a
  // folded pattern, is caught by the neighbour-orientation check)
  for (auto& t : p.triangles)
    if (SignedArea(p, t) < 0) std::swap(t[1], t[2]);
  const std::string problem = CheckPattern(p, o);
  if (!problem.empty()) throw Error(pre + problem);
  return p;
}

void WritePatternObj(const std::string& path, const GarmentPattern& p, const std::string& c) {
  std::ofstream out(path, std::ios::trunc);
  if (!out) throw Error("pattern " + path + ": cannot open for writing");
  if (!c.empty()) out << "# " << c << "\n";
  out << "# " << p.vertices.size() << " vertices, " << p.triangles.size()
      << " triangles; metres, z = 0 (docs/formats.md, Garment pattern)\n";
  char buf[96];
  for (const auto& v : p.vertices) {
    std::snprintf(buf, sizeof(buf), "v %.6f %.6f 0\n", v.x(), v.y());
    out << buf;
  }
  for (const auto& t : p.triangles)
    out << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  if (!out) throw Error("pattern " + path + ": write failed");
}

double PolygonArea(const std::vector<Eigen::Vector2d>& poly) {
  double a = 0;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    a += poly[j].x() * poly[i].y() - poly[i].x() * poly[j].y();
  return 0.5 * a;
}

bool MeshOutlineOptions::IsValid(std::string* why) const {
  if (!(spacing >= 0.002 && spacing <= 0.1)) {
    if (why) *why = "mesh outline: spacing must be in [0.002, 0.1] m";
    return false;
  }
  if (!(border_clearance >= 0.2 && border_clearance <= 1)) {
    if (why) *why = "mesh outline: border_clearance must be in [0.2, 1]";
    return false;
  }
  return true;
}

namespace {

// Bowyer-Watson Delaunay triangulation of `pts` (the last three are a super triangle that
// encloses all others). Triangles counter-clockwise.
struct Delaunay {
  struct Tri {
    std::array<int, 3> v;
    Eigen::Vector2d c;  // circumcentre
    double r2;          // squared circumradius
  };
  const std::vector<Eigen::Vector2d>& pts;
  std::vector<Tri> tris;

  explicit Delaunay(const std::vector<Eigen::Vector2d>& p) : pts(p) {}

  Tri Make(int a, int b, int c) const {
    const Eigen::Vector2d& A = pts[a];
    const Eigen::Vector2d B = pts[b] - A, C = pts[c] - A;
    const double d = 2 * (B.x() * C.y() - B.y() * C.x());
    const Eigen::Vector2d u((C.y() * B.squaredNorm() - B.y() * C.squaredNorm()) / d,
                            (B.x() * C.squaredNorm() - C.x() * B.squaredNorm()) / d);
    return {{a, b, c}, A + u, u.squaredNorm()};
  }

  void Run() {
    const int n = static_cast<int>(pts.size()) - 3;
    tris = {Make(n, n + 1, n + 2)};
    std::vector<std::pair<int, int>> edges;
    std::vector<Tri> keep;
    for (int p = 0; p < n; ++p) {
      const Eigen::Vector2d& x = pts[p];
      edges.clear();
      keep.clear();
      keep.reserve(tris.size() + 4);
      for (const Tri& t : tris) {
        if ((x - t.c).squaredNorm() < t.r2) {
          for (int e = 0; e < 3; ++e) edges.emplace_back(t.v[e], t.v[(e + 1) % 3]);
        } else {
          keep.push_back(t);
        }
      }
      // the cavity's boundary: edges of removed triangles whose reverse was not removed
      for (const auto& [a, b] : edges) {
        bool shared = false;
        for (const auto& [c, d] : edges) shared |= (c == b && d == a);
        if (!shared) keep.push_back(Make(a, b, p));
      }
      tris.swap(keep);
    }
  }
};

}  // namespace

GarmentPattern MeshOutline(const std::vector<Eigen::Vector2d>& poly, const MeshOutlineOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw Error(why);
  if (poly.size() < 3 || !(PolygonArea(poly) > 0))
    throw Error("mesh outline: the polygon must have >= 3 corners, counter-clockwise");
  const double h = o.spacing;
  std::vector<Eigen::Vector2d> pts;
  // outline nodes: each side split into equal pieces no longer than the spacing
  for (size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[(i + 1) % poly.size()];
    const int k = std::max(1, static_cast<int>(std::ceil((b - a).norm() / h - 1e-9)));
    for (int j = 0; j < k; ++j) pts.push_back(a + (b - a) * (static_cast<double>(j) / k));
  }
  Eigen::Vector2d lo = poly[0], hi = lo;
  for (const auto& v : poly) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  // interior nodes: equilateral triangular lattice, rows sqrt(3)/2 spacing apart, odd rows
  // shifted by half a spacing (no four lattice nodes are co-circular: a well-posed Delaunay)
  const double row = h * std::sqrt(3.0) / 2;
  for (int r = 0; lo.y() + r * row < hi.y(); ++r) {
    const double y = lo.y() + r * row;
    for (int c = 0; lo.x() + (c + 0.5 * (r % 2)) * h < hi.x(); ++c) {
      const Eigen::Vector2d q(lo.x() + (c + 0.5 * (r % 2)) * h, y);
      if (!InsidePolygon(poly, q)) continue;
      double dmin = 1e9;
      for (size_t i = 0; i < poly.size(); ++i)
        dmin = std::min(dmin, SegmentDistance(q, poly[i], poly[(i + 1) % poly.size()]));
      if (dmin >= o.border_clearance * h) pts.push_back(q);
    }
  }
  const int n = static_cast<int>(pts.size());
  const Eigen::Vector2d mid = (lo + hi) / 2;
  const double big = 20 * (hi - lo).maxCoeff();
  pts.push_back(mid + Eigen::Vector2d(-big, -big));
  pts.push_back(mid + Eigen::Vector2d(big, -big));
  pts.push_back(mid + Eigen::Vector2d(0, big));
  Delaunay dt(pts);
  dt.Run();
  GarmentPattern p;
  std::vector<int> remap(n, -1);
  for (const auto& t : dt.tris) {
    if (t.v[0] >= n || t.v[1] >= n || t.v[2] >= n) continue;  // touches the super triangle
    const Eigen::Vector2d& a = pts[t.v[0]];
    const Eigen::Vector2d& b = pts[t.v[1]];
    const Eigen::Vector2d& c = pts[t.v[2]];
    // a sliver of (nearly) collinear outline nodes on the hull, or a triangle outside
    if (0.5 * Cross(a, b, c) < 1e-4 * h * h) continue;
    if (!InsidePolygon(poly, (a + b + c) / 3)) continue;
    std::array<uint32_t, 3> tri = {static_cast<uint32_t>(t.v[0]), static_cast<uint32_t>(t.v[1]),
                                   static_cast<uint32_t>(t.v[2])};
    std::rotate(tri.begin(), std::min_element(tri.begin(), tri.end()), tri.end());
    p.triangles.push_back(tri);
  }
  // triangles in a canonical order (by their smallest-first index triples), then nodes
  // numbered in order of first appearance in that list: the order LoadGarmentPattern gives
  // when it reads the written OBJ back
  std::sort(p.triangles.begin(), p.triangles.end());
  for (auto& t : p.triangles)
    for (auto& v : t) {
      int& m = remap[v];
      if (m < 0) {
        m = static_cast<int>(p.vertices.size());
        p.vertices.push_back(pts[v]);
      }
      v = static_cast<uint32_t>(m);
    }
  const std::string problem = CheckPattern(p);
  if (!problem.empty()) throw Error("mesh outline: " + problem);
  const double want = PolygonArea(poly), got = p.Area();
  if (std::abs(got - want) > 1e-3 * want)
    throw Error("mesh outline: triangulated area " + Num(got) + " m^2 differs from the polygon's " +
                Num(want) + " m^2 (an outline side was not recovered)");
  return p;
}

std::vector<GarmentOutline> GarmentOutlines() {
  using V = Eigen::Vector2d;
  std::vector<GarmentOutline> g;
  // A square terry towel, ~0.5 x 0.5 m (a hand towel; thesis 4.6.2 flattens square towels).
  g.push_back({"towel",
               "square terry towel 0.5 x 0.5 m",
               {V(-0.25, -0.25), V(0.25, -0.25), V(0.25, 0.25), V(-0.25, 0.25)}});
  // A t-shirt laid flat, collar at +y: body 0.5 m wide and 0.6 m long, short sleeves angled
  // ~30 deg down, total 0.7 x 0.6 m (inside the default camera's |x| < 0.58, |y| < 0.43 m).
  // The armpit notches open at ~34 deg, wide enough for the mesher to keep every side.
  g.push_back({"tshirt",
               "t-shirt laid flat, 0.7 x 0.6 m, body 0.5 m wide",
               {V(-0.25, -0.30), V(0.25, -0.30),                             // hem
                V(0.25, 0.14),                                               // right armpit
                V(0.31, 0.05), V(0.35, 0.17),                                // right sleeve hem
                V(0.17, 0.27),                                               // right shoulder
                V(0.08, 0.30), V(0.04, 0.27), V(0.0, 0.26), V(-0.04, 0.27),  // collar
                V(-0.08, 0.30), V(-0.17, 0.27),                              // left shoulder
                V(-0.35, 0.17), V(-0.31, 0.05),                              // left sleeve
                V(-0.25, 0.14)}});                                           // left armpit
  // Shorts laid flat, waist at +y: 0.46 m waist, two legs 0.21 m wide at the hem, the crotch
  // 0.2 m above the hems (the gap between the legs opens at ~33 deg).
  g.push_back({"shorts",
               "shorts laid flat, two legs, 0.54 x 0.5 m",
               {V(-0.27, -0.25), V(-0.06, -0.25),  // left leg hem
                V(0.0, -0.05),                     // crotch
                V(0.06, -0.25), V(0.27, -0.25),    // right leg hem
                V(0.23, 0.25), V(-0.23, 0.25)}});  // waist
  return g;
}

}  // namespace cb::sim
