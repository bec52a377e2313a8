#include "policies/dual_arm/pose_exploration.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cb::policies {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// Offsets in steps of d_I (to compare exactly).
int Steps(double offset, double interval) { return static_cast<int>(std::lround(offset / interval)); }

TEST(PoseExploration, OffsetsOrder) {
  PoseExplorationOptions o;  // 10 deg, 3 per side
  const auto off = ExplorationOffsets(o);
  ASSERT_EQ(off.size(), 7u);
  const int expected[] = {0, 1, -1, 2, -2, 3, -3};
  for (int k = 0; k < 7; ++k) EXPECT_EQ(Steps(off[k], 10 * kDeg), expected[k]);
}

TEST(PoseExploration, IdealPairFirst) {
  int calls = 0;
  const auto r = ExplorePoses({}, [&](double, double) {
    ++calls;
    return true;
  });
  EXPECT_TRUE(r.ok);
  EXPECT_TRUE(r.ideal);
  EXPECT_EQ(r.left, 0.0);
  EXPECT_EQ(r.right, 0.0);
  EXPECT_EQ(calls, 1);
}

// Planable only when |left| >= 2 d_I and |right| >= d_I: the smallest product is 2 x 1, first
// met at (+2, +1) (left outer loop in the order 0, +1, -1, +2, ...).
TEST(PoseExploration, SmallestProductFirstFound) {
  PoseExplorationOptions o;
  const double d = o.interval;
  const auto r = ExplorePoses(o, [&](double l, double r) {
    return std::abs(Steps(l, d)) >= 2 && std::abs(Steps(r, d)) >= 1;
  });
  ASSERT_TRUE(r.ok);
  EXPECT_FALSE(r.ideal);
  EXPECT_EQ(Steps(r.left, d), 2);
  EXPECT_EQ(Steps(r.right, d), 1);
  EXPECT_DOUBLE_EQ(r.error, 2.0);
}

// Only the left arm needs help: (-1, 0) has product 0.
TEST(PoseExploration, OneArmOffset) {
  PoseExplorationOptions o;
  const double d = o.interval;
  const auto r = ExplorePoses(o, [&](double l, double) { return Steps(l, d) == -1; });
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(Steps(r.left, d), -1);
  EXPECT_EQ(Steps(r.right, d), 0);
  EXPECT_DOUBLE_EQ(r.error, 0.0);
}

// Our tie-break among equal products: (0, -3) and (+1, 0) both score 0; the thesis's strict "<"
// keeps the first found, (0, -3); we prefer the smaller sum of errors, (+1, 0).
TEST(PoseExploration, EqualProductsPreferSmallerSum) {
  PoseExplorationOptions o;
  const double d = o.interval;
  const auto r = ExplorePoses(o, [&](double l, double r) {
    return (Steps(l, d) == 0 && Steps(r, d) == -3) || (Steps(l, d) == 1 && Steps(r, d) == 0);
  });
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(Steps(r.left, d), 1);
  EXPECT_EQ(Steps(r.right, d), 0);
}

TEST(PoseExploration, NothingPlanable) {
  PoseExplorationOptions o;
  o.max_explorations = 2;
  int calls = 0;
  const auto r = ExplorePoses(o, [&](double, double) {
    ++calls;
    return false;
  });
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(calls, 25);  // (2 x 2 + 1)^2 pairs, each once
  EXPECT_EQ(r.evaluations, 25);
}

TEST(PoseExploration, SingleArmSmallestOffset) {
  PoseExplorationOptions o;
  const double d = o.interval;
  const auto r = ExploreSingle(o, [&](double x) { return std::abs(Steps(x, d)) == 2; });
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(Steps(r.left, d), 2);  // + before -
  EXPECT_EQ(r.evaluations, 4);
  EXPECT_FALSE(ExploreSingle(o, [](double) { return false; }).ok);
}

TEST(PoseExploration, InvalidOptions) {
  PoseExplorationOptions o;
  o.interval = 0;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "interval (d_I) must be positive");
  EXPECT_FALSE(ExplorePoses(o, [](double, double) { return true; }).ok);
}

}  // namespace
}  // namespace cb::policies
