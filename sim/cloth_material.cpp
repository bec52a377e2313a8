#include "sim/cloth_material.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "cell/error.h"

namespace cb::sim {
namespace {

bool Fail(std::string* why, const std::string& m) {
  if (why) *why = m;
  return false;
}

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

// One field of the YAML preset: its key, kind, allowed range, and where it lives.
struct Field {
  const char* key;
  enum Kind { kString, kInt, kDouble } kind;
  double lo, hi;  // inclusive range for numbers
  bool lo_open;   // true: value must be > lo
  std::string ClothMaterial::*s = nullptr;
  int ClothMaterial::*i = nullptr;
  double ClothMaterial::*d = nullptr;
  bool grid_only = false;  // meaningless with a pattern (the mesh sets size and nodes)
};

// The schema. Ranges are sanity limits (a cloth that fits a table in front of one camera, a
// grid the solver can step at interactive rates), not physical truths.
const std::vector<Field>& Schema() {
  static const std::vector<Field> kFields = {
      {"name", Field::kString, 0, 0, false, &ClothMaterial::name},
      {"size_x", Field::kDouble, 0.05, 2.0, false, nullptr, nullptr, &ClothMaterial::size_x, true},
      {"size_y", Field::kDouble, 0.05, 2.0, false, nullptr, nullptr, &ClothMaterial::size_y, true},
      {"nodes_x", Field::kInt, 3, 200, false, nullptr, &ClothMaterial::nodes_x, nullptr, true},
      {"nodes_y", Field::kInt, 3, 200, false, nullptr, &ClothMaterial::nodes_y, nullptr, true},
      {"mass", Field::kDouble, 0.0, 10.0, true, nullptr, nullptr, &ClothMaterial::mass},
      {"stretch_stiffness", Field::kDouble, 0.0, 1.0, true, nullptr, nullptr,
       &ClothMaterial::stretch_stiffness},
      {"shear_stiffness", Field::kDouble, 0.0, 1.0, false, nullptr, nullptr,
       &ClothMaterial::shear_stiffness},
      {"bending_stiffness", Field::kDouble, 0.0, 1.0, false, nullptr, nullptr,
       &ClothMaterial::bending_stiffness},
      {"damping", Field::kDouble, 0.0, 0.99, false, nullptr, nullptr, &ClothMaterial::damping},
      {"thickness", Field::kDouble, 0.0, 0.05, true, nullptr, nullptr, &ClothMaterial::thickness},
      {"self_collision_distance", Field::kDouble, 0.0, 0.05, true, nullptr, nullptr,
       &ClothMaterial::self_collision_distance},
      {"friction_static", Field::kDouble, 0.0, 2.0, false, nullptr, nullptr,
       &ClothMaterial::friction_static},
      {"friction_kinetic", Field::kDouble, 0.0, 1.0, false, nullptr, nullptr,
       &ClothMaterial::friction_kinetic},
  };
  return kFields;
}

// Fields outside the schema, written and hashed only when set (so that one-layer grid
// materials keep their YAML text and fingerprint): layers in [1, 4] (a garment is 2: front and
// back; 4 leaves room for a folded towel), and the pattern path.
constexpr int kMaxLayers = 4;

bool InRange(const Field& f, double v) {
  return std::isfinite(v) && (f.lo_open ? v > f.lo : v >= f.lo) && v <= f.hi;
}

std::string RangeText(const Field& f) {
  return std::string(f.lo_open ? "(" : "[") + Num(f.lo) + ", " + Num(f.hi) + "]";
}

}  // namespace

bool ClothMaterial::IsValid(std::string* why) const {
  for (const Field& f : Schema()) {
    if (f.kind == Field::kString) continue;
    const double v = f.kind == Field::kInt ? static_cast<double>(this->*(f.i)) : this->*(f.d);
    if (!InRange(f, v))
      return Fail(
          why, std::string("material: ") + f.key + " = " + Num(v) + " is outside " + RangeText(f));
  }
  if (name.empty()) return Fail(why, "material: name must not be empty");
  if (friction_static < friction_kinetic)
    return Fail(why, "material: friction_static must be >= friction_kinetic");
  if (layers < 1 || layers > kMaxLayers)
    return Fail(why, "material: layers = " + std::to_string(layers) + " is outside [1, " +
                         std::to_string(kMaxLayers) + "]");
  if (!pattern.empty() && !pattern_mesh)
    return Fail(why, "material: pattern '" + pattern + "' is not loaded");
  if (pattern_mesh && pattern.empty())
    return Fail(why, "material: a pattern mesh needs its pattern (file path or name)");
  if (pattern_mesh) {
    const std::string problem = CheckPattern(*pattern_mesh);
    if (!problem.empty()) return Fail(why, "material: pattern '" + pattern + "': " + problem);
  }
  return true;
}

bool ClothMaterial::operator==(const ClothMaterial& o) const {
  if (pattern_mesh.get() != o.pattern_mesh.get() &&
      !(pattern_mesh && o.pattern_mesh && *pattern_mesh == *o.pattern_mesh))
    return false;
  for (const Field& f : Schema()) {
    if (f.grid_only && pattern_mesh) continue;
    if (f.kind == Field::kString && this->*(f.s) != o.*(f.s)) return false;
    if (f.kind == Field::kInt && this->*(f.i) != o.*(f.i)) return false;
    if (f.kind == Field::kDouble && this->*(f.d) != o.*(f.d)) return false;
  }
  return layers == o.layers;
}

uint64_t ClothMaterial::Fingerprint() const {
  uint64_t h = 1469598103934665603ull;  // FNV-1a 64 offset basis
  auto mix = [&h](const void* p, size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (size_t k = 0; k < n; ++k) h = (h ^ b[k]) * 1099511628211ull;  // FNV prime
  };
  for (const Field& f : Schema()) {
    if (f.grid_only && pattern_mesh) continue;
    mix(f.key, std::strlen(f.key));
    if (f.kind == Field::kString) {
      const std::string& s = this->*(f.s);
      mix(s.data(), s.size());
    } else if (f.kind == Field::kInt) {
      const int64_t v = this->*(f.i);
      mix(&v, sizeof(v));
    } else {
      const double v = this->*(f.d);
      mix(&v, sizeof(v));
    }
  }
  if (layers != 1) {
    const int64_t v = layers;
    mix("layers", 6);
    mix(&v, sizeof(v));
  }
  if (pattern_mesh) {
    const uint64_t d = pattern_mesh->Digest();
    mix("pattern", 7);
    mix(&d, sizeof(d));
  }
  return h;
}

std::vector<std::string> CheckMaterialYaml(const std::string& path, ClothMaterial* out) {
  std::ifstream in(path);
  if (!in) return {path + ": cannot open file"};
  std::stringstream text;
  text << in.rdbuf();
  MaterialYamlOptions o;
  o.base_dir = std::filesystem::path(path).parent_path().string();
  return CheckMaterialYamlText(text.str(), path, out, o);
}

std::vector<std::string> CheckMaterialYamlText(const std::string& text, const std::string& path,
                                               ClothMaterial* out,
                                               const MaterialYamlOptions& options) {
  std::vector<std::string> errors;
  auto at = [&path](int line0) { return path + ":" + std::to_string(line0 + 1) + ": "; };
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    return {at(e.mark.line) + "malformed YAML: " + e.msg};
  }
  if (!root.IsMap()) {
    const int line = root.IsDefined() && !root.IsNull() ? root.Mark().line : 0;
    return {at(line) + "expected a mapping of material fields at the top level"};
  }
  ClothMaterial m;
  bool has_pattern = false;
  for (const auto& kv : root) has_pattern |= kv.first.IsScalar() && kv.first.Scalar() == "pattern";
  for (const auto& kv : root) {
    const int line = kv.first.Mark().line;
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string("?");
    const YAML::Node& v = kv.second;
    const int vline = v.Mark().line >= 0 ? v.Mark().line : line;
    if (key == "layers" || key == "pattern") {
      if (!v.IsScalar() || v.Scalar().empty()) {
        errors.push_back(at(vline) + "'" + key + "' must be " +
                         (key == "layers" ? "an integer" : "a file path"));
        continue;
      }
      if (key == "layers") {
        try {
          m.layers = v.as<int>();
        } catch (const std::exception&) {
          errors.push_back(at(vline) + "'layers' must be an integer, got '" + v.Scalar() + "'");
          continue;
        }
        if (m.layers < 1 || m.layers > kMaxLayers)
          errors.push_back(at(vline) + "'layers' = " + v.Scalar() + " is outside [1, " +
                           std::to_string(kMaxLayers) + "]");
        continue;
      }
      std::filesystem::path file(v.Scalar());
      if (file.is_relative() && !options.base_dir.empty())
        file = std::filesystem::path(options.base_dir) / file;
      m.pattern = file.lexically_normal().string();
      if (!options.load_pattern) continue;
      try {
        m.pattern_mesh = std::make_shared<const GarmentPattern>(LoadGarmentPattern(m.pattern));
      } catch (const Error& e) {
        errors.push_back(at(vline) + e.what());
      }
      continue;
    }
    const Field* field = nullptr;
    for (const Field& f : Schema())
      if (key == f.key) field = &f;
    if (!field) {
      errors.push_back(at(line) + "unknown key '" + key + "'");
      continue;
    }
    if (field->grid_only && has_pattern) {
      errors.push_back(at(line) + "'" + key +
                       "' has no meaning with a pattern (the mesh sets size and nodes)");
      continue;
    }
    if (!v.IsScalar()) {
      errors.push_back(at(vline) + "'" + key + "' must be a scalar");
      continue;
    }
    try {
      if (field->kind == Field::kString) {
        if (v.Scalar().empty()) throw std::runtime_error("empty");
        m.*(field->s) = v.Scalar();
        continue;
      }
      double d = 0;
      if (field->kind == Field::kInt) {
        const int n = v.as<int>();
        m.*(field->i) = n;
        d = n;
      } else {
        d = v.as<double>();
        m.*(field->d) = d;
      }
      if (!InRange(*field, d))
        errors.push_back(at(vline) + "'" + key + "' = " + v.Scalar() + " is outside " +
                         RangeText(*field));
    } catch (const std::exception&) {
      const char* kind = field->kind == Field::kInt      ? "an integer"
                         : field->kind == Field::kDouble ? "a number"
                                                         : "a non-empty string";
      errors.push_back(at(vline) + "'" + key + "' must be " + kind + ", got '" + v.Scalar() + "'");
    }
  }
  // without loading, a pattern's mesh comes later (from a snapshot): validate the rest
  if (errors.empty() && (options.load_pattern || m.pattern.empty())) {
    std::string why;
    if (!m.IsValid(&why)) errors.push_back(path + ": " + why);
  }
  if (out) *out = m;
  return errors;
}

ClothMaterial LoadMaterialYaml(const std::string& path) {
  ClothMaterial m;
  const std::vector<std::string> errors = CheckMaterialYaml(path, &m);
  if (!errors.empty()) throw Error(errors.front());
  return m;
}

std::string MaterialToYaml(const ClothMaterial& m) {
  std::ostringstream os;
  for (const Field& f : Schema()) {
    if (f.grid_only && m.pattern_mesh) continue;
    os << f.key << ": ";
    if (f.kind == Field::kString)
      os << m.*(f.s);
    else if (f.kind == Field::kInt)
      os << m.*(f.i);
    else
      os << Num(m.*(f.d));
    os << "\n";
  }
  if (m.layers != 1) os << "layers: " << m.layers << "\n";
  if (m.pattern_mesh) os << "pattern: " << YAML::Node(m.pattern) << "\n";
  return os.str();
}

}  // namespace cb::sim
