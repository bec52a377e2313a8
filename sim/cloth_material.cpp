#include "sim/cloth_material.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <cstring>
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
};

// The schema. Ranges are sanity limits (a cloth that fits a table in front of one camera, a
// grid the solver can step at interactive rates), not physical truths.
const std::vector<Field>& Schema() {
  static const std::vector<Field> kFields = {
      {"name", Field::kString, 0, 0, false, &ClothMaterial::name},
      {"size_x", Field::kDouble, 0.05, 2.0, false, nullptr, nullptr, &ClothMaterial::size_x},
      {"size_y", Field::kDouble, 0.05, 2.0, false, nullptr, nullptr, &ClothMaterial::size_y},
      {"nodes_x", Field::kInt, 3, 200, false, nullptr, &ClothMaterial::nodes_x},
      {"nodes_y", Field::kInt, 3, 200, false, nullptr, &ClothMaterial::nodes_y},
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
  return true;
}

uint64_t ClothMaterial::Fingerprint() const {
  uint64_t h = 1469598103934665603ull;  // FNV-1a 64 offset basis
  auto mix = [&h](const void* p, size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (size_t k = 0; k < n; ++k) h = (h ^ b[k]) * 1099511628211ull;  // FNV prime
  };
  for (const Field& f : Schema()) {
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
  return h;
}

std::vector<std::string> CheckMaterialYaml(const std::string& path, ClothMaterial* out) {
  std::ifstream in(path);
  if (!in) return {path + ": cannot open file"};
  std::stringstream text;
  text << in.rdbuf();
  return CheckMaterialYamlText(text.str(), path, out);
}

std::vector<std::string> CheckMaterialYamlText(const std::string& text, const std::string& path,
                                               ClothMaterial* out) {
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
  for (const auto& kv : root) {
    const int line = kv.first.Mark().line;
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string("?");
    const Field* field = nullptr;
    for (const Field& f : Schema())
      if (key == f.key) field = &f;
    if (!field) {
      errors.push_back(at(line) + "unknown key '" + key + "'");
      continue;
    }
    const YAML::Node& v = kv.second;
    const int vline = v.Mark().line >= 0 ? v.Mark().line : line;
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
  if (errors.empty()) {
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
    os << f.key << ": ";
    if (f.kind == Field::kString)
      os << m.*(f.s);
    else if (f.kind == Field::kInt)
      os << m.*(f.i);
    else
      os << Num(m.*(f.d));
    os << "\n";
  }
  return os.str();
}

}  // namespace cb::sim
