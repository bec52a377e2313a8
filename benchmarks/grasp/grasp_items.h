#pragma once
// The grasping benchmark's garments (thesis 4.6.1: five categories, three items each) as listed
// by scenes/materials/grasp/index.yaml, and the thesis's results for them (Tables 4.1, 4.2),
// which the report prints beside ours.

#include <string>
#include <vector>

namespace cb::bench {

/// One garment of the suite.
struct GraspItem {
  std::string name;      ///< "tshirt-1", ...
  std::string category;  ///< "tshirt", "shirt", "sweater", "jeans", "jacket"
  int index = 0;         ///< 0-based position in the index (category order, then item order)
  std::string material;  ///< path of the ClothMaterial YAML
};

/// The committed index, scenes/materials/grasp/index.yaml of the source tree.
std::string DefaultGraspIndexPath();

/// Reads an index ("categories: {category: [item, ...]}"; item files <item>.yaml beside it).
/// Throws cb::Error naming the file and the problem (malformed YAML, no categories, an item
/// listed twice, a missing material file).
std::vector<GraspItem> LoadGraspItems(const std::string& index_path);

/// "all" -> every item; otherwise a comma-separated list of item or category names (a
/// category selects its three items), in index order. Throws cb::Error for an unknown name.
std::vector<GraspItem> SelectGraspItems(const std::vector<GraspItem>& all,
                                        const std::string& selection);

/// Display name of a category in the thesis's tables ("t-shirts", "shirts", ...).
std::string CategoryDisplayName(const std::string& category);

/// The thesis's figures for one category (Tables 4.1 and 4.2, thesis 4.6.1).
struct ThesisGraspFigures {
  std::string category;                  ///< our category key
  double success_percent = 0;            ///< Table 4.1 "categories" row
  std::vector<double> item_success;      ///< Table 4.1 "items" row, three values [%]
  double mean_trials = 0;                ///< Table 4.2 "categories" row
  std::vector<double> item_mean_trials;  ///< Table 4.2 "items" row
};

/// Thesis Tables 4.1 and 4.2 in category order (t-shirts, shirts, sweaters, jeans, jackets).
const std::vector<ThesisGraspFigures>& ThesisGraspTables();
/// Thesis averages: 84.7 % first-attempt success, 1.17 trials per success.
constexpr double kThesisAverageSuccess = 84.7;
constexpr double kThesisAverageTrials = 1.17;
/// Thesis 4.6.1: of 150 successful grasps, 129 took 1 trial, 17 took 2, 3 took 3, 1 took 4.
inline const std::vector<int>& ThesisAttemptHistogram() {
  static const std::vector<int> h = {129, 17, 3, 1};
  return h;
}

}  // namespace cb::bench
