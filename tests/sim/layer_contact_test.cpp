// Node-face layer contact (sim/layer_contact.h): a half of the cloth falling flat onto the other
// half must stay above it; with contact off it passes through.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/cloth_world.h"

namespace cb::sim {
namespace {

// The default cloth with its +x half laid over its -x half at `gap` [m] above it (mirrored
// about x = 0, joined by a vertical fold), at rest.
ClothState FoldedOver(ClothWorld& w, double gap) {
  ClothState s = w.State();
  const float floor = static_cast<float>(w.material().TotalThickness() / 2);
  const int nx = w.material().nodes_x;
  for (int k = 0; k < w.NodeCount(); ++k) {
    Eigen::Vector3f& x = s.positions[k];
    const int i = k % nx;
    if (i < nx / 2) {
      x.z() = floor;
    } else {
      x.x() = -x.x();  // mirrored over the lower half
      x.z() = floor + static_cast<float>(gap);
    }
    s.velocities[k].setZero();
  }
  return s;
}

// Fraction of upper-half nodes found below the lower half's surface under them (the lower half
// stays flat on the table, so its surface is z = floor).
double BelowLowerHalf(const ClothWorld& w) {
  const auto p = w.NodePositions();
  const int nx = w.material().nodes_x;
  const float floor = static_cast<float>(w.material().TotalThickness() / 2);
  int below = 0, n = 0;
  for (int k = 0; k < w.NodeCount(); ++k) {
    if (k % nx < nx / 2 + 3) continue;  // the fold itself
    ++n;
    if (p[k].z() < floor + 0.0005f) ++below;
  }
  return static_cast<double>(below) / n;
}

TEST(LayerContactTest, AFallingLayerStaysAboveTheLayerUnderIt) {
  ClothWorldOptions o;
  o.self_collision = SelfCollision::kNodeTriangle;
  ClothWorld w(ClothMaterial{}, o);
  // 2 cm up: the upper half lands at about 0.6 m/s, ~2.6 mm per step (less than the 4 mm
  // contact distance would need to be caught by proximity alone)
  w.SetState(FoldedOver(w, 0.02));
  ASSERT_TRUE(w.Step(240).ok);
  EXPECT_EQ(BelowLowerHalf(w), 0.0);
  EXPECT_LT(LayerPenetration(w.material(), w.NodePositions(), 0.003), 0.01);
  // the upper half rests one contact distance up (thickness + margin), not thrown off
  const auto p = w.NodePositions();
  const int k = 22 * w.material().nodes_x + 40;  // an upper-half node away from the fold
  const float floor = static_cast<float>(w.material().TotalThickness() / 2);
  const double expected = w.material().TotalThickness() + o.layer_margin;
  EXPECT_NEAR(p[k].z() - floor, expected, 0.0015);
}

TEST(LayerContactTest, WithContactOffTheLayerPassesThrough) {
  // the control: the same fall with no layer contact ends in the lower layer
  ClothWorld w(ClothMaterial{});
  w.SetState(FoldedOver(w, 0.02));
  ASSERT_TRUE(w.Step(240).ok);
  EXPECT_GT(BelowLowerHalf(w), 0.9);
  EXPECT_GT(LayerPenetration(w.material(), w.NodePositions(), 0.003), 0.3);
}

TEST(LayerContactTest, SameStateSameResult) {
  ClothWorldOptions o;
  o.self_collision = SelfCollision::kNodeTriangle;
  ClothWorld a(ClothMaterial{}, o), b(ClothMaterial{}, o);
  a.SetState(FoldedOver(a, 0.02));
  b.SetState(FoldedOver(b, 0.02));
  a.Step(120);
  b.Step(120);
  EXPECT_EQ(a.NodePositions(), b.NodePositions());
}

TEST(LayerContactTest, BadMarginIsRefused) {
  ClothWorldOptions o;
  o.layer_margin = std::nan("");
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("layer_margin"), std::string::npos);
}

}  // namespace
}  // namespace cb::sim
