// The grasping benchmark's garments (scenes/materials/grasp/) and the thesis tables.

#include "benchmarks/grasp/grasp_items.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>

#include "cell/error.h"
#include "sim/cloth_material.h"

namespace cb::bench {
namespace {

TEST(GraspItems, CommittedIndexHasFiveCategoriesOfThree) {
  const auto items = LoadGraspItems(DefaultGraspIndexPath());
  ASSERT_EQ(items.size(), 15u);
  const std::vector<std::string> cats = {"tshirt", "shirt", "sweater", "jeans", "jacket"};
  for (size_t i = 0; i < items.size(); ++i) {
    EXPECT_EQ(items[i].category, cats[i / 3]);
    EXPECT_EQ(items[i].index, static_cast<int>(i));
    EXPECT_EQ(items[i].name, cats[i / 3] + "-" + std::to_string(i % 3 + 1));
  }
}

// Every material loads, fits the default camera's view flat (|x| < 0.58, |y| < 0.43 m), keeps
// ~1 cm node spacing, and its mass is the areal density stated in its comment times its area.
TEST(GraspItems, MaterialsAreValidAndMatchTheirStatedDensity) {
  for (const auto& item : LoadGraspItems(DefaultGraspIndexPath())) {
    const sim::ClothMaterial m = sim::LoadMaterialYaml(item.material);
    std::string why;
    EXPECT_TRUE(m.IsValid(&why)) << item.name << ": " << why;
    EXPECT_EQ(m.name, item.name);
    EXPECT_LT(m.size_x / 2, 0.58) << item.name;
    EXPECT_LT(m.size_y / 2, 0.43) << item.name;
    EXPECT_NEAR(m.SpacingX(), 0.01, 0.001) << item.name;
    EXPECT_NEAR(m.SpacingY(), 0.01, 0.001) << item.name;
    std::ifstream in(item.material);
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    std::smatch match;
    ASSERT_TRUE(std::regex_search(text, match, std::regex("Mass: ([0-9]+) g/m\\^2"))) << item.name;
    const double gsm = std::stod(match[1]);
    EXPECT_NEAR(m.mass, gsm / 1000 * m.size_x * m.size_y, 1e-4) << item.name;
    EXPECT_GE(gsm, 80);   // lightest shirting
    EXPECT_LE(gsm, 500);  // heaviest denim
  }
}

// The thesis's stiffness order (4.6.1: jeans and shirts stiffer than t-shirts and sweaters)
// holds in the presets' bending stiffness, category by category.
TEST(GraspItems, StiffCategoriesBendStiffer) {
  auto mean_bending = [](const std::string& cat) {
    double s = 0;
    int n = 0;
    for (const auto& item : LoadGraspItems(DefaultGraspIndexPath()))
      if (item.category == cat) {
        s += sim::LoadMaterialYaml(item.material).bending_stiffness;
        ++n;
      }
    return s / n;
  };
  EXPECT_GT(mean_bending("jeans"), mean_bending("shirt"));
  EXPECT_GT(mean_bending("shirt"), mean_bending("tshirt"));
  EXPECT_GT(mean_bending("shirt"), mean_bending("sweater"));
}

TEST(GraspItems, Selection) {
  const auto all = LoadGraspItems(DefaultGraspIndexPath());
  EXPECT_EQ(SelectGraspItems(all, "all").size(), 15u);
  const auto some = SelectGraspItems(all, "jeans-2,tshirt");
  ASSERT_EQ(some.size(), 4u);  // index order: tshirt-1..3, jeans-2
  EXPECT_EQ(some[0].name, "tshirt-1");
  EXPECT_EQ(some[3].name, "jeans-2");
  EXPECT_THROW(SelectGraspItems(all, "socks"), Error);
}

TEST(GraspItems, BadIndexNamesTheFile) {
  const auto dir = std::filesystem::temp_directory_path() / "cb_grasp_items_test";
  std::filesystem::create_directories(dir);
  const auto p = (dir / "index.yaml").string();
  std::ofstream(p) << "categories:\n  tshirt: [missing-item]\n";
  try {
    LoadGraspItems(p);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(p + ": item 'missing-item': no material file"),
              std::string::npos)
        << e.what();
  }
  std::ofstream(p) << "items: []\n";
  EXPECT_THROW(LoadGraspItems(p), Error);
}

// Thesis Table 4.1: the category rates are the means of their items; the average of the
// categories is 84.7 %. Table 4.2's average of the categories is 1.17.
TEST(GraspItems, ThesisTablesAreConsistent) {
  double sum_rate = 0, sum_trials = 0;
  for (const auto& t : ThesisGraspTables()) {
    double s = 0;
    for (double v : t.item_success) s += v;
    EXPECT_NEAR(s / 3, t.success_percent, 0.05) << t.category;
    sum_rate += t.success_percent;
    sum_trials += t.mean_trials;
  }
  EXPECT_NEAR(sum_rate / 5, kThesisAverageSuccess, 0.05);
  EXPECT_NEAR(sum_trials / 5, kThesisAverageTrials, 0.005);
  int n = 0, attempts = 0;
  for (size_t k = 0; k < ThesisAttemptHistogram().size(); ++k) {
    n += ThesisAttemptHistogram()[k];
    attempts += ThesisAttemptHistogram()[k] * static_cast<int>(k + 1);
  }
  EXPECT_EQ(n, 150);
  EXPECT_NEAR(static_cast<double>(attempts) / n, kThesisAverageTrials, 0.005);
}

}  // namespace
}  // namespace cb::bench
