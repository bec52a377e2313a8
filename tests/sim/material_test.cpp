#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cell/error.h"
#include "sim/cloth_material.h"

namespace cb::sim {
namespace {

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(path) << text;
  return path;
}

TEST(MaterialTest, PresetLoadsAndEqualsDefaults) {
  const ClothMaterial m =
      LoadMaterialYaml(std::string(CB_SOURCE_DIR) + "/scenes/materials/cotton.yaml");
  EXPECT_EQ(m, ClothMaterial{});
  EXPECT_EQ(m.nodes_x, 54);
  EXPECT_EQ(m.nodes_y, 45);
}

TEST(MaterialTest, YamlRoundTrip) {
  ClothMaterial m;
  m.name = "silk";
  m.mass = 0.0123456789;
  m.bending_stiffness = 0.3;
  ClothMaterial back;
  EXPECT_TRUE(CheckMaterialYamlText(MaterialToYaml(m), "mem", &back).empty());
  EXPECT_EQ(back, m);
  EXPECT_EQ(back.Fingerprint(), m.Fingerprint());
  back.mass += 1e-9;
  EXPECT_NE(back.Fingerprint(), m.Fingerprint());
}

TEST(MaterialTest, ErrorsNameFileAndLine) {
  const std::string path = Write("cb_bad_material.yaml",
                                 "name: x\n"            // line 1
                                 "nodes_x: many\n"      // line 2: wrong type
                                 "colour: red\n"        // line 3: unknown key
                                 "mass: -1\n"           // line 4: out of range
                                 "damping: [1, 2]\n");  // line 5: not a scalar
  const std::vector<std::string> e = CheckMaterialYaml(path);
  ASSERT_EQ(e.size(), 4u);
  EXPECT_EQ(e[0], path + ":2: 'nodes_x' must be an integer, got 'many'");
  EXPECT_EQ(e[1], path + ":3: unknown key 'colour'");
  EXPECT_EQ(e[2], path + ":4: 'mass' = -1 is outside (0, 10]");
  EXPECT_EQ(e[3], path + ":5: 'damping' must be a scalar");
  try {
    LoadMaterialYaml(path);
    FAIL() << "expected cb::Error";
  } catch (const Error& err) {
    EXPECT_EQ(std::string(err.what()), e[0]);
  }
}

TEST(MaterialTest, MalformedYamlAndMissingFile) {
  const std::string path = Write("cb_malformed.yaml", "name: x\nsize_x: [0.5\n");
  const std::vector<std::string> e = CheckMaterialYaml(path);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NE(e[0].find(path + ":"), std::string::npos);
  EXPECT_NE(e[0].find("malformed YAML"), std::string::npos);
  EXPECT_EQ(CheckMaterialYaml("/nonexistent/m.yaml")[0], "/nonexistent/m.yaml: cannot open file");
}

TEST(MaterialTest, CrossFieldValidation) {
  ClothMaterial m;
  m.friction_static = 0.1;
  m.friction_kinetic = 0.5;
  std::string why;
  EXPECT_FALSE(m.IsValid(&why));
  EXPECT_EQ(why, "material: friction_static must be >= friction_kinetic");
}

}  // namespace
}  // namespace cb::sim
