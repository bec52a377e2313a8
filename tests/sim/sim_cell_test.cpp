#include "sim/sim_cell.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "cell/error.h"
#include "cell/io/cell_yaml.h"
#include "cell_factory/make_cell.h"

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

// A cloth moved 0.4 m sideways: the fixed camera still looks at the table centre (the cloth
// reaches the image border), the following camera stands over the cloth's centre at the same
// height and sees it whole, at the same depth.
TEST(SimCellTest, AFollowingCameraFramesTheClothWhereverItLies) {
  for (const CameraFraming framing : {CameraFraming::kFixed, CameraFraming::kFollowCloth}) {
    SimCellOptions o;
    o.framing = framing;
    SimCell cell(ClothMaterial{}, o);
    ClothState s = cell.world().State();
    for (auto& p : s.positions) p += Eigen::Vector3f(0.4f, -0.1f, 0.0f);
    cell.world().SetState(s);
    const Frame f = cell.Sensor().Capture();
    const Eigen::Vector3d eye = f.camera.world_T_camera.translation();
    EXPECT_DOUBLE_EQ(eye.z(), 1.0);
    int border = 0;
    for (int u = 0; u < f.mask.cols; ++u)
      border += (f.mask.at<uint8_t>(0, u) != 0) + (f.mask.at<uint8_t>(f.mask.rows - 1, u) != 0);
    for (int v = 0; v < f.mask.rows; ++v)
      border += (f.mask.at<uint8_t>(v, 0) != 0) + (f.mask.at<uint8_t>(v, f.mask.cols - 1) != 0);
    if (framing == CameraFraming::kFixed) {
      EXPECT_DOUBLE_EQ(eye.x(), 0.0);
      EXPECT_GT(border, 100);
    } else {
      EXPECT_NEAR(eye.x(), 0.4, 1e-6);
      EXPECT_NEAR(eye.y(), -0.1, 1e-6);
      EXPECT_EQ(border, 0);
      EXPECT_NEAR(f.depth.at<float>(240, 320), 1.0 - ClothMaterial{}.thickness / 2, 0.001);
      EXPECT_EQ(f.mask.at<uint8_t>(240, 320), 255);
      // the sensor reports the camera of the last capture
      EXPECT_NEAR(cell.Sensor().Camera().world_T_camera.translation().x(), 0.4, 1e-6);
    }
  }
}

// docs/sensors.md: the cell YAML's sensor reaches the cell; ideal is the renderer unchanged.
CellSpec FlatCottonSpec(SensorKind sensor, std::uint64_t seed) {
  CellSpec spec;
  spec.state.material = std::string(CB_SOURCE_DIR) + "/scenes/materials/cotton.yaml";
  spec.sensor = sensor;
  spec.sensor_seed = seed;
  return spec;
}

bool SameDepth(const Frame& a, const Frame& b) {
  return a.depth.size() == b.depth.size() &&
         std::memcmp(a.depth.data, b.depth.data, a.depth.total() * 4) == 0;
}

TEST(SimCellTest, MakeCellBuildsTheChosenSensor) {
  const Frame ideal = MakeCell(FlatCottonSpec(SensorKind::kIdeal, 0)).cell->Sensor().Capture();
  SimCell direct(LoadMaterialYaml(std::string(CB_SOURCE_DIR) + "/scenes/materials/cotton.yaml"));
  EXPECT_TRUE(SameDepth(ideal, direct.Sensor().Capture()));  // bit for bit the renderer
  EXPECT_TRUE(ideal.noise.None());
  // without the simulator's mask, as a real cell: the same depth, no mask
  CellSpec unmasked = FlatCottonSpec(SensorKind::kIdeal, 0);
  unmasked.simulator_mask = false;
  const Frame bare = MakeCell(unmasked).cell->Sensor().Capture();
  EXPECT_TRUE(SameDepth(ideal, bare));
  EXPECT_TRUE(bare.mask.empty());
  EXPECT_FALSE(ideal.mask.empty());

  MadeCell x1 = MakeCell(FlatCottonSpec(SensorKind::kXtion, 3));
  const Frame a = x1.cell->Sensor().Capture(), b = x1.cell->Sensor().Capture();
  EXPECT_FALSE(a.noise.None());
  EXPECT_DOUBLE_EQ(a.camera.fx, 570.3);
  EXPECT_FALSE(SameDepth(a, b));  // capture 1 has its own stream
  const Frame again = MakeCell(FlatCottonSpec(SensorKind::kXtion, 3)).cell->Sensor().Capture();
  EXPECT_TRUE(SameDepth(a, again));
  const Frame other = MakeCell(FlatCottonSpec(SensorKind::kXtion, 4)).cell->Sensor().Capture();
  EXPECT_FALSE(SameDepth(a, other));
  // the flat cloth 1 m below: the centre reads within a few sigma (1.6 mm) plus a step (3 mm)
  float centre = a.depth.at<float>(240, 320);
  EXPECT_NEAR(centre, 1.0, 0.012);
}

TEST(SimCellTest, StereoHeadSensorSeesTheFlatClothInTheLeftCamera) {
  // the default head (640 x 424) 1 m over the table centre: frames carry the left camera, the
  // triangulated depth of the cloth about 1 m less its thickness, the simulator's mask
  CellSpec spec = FlatCottonSpec(SensorKind::kStereoHead, 0);
  MadeCell made = MakeCell(spec);
  const Frame f = made.cell->Sensor().Capture();
  std::string why;
  ASSERT_TRUE(f.IsValid(&why)) << why;
  EXPECT_TRUE(f.fault.empty()) << f.fault;
  EXPECT_EQ(f.camera.width, 640);
  EXPECT_EQ(f.camera.height, 424);
  EXPECT_NEAR(f.camera.world_T_camera.translation().x(), -0.1, 1e-9);  // half the baseline
  ASSERT_FALSE(f.rgb.empty());
  ASSERT_GT(cv::countNonZero(f.mask), 10000);
  // on the cloth, the depth agrees with the left camera's ground truth to a few mm
  const auto* head = dynamic_cast<const StereoHeadSensor*>(&made.cell->Sensor());
  ASSERT_NE(head, nullptr);
  const cv::Mat& truth = head->last_pair().left.depth;
  int n = 0, close = 0;
  for (int v = 0; v < f.depth.rows; ++v)
    for (int u = 0; u < f.depth.cols; ++u) {
      if (!f.mask.at<uint8_t>(v, u) || std::isnan(f.depth.at<float>(v, u))) continue;
      ++n;
      if (std::abs(f.depth.at<float>(v, u) - truth.at<float>(v, u)) < 3e-3) ++close;
    }
  EXPECT_GT(n, 0.7 * cv::countNonZero(f.mask));
  EXPECT_GT(close, 0.95 * n);
  // the committed example cell YAML: its options reach the head
  CellSpec y;
  io::ReadCellYaml(std::string(CB_SOURCE_DIR) + "/scenes/cells/stereo_head.yaml", &y);
  y.state.material = spec.state.material;
  MadeCell ym = MakeCell(y);
  const Frame yf = ym.cell->Sensor().Capture();
  EXPECT_TRUE(yf.fault.empty()) << yf.fault;
  EXPECT_EQ(yf.camera.width, 480);
  EXPECT_EQ(yf.camera.height, 318);
  EXPECT_NEAR(yf.camera.fx, 6000.0 * 480 / 4928, 1e-9);
  // the lenses' distortion reaches the head; its frames are on the undistorted grid
  const auto* yhead = dynamic_cast<const StereoHeadSensor*>(&ym.cell->Sensor());
  ASSERT_NE(yhead, nullptr);
  EXPECT_EQ(yhead->geometry().k1, -0.05);
  EXPECT_EQ(yhead->geometry().k2, 0.01);
  EXPECT_EQ(yf.camera.dist[0], 0.0);
  EXPECT_GT(cv::countNonZero(yf.depth == yf.depth), 0.6 * yf.depth.total());
  // a head that is not valid is refused with the reason
  SimCellOptions o;
  o.sensor = SensorKind::kStereoHead;
  o.stereo.geometry.baseline = 0;
  try {
    SimCell cell(ClothMaterial{}, o);
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "sim cell: stereo head: baseline must be positive and finite");
  }
}

}  // namespace
}  // namespace cb::sim
