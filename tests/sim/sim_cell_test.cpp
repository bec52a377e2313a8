#include "sim/sim_cell.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cb::sim {
namespace {

// The default overhead camera 1 m above a flat cloth resting at z = thickness / 2.
TEST(SimCellTest, SensorSeesTheFlatClothAtItsHeight) {
  SimCell cell(ClothMaterial{});
  cell.world().Step(24);
  const Frame f = cell.Sensor().Capture();
  ASSERT_EQ(f.depth.cols, 640);
  const double cloth_z = ClothMaterial{}.thickness / 2;
  // image centre: cloth
  EXPECT_NEAR(f.depth.at<float>(240, 320), 1.0 - cloth_z, 0.001);
  EXPECT_EQ(f.mask.at<uint8_t>(240, 320), 255);
  // image corner: table (the table, 1.6 x 1.2 m, fills the 1.15 x 0.87 m view)
  EXPECT_NEAR(f.depth.at<float>(5, 5), 1.0, 0.001);
  EXPECT_EQ(f.mask.at<uint8_t>(5, 5), 0);
  // the cloth (0.5 m wide) spans 0.5 / 1.15 of the image width
  int cloth_pixels = 0;
  for (int u = 0; u < 640; ++u) cloth_pixels += f.mask.at<uint8_t>(240, u) == 255;
  EXPECT_NEAR(cloth_pixels, 640 * 0.5 / (2 * std::tan(M_PI / 6)), 6);
}

TEST(SimCellTest, ExecutesThroughTheCellInterface) {
  SimCell cell(ClothMaterial{});
  Cell& c = cell;
  PullAction bad;
  bad.speed = -1;
  EXPECT_EQ(c.Execute(bad).status, OutcomeStatus::kRefused);
  PullAction pull;
  pull.grasp_point = Eigen::Vector3d(0.25, 0, 0);
  pull.displacement = Eigen::Vector2d(0.05, 0);
  const Outcome out = c.Execute(pull);
  EXPECT_TRUE(out.ok()) << out.reason;
  EXPECT_EQ(c.Name(), "sim");
}

}  // namespace
}  // namespace cb::sim
