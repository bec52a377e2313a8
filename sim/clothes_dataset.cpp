// The simulated clothes dataset (sim/clothes_dataset.h; docs/recognition.md "Simulated dataset").

#include "sim/clothes_dataset.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cell/error.h"
#include "sim/cloth_world.h"
#include "sim/crumple.h"
#include "sim/render/depth_renderer.h"
#include "sim/sensors/xtion.h"

namespace cb::sim {
namespace {

namespace fs = std::filesystem;
using V = Eigen::Vector2d;
constexpr double kPi = 3.14159265358979323846;

// splitmix64: a well-mixed 64-bit value of (seed, a, b), so every sample has its own stream.
uint64_t Mix(uint64_t seed, uint64_t a, uint64_t b) {
  uint64_t z = seed ^ (a * 0x9E3779B97F4A7C15ull) ^ (b * 0xC2B2AE3D27D4EB4Full);
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::vector<V> Centred(std::vector<V> p) {
  V lo = p[0], hi = p[0];
  for (const V& v : p) { lo = lo.cwiseMin(v); hi = hi.cwiseMax(v); }
  const V c = 0.5 * (lo + hi);
  for (V& v : p) v -= c;
  return p;
}

// Right half from the hem centre to the neck centre -> full CCW outline (left half mirrored).
std::vector<V> Mirror(const std::vector<V>& right, bool centre_first, bool centre_last) {
  std::vector<V> out = right;
  const int n = static_cast<int>(right.size());
  for (int i = n - 1 - (centre_last ? 1 : 0); i >= (centre_first ? 1 : 0); --i)
    out.push_back(V(-right[i].x(), right[i].y()));
  return out;
}

bool SegmentsCross(const V& a, const V& b, const V& c, const V& d) {
  const auto cross = [](const V& o, const V& p, const V& q) {
    return (p - o).x() * (q - o).y() - (p - o).y() * (q - o).x();
  };
  const double d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 &&
         d4 != 0;
}

void CheckSimple(const std::vector<V>& p, const std::string& what) {
  const int n = static_cast<int>(p.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;
      if (SegmentsCross(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n]))
        throw Error(what + ": the outline crosses itself (sides " + std::to_string(i) + " and " +
                    std::to_string(j) + ")");
    }
  if (PolygonArea(p) <= 0) throw Error(what + ": the outline is not counter-clockwise");
}

double U(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

std::string TwoDigits(int v) {
  char b[16];
  std::snprintf(b, sizeof(b), "%02d", v);
  return b;
}

void WriteAtomically(const fs::path& path, const std::function<void(const std::string&)>& write) {
  const fs::path tmp = path.parent_path() / (".tmp_" + path.filename().string());
  write(tmp.string());
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw Error("dataset: cannot rename " + tmp.string() + " to " + path.string() + ": " +
                      ec.message());
}

void WritePng(const fs::path& path, const cv::Mat& image) {
  WriteAtomically(path, [&](const std::string& tmp) {
    // The temporary name must keep the .png extension for OpenCV to pick the encoder.
    if (!cv::imwrite(tmp, image)) throw Error("dataset: cannot write " + tmp);
  });
}

nlohmann::json ItemJson(const ClothesItem& it) {
  nlohmann::json j;
  j["id"] = it.id;
  j["category"] = it.category;
  j["category_name"] = it.category_name;
  j["scale"] = it.scale;
  if (it.category_name == "jeans") {
    j["cut"] = {{"waist_width", it.jeans.waist_width}, {"length", it.jeans.length},
                {"rise", it.jeans.rise}, {"hem_width", it.jeans.hem_width},
                {"leg_gap_deg", it.jeans.leg_gap}};
  } else if (it.category_name == "towel") {
    j["cut"] = {{"size_x", it.towel_x}, {"size_y", it.towel_y}};
  } else {
    const TopCut& c = it.top;
    j["cut"] = {{"body_width", c.body_width}, {"body_length", c.body_length},
                {"armhole", c.armhole}, {"sleeve_length", c.sleeve_length},
                {"cuff_width", c.cuff_width}, {"sleeve_angle_deg", c.sleeve_angle},
                {"neck_width", c.neck_width}, {"neck_depth", c.neck_depth},
                {"collar", c.collar}, {"tail", c.tail}, {"hem_band", c.hem_band}};
  }
  j["material"] = {{"areal_density_kg_m2", it.areal_density}, {"layers", it.layers},
                   {"thickness_m", it.thickness}, {"bending_klst", it.bending}};
  j["spacing_m"] = it.spacing;
  j["area_m2"] = PolygonArea(it.outline);
  return j;
}

}  // namespace

const std::vector<std::string>& ClothesCategories() {
  static const std::vector<std::string> k{"tshirt", "shirt", "sweater", "jeans", "towel"};
  return k;
}

std::vector<V> TopOutline(const TopCut& c) {
  const double W = c.body_width / 2, top = c.body_length / 2, bottom = -c.body_length / 2;
  const double a = c.sleeve_angle * kPi / 180.0;
  if (c.sleeve_angle < 0 || c.sleeve_angle > 60 || c.armhole <= 0.05 ||
      c.armhole >= c.body_length * 0.6 || c.neck_width >= c.body_width * 0.7 ||
      c.sleeve_length <= 0.03 || c.cuff_width <= 0.03)
    throw Error("top outline: cut out of range");
  std::vector<V> r;
  if (c.tail > 0) {
    r.push_back(V(0, bottom - c.tail));
    r.push_back(V(W, bottom + 0.3 * c.tail));
  } else if (c.hem_band > 0) {
    r.push_back(V(0, bottom));
    r.push_back(V(0.92 * W, bottom));
    r.push_back(V(W, bottom + c.hem_band));
  } else {
    r.push_back(V(0, bottom));
    r.push_back(V(W, bottom));
  }
  const V armpit(W, top - c.armhole);
  const V d(std::cos(a), -std::sin(a)), n(std::sin(a), std::cos(a));
  const V under = armpit + c.sleeve_length * d;
  const V cuff = under + c.cuff_width * n;
  r.push_back(armpit);
  r.push_back(under);
  r.push_back(cuff);
  const double shoulder_x = std::max(c.neck_width / 2 + 0.04, W - 0.03);
  r.push_back(V(shoulder_x, top - 0.03));
  if (c.collar) {
    // Collar band raised at the neck side, a pointed collar tip, the placket notch between the
    // tips (thesis 5.4.1's shirts: the collar is what tells them from sweaters seen flat).
    r.push_back(V(c.neck_width / 2, top + 0.01));
    r.push_back(V(0.03, top - c.neck_depth - 0.03));
    r.push_back(V(0, top - c.neck_depth - 0.01));
  } else {
    r.push_back(V(c.neck_width / 2, top));
    r.push_back(V(0, top - c.neck_depth));
  }
  const std::vector<V> p = Centred(Mirror(r, true, true));
  CheckSimple(p, "top outline");
  return p;
}

std::vector<V> JeansOutline(const JeansCut& c) {
  const double W = c.waist_width / 2, top = c.length / 2, bottom = -c.length / 2;
  const double leg = c.length - c.rise;
  if (c.rise <= 0.1 || leg <= 0.1 || c.hem_width <= 0.05 || c.leg_gap < 5 || c.leg_gap > 60)
    throw Error("jeans outline: cut out of range");
  const double inner = leg * std::tan(c.leg_gap / 2 * kPi / 180.0);
  std::vector<V> r;
  r.push_back(V(0, top - c.rise));                    // crotch
  r.push_back(V(inner, bottom));                      // inner hem
  r.push_back(V(inner + c.hem_width, bottom));        // outer hem
  r.push_back(V(std::max(W + 0.02, inner + c.hem_width - 0.02), top - 0.18));  // hip
  r.push_back(V(W, top));                             // waist
  r.push_back(V(0, top));                             // waist centre (front rise)
  std::vector<V> p = Mirror(r, true, true);
  p = Centred(p);
  CheckSimple(p, "jeans outline");
  return p;
}

std::vector<V> TowelOutline(double sx, double sy) {
  if (!(sx > 0.05 && sy > 0.05)) throw Error("towel outline: size out of range");
  return {V(-sx / 2, -sy / 2), V(sx / 2, -sy / 2), V(sx / 2, sy / 2), V(-sx / 2, sy / 2)};
}

bool ClothesDatasetOptions::IsValid(std::string* why) const {
  const auto fail = [&](const std::string& m) { if (why) *why = m; return false; };
  if (out.empty()) return fail("no output folder");
  if (categories.empty()) return fail("no category");
  for (const std::string& c : categories) {
    bool known = false;
    for (const std::string& k : ClothesCategories()) known |= c == k;
    if (!known) return fail("unknown category '" + c + "' (tshirt, shirt, sweater, jeans, towel)");
  }
  if (items < 1 || items > 99) return fail("items must be in 1..99");
  if (configs < 1 || configs > 999) return fail("configs must be in 1..999");
  if (!(spacing >= 0.01 && spacing <= 0.05)) return fail("spacing must be in [0.01, 0.05] m");
  if (max_drops < 1 || max_drops > 5) return fail("max drops must be in 1..5");
  if (!(camera_height >= 0.8 && camera_height <= 3.0)) return fail("camera height must be in [0.8, 3] m");
  return true;
}

std::vector<ClothesItem> MakeClothesItems(const ClothesDatasetOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw Error("dataset: " + why);
  std::vector<ClothesItem> items;
  const auto& all = ClothesCategories();
  for (int ci = 0; ci < static_cast<int>(all.size()); ++ci) {
    bool wanted = false;
    for (const std::string& c : o.categories) wanted |= c == all[ci];
    for (int k = 0; k < o.items; ++k) {
      ClothesItem it;
      it.category = ci + 1;
      it.category_name = all[ci];
      it.id = ci * o.items + k + 1;  // ids do not depend on the subset of categories
      it.spacing = o.spacing;
      std::mt19937_64 rng(Mix(o.seed, 1000 + it.category, k));
      it.scale = U(rng, 0.88, 1.12);
      const double s = it.scale;
      TopCut& t = it.top;
      const std::string& name = all[ci];
      // Base cuts: adult garments laid flat (sizes S-L); materials per layer from typical
      // fabric weights (single jersey 130-190 g/m^2, shirting poplin 100-140, knitwear 250-400,
      // denim 340-470 (10-14 oz/yd^2), terry 300-500). Bending kLST are relative guesses:
      // woven and denim stiffer than jersey (docs/recognition.md "Simulated dataset").
      if (name == "tshirt") {
        t.body_width = s * U(rng, 0.46, 0.54);
        t.body_length = s * U(rng, 0.62, 0.72);
        t.armhole = s * U(rng, 0.19, 0.23);
        t.sleeve_length = s * U(rng, 0.14, 0.22);
        t.cuff_width = s * U(rng, 0.13, 0.17);
        t.sleeve_angle = U(rng, 25, 38);
        t.neck_width = s * U(rng, 0.16, 0.2);
        t.neck_depth = s * U(rng, 0.03, 0.08);
        it.areal_density = U(rng, 0.13, 0.19);
        it.thickness = U(rng, 0.0012, 0.0018);
        it.bending = U(rng, 0.03, 0.06);
      } else if (name == "shirt") {
        t.body_width = s * U(rng, 0.48, 0.56);
        t.body_length = s * U(rng, 0.7, 0.8);
        t.armhole = s * U(rng, 0.2, 0.24);
        t.sleeve_length = s * U(rng, 0.5, 0.58);
        t.cuff_width = s * U(rng, 0.09, 0.12);
        t.sleeve_angle = U(rng, 48, 56);
        t.neck_width = s * U(rng, 0.14, 0.17);
        t.neck_depth = s * U(rng, 0.02, 0.035);
        t.collar = true;
        t.tail = s * U(rng, 0.03, 0.06);
        it.areal_density = U(rng, 0.10, 0.14);
        it.thickness = U(rng, 0.0008, 0.0012);
        it.bending = U(rng, 0.06, 0.12);
      } else if (name == "sweater") {
        t.body_width = s * U(rng, 0.5, 0.58);
        t.body_length = s * U(rng, 0.62, 0.7);
        t.armhole = s * U(rng, 0.21, 0.25);
        t.sleeve_length = s * U(rng, 0.48, 0.56);
        t.cuff_width = s * U(rng, 0.08, 0.1);
        t.sleeve_angle = U(rng, 48, 56);
        t.neck_width = s * U(rng, 0.17, 0.21);
        t.neck_depth = s * U(rng, 0.04, 0.07);
        t.hem_band = s * U(rng, 0.05, 0.07);
        it.areal_density = U(rng, 0.25, 0.40);
        it.thickness = U(rng, 0.0025, 0.004);
        it.bending = U(rng, 0.05, 0.1);
      } else if (name == "jeans") {
        JeansCut& j = it.jeans;
        j.waist_width = s * U(rng, 0.38, 0.44);
        j.length = s * U(rng, 0.95, 1.05);
        j.rise = s * U(rng, 0.25, 0.3);
        j.hem_width = s * U(rng, 0.17, 0.22);
        j.leg_gap = U(rng, 24, 30);
        it.areal_density = U(rng, 0.34, 0.47);
        it.thickness = U(rng, 0.0015, 0.002);
        it.bending = U(rng, 0.15, 0.3);
      } else {  // towel
        it.towel_x = s * U(rng, 0.45, 0.75);
        it.towel_y = s * U(rng, 0.35, 0.55);
        it.areal_density = U(rng, 0.30, 0.50);
        it.thickness = U(rng, 0.003, 0.005);
        it.bending = U(rng, 0.05, 0.12);
        it.layers = 1;
      }
      it.outline = name == "jeans"   ? JeansOutline(it.jeans)
                   : name == "towel" ? TowelOutline(it.towel_x, it.towel_y)
                                     : TopOutline(it.top);
      if (wanted) items.push_back(it);
    }
  }
  return items;
}

ClothMaterial ItemMaterial(const ClothesItem& it) {
  MeshOutlineOptions mo;
  mo.spacing = it.spacing;
  auto mesh = std::make_shared<GarmentPattern>(MeshOutline(it.outline, mo));
  ClothMaterial m;
  m.name = it.category_name + "_" + std::to_string(it.id);
  m.pattern = m.name;
  m.pattern_mesh = mesh;
  m.layers = it.layers;
  m.mass = it.areal_density * mesh->Area();
  m.thickness = it.thickness;
  m.bending_stiffness = it.bending;
  m.self_collision_distance = 0.9 * it.spacing;
  std::string why;
  if (!m.IsValid(&why)) throw Error("dataset: item " + std::to_string(it.id) + ": " + why);
  return m;
}

ClothesDatasetStats MakeClothesDataset(const ClothesDatasetOptions& o,
                                       const DatasetProgress& progress) {
  const std::vector<ClothesItem> items = MakeClothesItems(o);
  std::vector<fs::path> roots{o.out};
  if (!o.xtion_out.empty()) roots.push_back(o.xtion_out);
  for (const fs::path& root : roots) {
    std::error_code ec;
    fs::create_directories(root, ec);
    if (ec) throw Error("dataset: cannot create folder " + root.string() + ": " + ec.message());
    nlohmann::json j;
    j["format"] = "clothbench-clothes-dataset 1";
    j["layout"] = "NN/clothes_N_capture_M_{rgb,depth,mask}.png, depth uint16 0.1 mm";
    j["seed"] = o.seed;
    j["configs"] = o.configs;
    j["items_per_category"] = o.items;
    j["max_drops"] = o.max_drops;
    j["camera_height_m"] = o.camera_height;
    j["sensor"] = (root == fs::path(o.out) && !o.xtion) ? "ideal" : "xtion";
    j["items"] = nlohmann::json::array();
    for (const ClothesItem& it : items) j["items"].push_back(ItemJson(it));
    WriteAtomically(root / "items.json", [&](const std::string& tmp) {
      std::ofstream f(tmp);
      f << j.dump(1) << "\n";
      if (!f) throw Error("dataset: cannot write " + tmp);
    });
  }

  // A VGA Xtion-like camera (fx = 570.3 px: the dataset loader's NominalCamera) straight down.
  CameraModel camera = CameraModel::DefaultOverhead();
  camera.world_T_camera.translation().z() = o.camera_height;
  camera = XtionCamera(camera.world_T_camera);
  DepthRendererOptions ro;
  std::unique_ptr<DepthRenderer> renderer;
  ClothWorldOptions wo;
  wo.table_size_x = 2.4;  // the flat jeans and sweaters are up to ~1.3 m
  wo.table_size_y = 2.0;

  ClothesDatasetStats stats;
  const int total = static_cast<int>(items.size()) * o.configs;
  int index = 0;
  for (const ClothesItem& it : items) {
    std::unique_ptr<ClothMaterial> material;
    for (int config = 1; config <= o.configs; ++config, ++index) {
      const std::string base = "clothes_" + std::to_string(it.id) + "_capture_" +
                               std::to_string(config) + "_";
      const std::string folder = TwoDigits(it.category);
      const std::string name = folder + "/" + base;
      bool complete = true;
      for (const fs::path& root : roots)
        for (const char* kind : {"rgb", "depth", "mask"})
          complete &= fs::exists(root / folder / (base + kind + ".png"));
      if (complete) {
        ++stats.skipped;
        if (progress) progress(index, total, name, true, 0.0);
        continue;
      }
      const auto t0 = std::chrono::steady_clock::now();
      if (!material) material = std::make_unique<ClothMaterial>(ItemMaterial(it));
      std::mt19937_64 rng(Mix(o.seed, it.id, config));
      ClothWorld world(*material, wo, 0.0);
      const bool flat = config == o.configs;
      if (!flat) {
        CrumpleOptions co;
        co.seed = Mix(o.seed ^ 0x5eedull, it.id, config);
        co.drops = 1 + static_cast<int>(rng() % static_cast<uint64_t>(o.max_drops));
        const CrumpleResult r = Crumple(&world, co);
        if (!r.ok)
          throw Error("dataset: " + name + " (crumple seed " + std::to_string(co.seed) +
                      "): " + r.reason);
      }
      TriangleMesh cloth = world.ClothMesh();
      {
        // A random turn in the table plane (a flat garment is laid at any angle; crumpled
        // states get one too), kept within +-10 deg of the long axis or its reverse so that
        // the largest garments stay in view.
        const double yaw = U(rng, -0.175, 0.175) + ((rng() & 1) ? kPi : 0.0);
        Eigen::Vector3f c = Eigen::Vector3f::Zero();
        for (const auto& v : cloth.vertices) c += v;
        c /= static_cast<float>(cloth.vertices.size());
        const float cs = static_cast<float>(std::cos(yaw)), sn = static_cast<float>(std::sin(yaw));
        for (auto& v : cloth.vertices) {
          const float x = v.x() - c.x(), y = v.y() - c.y();
          v.x() = cs * x - sn * y;
          v.y() = sn * x + cs * y;
        }
      }
      const TriangleMesh table = world.TableMesh();
      if (!renderer) renderer = std::make_unique<DepthRenderer>(camera, ro);
      const Frame frame = renderer->Render({&table, &cloth});
      for (int r = 0; r < static_cast<int>(roots.size()); ++r) {
        const bool xtion = r == 1 || o.xtion;
        cv::Mat depth_m = frame.depth;
        if (xtion)
          depth_m = ApplyXtionNoise(frame.depth, camera, XtionOptions{}, Mix(o.seed, 77, it.id),
                                    static_cast<uint64_t>(config));
        cv::Mat depth(depth_m.size(), CV_16U, cv::Scalar(0));
        cv::Mat mask(depth_m.size(), CV_8U, cv::Scalar(0));
        for (int y = 0; y < depth.rows; ++y)
          for (int x = 0; x < depth.cols; ++x) {
            const float z = depth_m.at<float>(y, x);
            if (std::isfinite(z) && z > 0 && z < 6.5f) {
              depth.at<uint16_t>(y, x) = static_cast<uint16_t>(std::lround(z * 1e4));
              // Where the sensor has no depth the garment cannot be segmented from it either.
              mask.at<uint8_t>(y, x) = frame.mask.at<uint8_t>(y, x) ? 255 : 0;
            }
          }
        if (cv::countNonZero(mask) == 0)
          throw Error("dataset: " + name + ": the garment is not in view");
        const fs::path dir = roots[r] / folder;
        std::error_code ec;
        fs::create_directories(dir, ec);
        if (ec) throw Error("dataset: cannot create folder " + dir.string() + ": " + ec.message());
        cv::Mat rgb = frame.rgb.empty() ? cv::Mat(depth.size(), CV_8UC3, cv::Scalar(0)) : frame.rgb;
        // The depth map last: the loader lists a sample by its depth map.
        WritePng(dir / (base + "rgb.png"), rgb);
        WritePng(dir / (base + "mask.png"), mask);
        WritePng(dir / (base + "depth.png"), depth);
      }
      const double sec =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      ++stats.written;
      stats.seconds_written += sec;
      if (progress) progress(index, total, name, false, sec);
    }
  }
  return stats;
}

}  // namespace cb::sim

namespace cb::sim {

int ImportDepthMap(const std::string& depth_png, const std::string& dir, int category, int item,
                   int configuration, const ImportDepthOptions& o) {
  const cv::Mat raw = cv::imread(depth_png, cv::IMREAD_UNCHANGED);
  if (raw.empty()) throw Error("import: cannot read " + depth_png);
  if (raw.type() != CV_16U) throw Error("import: " + depth_png + " is not a 16-bit PNG");
  // The dataset loader's camera: fx = fy = 570.3 px at 640 px, centred (dataset.h).
  const double f = 570.3 * raw.cols / 640.0, cx = (raw.cols - 1) / 2.0, cy = (raw.rows - 1) / 2.0;
  std::vector<Eigen::Vector3d> pts;
  std::vector<cv::Point> pix;
  for (int y = 0; y < raw.rows; y += 2)
    for (int x = 0; x < raw.cols; x += 2)
      if (const int v = raw.at<uint16_t>(y, x)) {
        const double z = v * o.units;
        pts.emplace_back((x - cx) / f * z, (y - cy) / f * z, z);
      }
  if (pts.size() < 100) throw Error("import: " + depth_png + " has too few depth pixels");
  std::mt19937_64 rng(1);
  std::uniform_int_distribution<size_t> pick(0, pts.size() - 1);
  Eigen::Vector3d best_n(0, 0, 1);
  double best_d = 0;
  size_t best = 0;
  for (int it = 0; it < o.iterations; ++it) {
    const Eigen::Vector3d a = pts[pick(rng)], b = pts[pick(rng)], c = pts[pick(rng)];
    Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() < 1e-9) continue;
    n.normalize();
    if (n.z() > 0) n = -n;  // normal towards the camera
    const double d = -n.dot(a);
    size_t in = 0;
    for (const auto& p : pts) in += std::abs(n.dot(p) + d) < o.plane_inlier;
    if (in > best) { best = in; best_n = n; best_d = d; }
  }
  if (best < pts.size() / 5) throw Error("import: " + depth_png + ": no table plane found");
  // Least squares on the inliers: z = a x + b y + c (the plane is seen nearly face-on).
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  for (const auto& p : pts)
    if (std::abs(best_n.dot(p) + best_d) < o.plane_inlier) {
      const Eigen::Vector3d q(p.x(), p.y(), 1.0);
      A += q * q.transpose();
      r += q * p.z();
    }
  const Eigen::Vector3d abc = A.ldlt().solve(r);
  Eigen::Vector3d n(abc.x(), abc.y(), -1.0);
  const double norm = n.norm();
  n /= norm;  // n.p + c / norm = 0 on the plane; n points towards the camera (-z)
  const double d = abc.z() / norm;
  cv::Mat above(raw.size(), CV_8U, cv::Scalar(0));
  for (int y = 0; y < raw.rows; ++y)
    for (int x = 0; x < raw.cols; ++x)
      if (const int v = raw.at<uint16_t>(y, x)) {
        const double z = v * o.units;
        const Eigen::Vector3d p((x - cx) / f * z, (y - cy) / f * z, z);
        if (n.dot(p) + d > o.above) above.at<uint8_t>(y, x) = 255;
      }
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(above, labels, stats, centroids, 8);
  int biggest = 0, area = 0;
  for (int l = 1; l < count; ++l)
    if (stats.at<int>(l, cv::CC_STAT_AREA) > area) { area = stats.at<int>(l, cv::CC_STAT_AREA); biggest = l; }
  if (biggest == 0) throw Error("import: " + depth_png + ": nothing above the table plane");
  cv::Mat mask = labels == biggest;
  // Fill holes: the background is what the border reaches through non-mask pixels.
  cv::Mat filled = mask.clone();
  cv::Mat flood = ~mask;
  cv::floodFill(flood, cv::Point(0, 0), cv::Scalar(0));
  filled |= flood;
  cv::Mat depth(raw.size(), CV_16U, cv::Scalar(0));
  for (int y = 0; y < raw.rows; ++y)
    for (int x = 0; x < raw.cols; ++x)
      if (const int v = raw.at<uint16_t>(y, x))
        depth.at<uint16_t>(y, x) =
            static_cast<uint16_t>(std::min(65535L, std::lround(v * o.units * 1e4)));
  const fs::path folder = fs::path(dir) / TwoDigits(category);
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw Error("import: cannot create folder " + folder.string() + ": " + ec.message());
  const std::string base =
      "clothes_" + std::to_string(item) + "_capture_" + std::to_string(configuration) + "_";
  WritePng(folder / (base + "mask.png"), filled);
  WritePng(folder / (base + "depth.png"), depth);
  return cv::countNonZero(filled);
}

}  // namespace cb::sim
