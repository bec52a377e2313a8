#include "benchmarks/referee/referee.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "cell/error.h"

namespace cb::bench {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Twice the signed area of (a, b, p): > 0 when p lies left of a -> b.
double Edge(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
  return (b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x());
}

// Table-plane coordinates in exact integers: 1/1024 of the grid pitch (2 um at 2 mm). Sample
// points and node positions on this lattice make edge tests exact, so a point on an edge shared
// by two triangles of one sheet is counted by exactly one of them (floating-point edge functions
// would give both, or neither, a sign by rounding).
constexpr int64_t kSub = 1024;
using P2 = std::array<int64_t, 2>;

int64_t EdgeI(const P2& a, const P2& b, const P2& p) {
  return (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
}

// Tie rule for samples exactly on an edge: of the two directions a shared edge is walked in by
// its two triangles, exactly one owns the edge.
bool OwnsEdge(const P2& a, const P2& b) {
  const int64_t dx = b[0] - a[0], dy = b[1] - a[1];
  return dy > 0 || (dy == 0 && dx < 0);
}

struct Grid {
  double x0 = 0, y0 = 0, pitch = 0;
  int nx = 0, ny = 0;
  std::vector<int> layers;   // triangles (sheets) over each sample point
  std::vector<double> top;   // highest sheet's z there
};

// The cloth's bounding box on the table plane (x, y of its nodes).
std::pair<Eigen::Vector2d, Eigen::Vector2d> TableBox(const RefereeCloth& c) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  for (const auto& p : c.nodes) {
    lo = lo.cwiseMin(p.head<2>());
    hi = hi.cwiseMax(p.head<2>());
  }
  return {lo, hi};
}

// Every triangle's projection on the table, sampled at the grid's cell centres: how many sheets
// lie over each point and how high the top one is.
Grid SampleLayers(const RefereeCloth& c, double pitch) {
  const auto [lo, hi] = TableBox(c);
  Grid g;
  g.pitch = pitch;
  g.x0 = lo.x() - pitch;
  g.y0 = lo.y() - pitch;
  g.nx = static_cast<int>(std::ceil((hi.x() - lo.x()) / pitch)) + 2;
  g.ny = static_cast<int>(std::ceil((hi.y() - lo.y()) / pitch)) + 2;
  g.layers.assign(size_t(g.nx) * g.ny, 0);
  g.top.assign(size_t(g.nx) * g.ny, -std::numeric_limits<double>::infinity());
  std::vector<P2> q(c.nodes.size());
  for (size_t i = 0; i < c.nodes.size(); ++i)
    q[i] = {std::llround((c.nodes[i].x() - g.x0) / pitch * kSub),
            std::llround((c.nodes[i].y() - g.y0) / pitch * kSub)};
  // sample (i, j) sits at ((i + 1/2) pitch, (j + 1/2) pitch) from the grid's origin
  auto sample = [](int i, int j) { return P2{(2 * i + 1) * kSub / 2, (2 * j + 1) * kSub / 2}; };
  for (const auto& t : c.triangles) {
    P2 a = q[t[0]], b = q[t[1]], d = q[t[2]];
    double za = c.nodes[t[0]].z(), zb = c.nodes[t[1]].z(), zd = c.nodes[t[2]].z();
    int64_t area2 = EdgeI(a, b, d);
    if (area2 == 0) continue;  // seen edge-on: covers no area
    if (area2 < 0) {           // a sheet seen from below (folded over)
      std::swap(b, d);
      std::swap(zb, zd);
      area2 = -area2;
    }
    const int64_t xlo = std::min({a[0], b[0], d[0]}), xhi = std::max({a[0], b[0], d[0]});
    const int64_t ylo = std::min({a[1], b[1], d[1]}), yhi = std::max({a[1], b[1], d[1]});
    // samples with (2i + 1) kSub / 2 in [lo, hi]
    auto first = [](int64_t lo_q) {
      return static_cast<int>(std::ceil((double(lo_q) / kSub - 0.5)));
    };
    auto last = [](int64_t hi_q) {
      return static_cast<int>(std::floor((double(hi_q) / kSub - 0.5)));
    };
    const int i0 = std::max(0, first(xlo)), i1 = std::min(g.nx - 1, last(xhi));
    const int j0 = std::max(0, first(ylo)), j1 = std::min(g.ny - 1, last(yhi));
    const bool own_a = OwnsEdge(b, d), own_b = OwnsEdge(d, a), own_d = OwnsEdge(a, b);
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const P2 p = sample(i, j);
        const int64_t wa = EdgeI(b, d, p), wb = EdgeI(d, a, p), wd = EdgeI(a, b, p);
        if (wa < 0 || wb < 0 || wd < 0) continue;
        if ((wa == 0 && !own_a) || (wb == 0 && !own_b) || (wd == 0 && !own_d)) continue;
        const size_t k = size_t(j) * g.nx + i;
        ++g.layers[k];
        const double z = (double(wa) * za + double(wb) * zb + double(wd) * zd) / double(area2);
        g.top[k] = std::max(g.top[k], z);
      }
    }
  }
  return g;
}

double Num(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.contains(key)) throw Error(where + ": field '" + key + "': missing");
  const auto& v = j.at(key);
  if (v.is_null()) return kNaN;
  if (!v.is_number()) throw Error(where + ": field '" + key + "': not a number");
  return v.get<double>();
}

nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace

bool RefereeCloth::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (triangles.empty()) return fail("the cloth has no triangles");
  for (const auto& t : triangles)
    for (uint32_t i : t)
      if (i >= nodes.size()) return fail("a triangle refers to node " + std::to_string(i) +
                                          " of " + std::to_string(nodes.size()));
  for (const auto& p : nodes)
    if (!p.allFinite()) return fail("a node position is not finite");
  if (!(thickness >= 0 && std::isfinite(thickness))) return fail("thickness must be >= 0 m");
  if (!(flat_area > 0 && std::isfinite(flat_area))) return fail("flat_area must be > 0 m^2");
  return true;
}

std::optional<RefereeCloth> RefereeClothOf(const GroundTruth& truth) {
  RefereeCloth c;
  c.triangles = truth.Triangles();
  c.thickness = truth.Thickness();
  if (c.triangles.empty() || !std::isfinite(c.thickness)) return std::nullopt;
  c.nodes = truth.NodePositions();
  c.flat_area = truth.FlatArea();
  return c;
}

bool RefereeOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(grid > 0 && grid < 0.1)) return fail("grid must be in (0, 0.1) m");
  if (!(wrinkle_height > 0 && wrinkle_height < 1)) return fail("wrinkle_height must be in (0, 1) m");
  if (!camera.IsValid(why)) return false;
  if (!(camera.world_T_camera.translation().z() > 0))
    return fail("the ideal camera must stand above the table (z > 0)");
  return flatness.IsValid(why) && calibration.IsValid(why);
}

Frame IdealClothRender(const RefereeCloth& cloth, const CameraModel& intrinsics) {
  const auto [lo, hi] = TableBox(cloth);
  Frame f;
  f.camera = intrinsics;
  // Straight down (the default overhead camera's orientation) over the bounding box's centre.
  Eigen::Isometry3d pose = CameraModel::DefaultOverhead().world_T_camera;
  const Eigen::Vector2d centre = 0.5 * (lo + hi);
  pose.translation() = Eigen::Vector3d(centre.x(), centre.y(),
                                       intrinsics.world_T_camera.translation().z());
  f.camera.world_T_camera = pose;
  const int w = intrinsics.width, h = intrinsics.height;
  f.depth = cv::Mat(h, w, CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  f.mask = cv::Mat(h, w, CV_8U, cv::Scalar(0));
  const Eigen::Isometry3d camera_T_world = pose.inverse();
  std::vector<Eigen::Vector2d> px(cloth.nodes.size());
  std::vector<double> z(cloth.nodes.size());
  for (size_t i = 0; i < cloth.nodes.size(); ++i) {
    const Eigen::Vector3d pc = camera_T_world * cloth.nodes[i];
    z[i] = pc.z();
    px[i] = pc.z() > 0 ? f.camera.Project(pc) : Eigen::Vector2d(kNaN, kNaN);
  }
  for (const auto& t : cloth.triangles) {
    const Eigen::Vector2d &a = px[t[0]], &b = px[t[1]], &d = px[t[2]];
    if (!(a.allFinite() && b.allFinite() && d.allFinite())) continue;  // behind the camera
    const double area2 = Edge(a, b, d);
    if (!(std::abs(area2) > 1e-12)) continue;
    const Eigen::Vector2d tlo = a.cwiseMin(b).cwiseMin(d), thi = a.cwiseMax(b).cwiseMax(d);
    const int u0 = std::max(0, static_cast<int>(std::ceil(tlo.x())));
    const int u1 = std::min(w - 1, static_cast<int>(std::floor(thi.x())));
    const int v0 = std::max(0, static_cast<int>(std::ceil(tlo.y())));
    const int v1 = std::min(h - 1, static_cast<int>(std::floor(thi.y())));
    const double ia = 1 / z[t[0]], ib = 1 / z[t[1]], id = 1 / z[t[2]];
    for (int v = v0; v <= v1; ++v) {
      float* row = f.depth.ptr<float>(v);
      uint8_t* m = f.mask.ptr<uint8_t>(v);
      for (int u = u0; u <= u1; ++u) {
        const Eigen::Vector2d p(u, v);
        // barycentric weights, signs follow the triangle's orientation in the image
        const double la = Edge(b, d, p) / area2, lb = Edge(d, a, p) / area2,
                     ld = Edge(a, b, p) / area2;
        if (la < 0 || lb < 0 || ld < 0) continue;
        const float zp = static_cast<float>(1 / (la * ia + lb * ib + ld * id));
        if (!(row[u] <= zp)) {  // nearer, or the first surface (NaN)
          row[u] = zp;
          m[u] = 255;
        }
      }
    }
  }
  return f;
}

RefereeFigures Judge(const RefereeCloth& cloth, const RefereeOptions& options) {
  std::string why;
  if (!cloth.IsValid(&why)) throw Error("referee: invalid cloth state: " + why);
  if (!options.IsValid(&why)) throw Error("referee: invalid options: " + why);
  const Grid g = SampleLayers(cloth, options.grid);
  const double cell_area = options.grid * options.grid;
  RefereeFigures r;
  long covered = 0, layered = 0, wrinkled = 0;
  for (size_t k = 0; k < g.layers.size(); ++k) {
    const int n = g.layers[k];
    if (n == 0) continue;
    ++covered;
    if (n >= 2) ++layered;
    r.max_layers = std::max(r.max_layers, n);
    const double rest = cloth.thickness / 2 + (n - 1) * cloth.thickness;
    const double above = std::max(0.0, g.top[k] - rest);
    r.max_wrinkle_height = std::max(r.max_wrinkle_height, above);
    if (above > options.wrinkle_height) ++wrinkled;
  }
  r.projected_area = covered * cell_area;
  r.coverage = r.projected_area / cloth.flat_area;
  r.layered_fraction = layered * cell_area / cloth.flat_area;
  r.wrinkled_fraction = wrinkled * cell_area / cloth.flat_area;
  const Frame ideal = IdealClothRender(cloth, options.camera);
  r.global_instability = perception::GlobalInstability(ideal, options.flatness);
  r.global_percent = perception::ToPercent(r.global_instability, options.calibration.global_flat,
                                           options.calibration.global_worst);
  return r;
}

nlohmann::json RefereeToJson(const RefereeFigures& f) {
  return {{"projected_area", Num(f.projected_area)},
          {"coverage", Num(f.coverage)},
          {"layered_fraction", Num(f.layered_fraction)},
          {"max_layers", f.max_layers},
          {"max_wrinkle_height", Num(f.max_wrinkle_height)},
          {"wrinkled_fraction", Num(f.wrinkled_fraction)},
          {"global_instability", Num(f.global_instability)},
          {"global_percent", Num(f.global_percent)}};
}

RefereeFigures RefereeFromJson(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) throw Error(where + ": not an object");
  RefereeFigures f;
  f.projected_area = Num(j, "projected_area", where);
  f.coverage = Num(j, "coverage", where);
  f.layered_fraction = Num(j, "layered_fraction", where);
  if (!j.contains("max_layers") || !j.at("max_layers").is_number_integer())
    throw Error(where + ": field 'max_layers': missing or not an integer");
  f.max_layers = j.at("max_layers").get<int>();
  f.max_wrinkle_height = Num(j, "max_wrinkle_height", where);
  f.wrinkled_fraction = Num(j, "wrinkled_fraction", where);
  f.global_instability = Num(j, "global_instability", where);
  f.global_percent = Num(j, "global_percent", where);
  return f;
}

}  // namespace cb::bench
