#include "sim/cloth_topology.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "cell/error.h"

namespace cb::sim {
namespace {

void MakeGrid(const ClothMaterial& mat, ClothTopology* t) {
  const int nx = mat.nodes_x, ny = mat.nodes_y, n = nx * ny;
  auto idx = [nx](int i, int j) { return j * nx + i; };
  t->grid = true;
  t->nodes_x = nx;
  t->rest.resize(n);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      t->rest[idx(i, j)] = Eigen::Vector2d(-mat.size_x / 2 + i * mat.SpacingX(),
                                           -mat.size_y / 2 + j * mat.SpacingY());
  t->mass.assign(n, mat.TotalMass() / n);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      if (i + 1 < nx) t->structural.push_back({idx(i, j), idx(i + 1, j)});
      if (j + 1 < ny) t->structural.push_back({idx(i, j), idx(i, j + 1)});
    }
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      t->shear.push_back({idx(i, j), idx(i + 1, j + 1)});
      t->shear.push_back({idx(i + 1, j), idx(i, j + 1)});
    }
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      if (i + 2 < nx) t->bending.push_back({idx(i, j), idx(i + 2, j)});
      if (j + 2 < ny) t->bending.push_back({idx(i, j), idx(i, j + 2)});
    }
  t->triangles.reserve(2 * (nx - 1) * (ny - 1));
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const uint32_t a = j * nx + i, b = a + 1, c = a + nx, d = c + 1;
      t->triangles.push_back({a, b, d});  // counter-clockwise seen from +z when flat
      t->triangles.push_back({a, d, c});
    }
}

void MakeMesh(const ClothMaterial& mat, ClothTopology* t) {
  const GarmentPattern& p = *mat.pattern_mesh;
  const int n = static_cast<int>(p.vertices.size());
  t->grid = false;
  Eigen::Vector2d lo = p.vertices[0], hi = lo;
  for (const auto& v : p.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const Eigen::Vector2d centre = (lo + hi) / 2;
  t->rest.resize(n);
  for (int k = 0; k < n; ++k) t->rest[k] = p.vertices[k] - centre;
  t->triangles = p.triangles;
  // lumped masses: each triangle gives a third of its area to each corner
  std::vector<double> area(n, 0.0);
  double total = 0;
  for (const auto& tri : p.triangles) {
    const Eigen::Vector2d u = p.vertices[tri[1]] - p.vertices[tri[0]];
    const Eigen::Vector2d v = p.vertices[tri[2]] - p.vertices[tri[0]];
    const double a = 0.5 * std::abs(u.x() * v.y() - u.y() * v.x());
    total += a;
    for (uint32_t c : tri) area[c] += a / 3;
  }
  t->mass.resize(n);
  for (int k = 0; k < n; ++k) t->mass[k] = mat.TotalMass() * area[k] / total;
  // edges -> the opposite corner(s) of the triangles on either side (std::map: sorted order)
  std::map<std::pair<int, int>, std::vector<int>> opposite;
  for (const auto& tri : p.triangles)
    for (int e = 0; e < 3; ++e) {
      const int a = tri[e], b = tri[(e + 1) % 3], c = tri[(e + 2) % 3];
      opposite[{std::min(a, b), std::max(a, b)}].push_back(c);
    }
  std::set<std::pair<int, int>> bends;
  for (const auto& [edge, opp] : opposite) {
    t->structural.push_back({edge.first, edge.second});
    if (opp.size() != 2) continue;  // a border edge has one triangle
    const std::pair<int, int> b = {std::min(opp[0], opp[1]), std::max(opp[0], opp[1])};
    if (opposite.count(b)) continue;  // already a triangle edge (tiny meshes)
    bends.insert(b);
  }
  for (const auto& b : bends) t->bending.push_back({b.first, b.second});
  // ring neighbourhoods for neighbour exclusion (self-collision, LayerPenetration)
  std::vector<std::vector<int>> adj(n);
  for (const auto& l : t->structural) {
    adj[l[0]].push_back(l[1]);
    adj[l[1]].push_back(l[0]);
  }
  t->rings.assign(n, {});
  std::vector<int> hops(n, -1), frontier, next, seen;
  for (int s = 0; s < n; ++s) {
    frontier = {s};
    seen = {s};
    hops[s] = 0;
    for (int h = 1; h <= ClothTopology::kMaxRings; ++h) {
      next.clear();
      for (int a : frontier)
        for (int b : adj[a])
          if (hops[b] < 0) {
            hops[b] = h;
            next.push_back(b);
            seen.push_back(b);
            t->rings[s].emplace_back(b, h);
          }
      frontier.swap(next);
    }
    for (int k : seen) hops[k] = -1;
    std::sort(t->rings[s].begin(), t->rings[s].end());
  }
}

}  // namespace

bool ClothTopology::Near(int a, int b, int r) const {
  if (a == b) return true;
  if (grid)
    return std::abs(a % nodes_x - b % nodes_x) <= r && std::abs(a / nodes_x - b / nodes_x) <= r;
  const auto& ring = rings[a];
  const auto it = std::lower_bound(ring.begin(), ring.end(), std::make_pair(b, 0));
  return it != ring.end() && it->first == b && it->second <= r;
}

ClothTopology MakeTopology(const ClothMaterial& mat) {
  std::string why;
  if (!mat.IsValid(&why)) throw Error(why);
  ClothTopology t;
  if (mat.pattern_mesh)
    MakeMesh(mat, &t);
  else
    MakeGrid(mat, &t);
  return t;
}

}  // namespace cb::sim
