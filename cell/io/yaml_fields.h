#pragma once
// Small helpers of the cell-side YAML readers: every error names the file and line
// ("cells/x.yaml:12: field 'motion_port': expected a port number").

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <set>
#include <string>

#include "cell/error.h"

namespace cb::io::yaml_fields {

/// "path:line" of a node.
inline std::string Where(const std::string& path, const YAML::Node& n) {
  return path + ":" + std::to_string(n.Mark().line + 1);
}

/// Throws for a key of `map` not in `known`, listing the known ones.
inline void OnlyKnown(const std::string& path, const YAML::Node& map,
                      const std::set<std::string>& known) {
  for (const auto& kv : map) {
    const std::string key = kv.first.as<std::string>();
    if (known.count(key)) continue;
    std::string list;
    for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
    throw Error(Where(path, kv.first) + ": unknown field '" + key + "' (expected one of: " + list +
                ")");
  }
}

/// The node as a T, or an error naming the field and what was expected.
template <class T>
T As(const std::string& path, const YAML::Node& n, const std::string& field,
     const char* expected) {
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    throw Error(Where(path, n) + ": field '" + field + "': expected " + expected);
  }
}

/// A file name relative to the YAML file's folder, unless absolute.
inline std::string Resolve(const std::string& path, const std::string& file) {
  const std::filesystem::path p(file);
  return p.is_absolute() ? file
                         : (std::filesystem::path(path).parent_path() / p).lexically_normal().string();
}

}  // namespace cb::io::yaml_fields
