// The grasp volume between the fingers and the robot meshes, on synthetic inputs (no physics).
#include <gtest/gtest.h>

#include <cmath>

#include "sim/robot/gripper.h"
#include "sim/robot/robot_mesh.h"

namespace cb::sim {
namespace {

// tool0 pointing down (z -> world -z), fingers closing along world x
Eigen::Isometry3d Down(double x, double y, double z) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}

//   side view (x right, z up), tool0 at height 0.01, fingers 5 cm long, 5 cm apart:
//        |  A  |        A (0, 0, 0.03): between the fingers          -> held
//        |     |  B     B (0.03, 0, 0.03): outside the opening       -> not held
//        |_____|        C (0, 0, 0.005): below the fingertips        -> not held
//          C            D (0, 0, 0.07): above the finger roots       -> not held
TEST(GripperVolumeTest, HoldsOnlyTheNodesBetweenTheFingers) {
  robot::GripperGeometry g;  // 5 cm opening, 5 cm long, 2 cm wide fingers
  GripperSimOptions o;
  o.width_margin = 0.005;
  const std::vector<Eigen::Vector3f> nodes = {
      {0.0f, 0.0f, 0.03f},      // 0: A
      {0.03f, 0.0f, 0.03f},     // 1: B
      {0.0f, 0.0f, 0.005f},     // 2: C
      {0.0f, 0.0f, 0.07f},      // 3: D
      {0.024f, 0.0f, 0.011f},   // 4: at the x rim, just above the tips
      {0.0f, 0.0149f, 0.03f},   // 5: |y| inside finger_width / 2 + margin (0.015)
      {0.0f, -0.0151f, 0.03f},  // 6: just outside the margin
      {0.0f, 0.0f, 0.0599f},    // 7: just inside the finger roots (0.01 + 0.05)
  };
  const std::vector<int> held = NodesBetweenFingers(nodes, Down(0, 0, 0.01), 0.05, g, o);
  EXPECT_EQ(held, (std::vector<int>{0, 4, 5, 7}));
  // a narrower opening leaves the rim node out
  EXPECT_EQ(NodesBetweenFingers(nodes, Down(0, 0, 0.01), 0.04, g, o), (std::vector<int>{0, 5, 7}));
  // without the margin the band is the finger width (|y| <= 0.01)
  o.width_margin = 0;
  EXPECT_EQ(NodesBetweenFingers(nodes, Down(0, 0, 0.01), 0.05, g, o), (std::vector<int>{0, 4, 7}));
}

// A 1 cm grid lying flat: tips 1 cm above it hold nothing; tips on the table hold the nodes
// under the fingers (edge grasping), |x| <= 2.5 cm and |y| <= 1.5 cm: 5 x 3 nodes.
TEST(GripperVolumeTest, FlatGridUnderTheTips) {
  std::vector<Eigen::Vector3f> grid;
  for (int j = -5; j <= 5; ++j)
    for (int i = -5; i <= 5; ++i) grid.emplace_back(0.01f * i, 0.01f * j, 0.0015f);
  robot::GripperGeometry g;
  EXPECT_TRUE(NodesBetweenFingers(grid, Down(0, 0, 0.01), 0.05, g).empty());
  EXPECT_EQ(NodesBetweenFingers(grid, Down(0, 0, 0.0), 0.05, g).size(), 5u * 3u);
}

TEST(GripperVolumeTest, FingertipCornersOfAGripperPointingDown) {
  robot::GripperGeometry g;
  const auto c = FingertipCorners(Down(0.1, 0.2, 0.0), 0.05, g);
  ASSERT_EQ(c.size(), 4u);
  for (const Eigen::Vector3d& p : c) {
    EXPECT_NEAR(std::abs(p.x() - 0.1), 0.025 + g.finger_thickness, 1e-12);
    EXPECT_NEAR(std::abs(p.y() - 0.2), 0.5 * g.finger_width, 1e-12);
    EXPECT_NEAR(p.z(), 0.0, 1e-12);
  }
}

TEST(GripperVolumeTest, OptionsValidation) {
  GripperSimOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.min_touch_nodes = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "gripper options: min_touch_nodes must be >= 1");
  o = {};
  o.width_margin = -1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "gripper options: width_margin must be >= 0");
}

robot::VisualShape Shape(robot::VisualShape::Type type, const Eigen::Vector3d& size) {
  robot::VisualShape s;
  s.type = type;
  s.size = size;
  s.pose = Eigen::Translation3d(0.1, -0.2, 0.3) *
           Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized());
  return s;
}

// Every vertex lies on the shape's surface and every triangle faces outwards.
void ExpectClosedOutward(const robot::VisualShape& s, const TriangleMesh& m) {
  const Eigen::Isometry3d inv = s.pose.inverse();
  const Eigen::Vector3d centre = s.pose.translation();
  ASSERT_FALSE(m.triangles.empty());
  EXPECT_EQ(m.label, MeshLabel::kRobot);
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d a = m.vertices[t[0]].cast<double>(), b = m.vertices[t[1]].cast<double>(),
                          c = m.vertices[t[2]].cast<double>();
    const Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() < 1e-12) continue;  // the degenerate pole triangles of a UV sphere
    EXPECT_GT(n.dot((a + b + c) / 3 - centre), 0);
  }
  for (const Eigen::Vector3f& v : m.vertices) {
    const Eigen::Vector3d p = inv * v.cast<double>();
    switch (s.type) {
      case robot::VisualShape::Type::kBox:
        EXPECT_NEAR((p.cwiseAbs() - 0.5 * s.size).maxCoeff(), 0.0, 1e-6);
        break;
      case robot::VisualShape::Type::kCylinder: {
        const double radial = p.head<2>().norm() - s.size.x();
        const double axial = std::abs(p.z()) - 0.5 * s.size.z();
        EXPECT_TRUE((std::abs(radial) < 1e-6 && axial < 1e-6) ||
                    (std::abs(axial) < 1e-6 && radial < 1e-6));
        break;
      }
      case robot::VisualShape::Type::kSphere:
        EXPECT_NEAR(p.norm(), s.size.x(), 1e-6);
        break;
    }
  }
}

TEST(RobotMeshTest, ShapesAreClosedAndPosed) {
  using T = robot::VisualShape::Type;
  const robot::VisualShape box = Shape(T::kBox, {0.3, 0.1, 0.05});
  const robot::VisualShape cyl = Shape(T::kCylinder, {0.07, 0.07, 0.4});
  const robot::VisualShape sph = Shape(T::kSphere, {0.05, 0.05, 0.05});
  const TriangleMesh mb = ShapeMesh(box), mc = ShapeMesh(cyl, 16), ms = ShapeMesh(sph, 16);
  EXPECT_EQ(mb.triangles.size(), 12u);
  EXPECT_EQ(mc.triangles.size(), 4u * 16u);  // 2 per side, 1 per side on each cap
  ExpectClosedOutward(box, mb);
  ExpectClosedOutward(cyl, mc);
  ExpectClosedOutward(sph, ms);
}

TEST(RobotMeshTest, ContainsAndAppend) {
  const robot::VisualShape box = Shape(robot::VisualShape::Type::kBox, {0.3, 0.1, 0.05});
  EXPECT_TRUE(ShapeContains(box, box.pose.translation(), 0.0));
  const Eigen::Vector3d out = box.pose * Eigen::Vector3d(0, 0, 0.05);  // 2.5 cm above a face
  EXPECT_FALSE(ShapeContains(box, out, 0.02));
  EXPECT_TRUE(ShapeContains(box, out, 0.03));
  TriangleMesh all;
  AppendMesh(ShapeMesh(box), &all);
  AppendMesh(ShapeMesh(box), &all);
  ASSERT_EQ(all.vertices.size(), 48u);
  ASSERT_EQ(all.triangles.size(), 24u);
  EXPECT_EQ(all.triangles[12][0], all.triangles[0][0] + 24);
}

}  // namespace
}  // namespace cb::sim
