#include "benchmarks/grasp/grasp_items.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <set>
#include <sstream>

#include "cell/data_dir.h"
#include "cell/error.h"

namespace cb::bench {
namespace fs = std::filesystem;

std::string DefaultGraspIndexPath() {
  return DataPath("scenes/materials/grasp/index.yaml");
}

std::vector<GraspItem> LoadGraspItems(const std::string& index_path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(index_path);
  } catch (const YAML::Exception& e) {
    throw Error(index_path + ": " + e.what());
  }
  const YAML::Node cats = root["categories"];
  if (!cats || !cats.IsMap() || cats.size() == 0)
    throw Error(index_path + ": field 'categories': expected a map category -> [items]");
  const fs::path dir = fs::path(index_path).parent_path();
  std::vector<GraspItem> items;
  std::set<std::string> seen;
  for (const auto& kv : cats) {
    const std::string category = kv.first.as<std::string>();
    if (!kv.second.IsSequence() || kv.second.size() == 0)
      throw Error(index_path + ": category '" + category + "': expected a list of item names");
    for (const auto& it : kv.second) {
      GraspItem item;
      item.name = it.as<std::string>();
      item.category = category;
      item.index = static_cast<int>(items.size());
      item.material = (dir / (item.name + ".yaml")).string();
      if (!seen.insert(item.name).second)
        throw Error(index_path + ": item '" + item.name + "' is listed twice");
      if (!fs::exists(item.material))
        throw Error(index_path + ": item '" + item.name + "': no material file " + item.material);
      items.push_back(item);
    }
  }
  return items;
}

std::vector<GraspItem> SelectGraspItems(const std::vector<GraspItem>& all,
                                        const std::string& selection) {
  if (selection == "all" || selection.empty()) return all;
  std::set<std::string> wanted;
  std::stringstream ss(selection);
  std::string name;
  while (std::getline(ss, name, ',')) {
    if (name.empty()) continue;
    bool known = false;
    for (const auto& i : all) known = known || i.name == name || i.category == name;
    if (!known) {
      std::string names;
      for (const auto& i : all) names += (names.empty() ? "" : ", ") + i.name;
      throw Error("--items: unknown item or category '" + name + "' (items: " + names + ")");
    }
    wanted.insert(name);
  }
  std::vector<GraspItem> out;
  for (const auto& i : all)
    if (wanted.count(i.name) || wanted.count(i.category)) out.push_back(i);
  return out;
}

std::string CategoryDisplayName(const std::string& category) {
  if (category == "tshirt") return "t-shirts";
  if (category == "shirt") return "shirts";
  if (category == "sweater") return "sweaters";
  if (category == "jeans") return "jeans";
  if (category == "jacket") return "jackets";
  return category;
}

const std::vector<ThesisGraspFigures>& ThesisGraspTables() {
  // Thesis 4.6.1, Table 4.1 (first-attempt success, 20 trials per item) and Table 4.2 (trials
  // per successful grasp, 10 experiments per item).
  static const std::vector<ThesisGraspFigures> t = {
      {"tshirt", 90.0, {95, 85, 90}, 1.1, {1.0, 1.2, 1.1}},
      {"shirt", 78.3, {70, 80, 85}, 1.23, {1.2, 1.2, 1.3}},
      {"sweater", 93.3, {95, 95, 90}, 1.1, {1.1, 1.1, 1.1}},
      {"jeans", 76.7, {70, 75, 85}, 1.27, {1.4, 1.3, 1.1}},
      {"jacket", 85.0, {80, 95, 80}, 1.17, {1.1, 1.1, 1.3}},
  };
  return t;
}

}  // namespace cb::bench
