// Tracking (Alg. 3), junction cut and re-join (Fig. 4.5), grouping (Alg. 4, Eq. 3.7) on small
// drawn maps: '#' = ridge pixel; shape types 'R' ridge, 'D' dome, 'U' rut, '.' none.

#include "perception/wrinkles/ridge_tracking.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

#include "cell/error.h"
#include "drawn_maps.h"

namespace cb::perception {
namespace {

using testing::DrawMask;
using testing::DrawShapeTypes;
using ::testing::UnorderedElementsAre;

bool Contains(const std::vector<cv::Point>& pts, cv::Point p) {
  return std::find(pts.begin(), pts.end(), p) != pts.end();
}

TEST(TrackRidgeSegments, SeparateLinesGiveSeparateSegmentsWithTheirEnds) {
  const cv::Mat r = DrawMask({
      "#####......",
      "...........",
      "......####.",
  });
  const auto segs = TrackRidgeSegments(r);
  ASSERT_EQ(segs.size(), 2u);
  EXPECT_EQ(segs[0].pixels.size(), 5u);
  EXPECT_EQ(segs[0].pixels.front(), cv::Point(0, 0));  // raster-order seed
  EXPECT_THAT(segs[0].ends, UnorderedElementsAre(cv::Point(0, 0), cv::Point(4, 0)));
  EXPECT_EQ(segs[1].pixels.size(), 4u);
  EXPECT_THAT(segs[1].ends, UnorderedElementsAre(cv::Point(6, 2), cv::Point(9, 2)));
}

TEST(TrackRidgeSegments, DiagonalStepsAreEightConnected) {
  const cv::Mat r = DrawMask({
      "#.....",
      ".#....",
      "..##..",
      "....#.",
      ".....#",
  });
  const auto segs = TrackRidgeSegments(r);
  ASSERT_EQ(segs.size(), 1u);
  EXPECT_EQ(segs[0].pixels.size(), 6u);
  EXPECT_THAT(segs[0].ends, UnorderedElementsAre(cv::Point(0, 0), cv::Point(5, 4)));
}

TEST(TrackRidgeSegments, ClosedLoopFallsBackToFirstAndLastTrackedPixels) {
  const cv::Mat r = DrawMask({
      "###",
      "#.#",
      "###",
  });
  const auto segs = TrackRidgeSegments(r);
  ASSERT_EQ(segs.size(), 1u);
  EXPECT_EQ(segs[0].pixels.size(), 8u);
  ASSERT_EQ(segs[0].ends.size(), 2u);
  EXPECT_EQ(segs[0].ends[0], segs[0].pixels.front());
  EXPECT_EQ(segs[0].ends[1], segs[0].pixels.back());
}

TEST(TrackRidgeSegments, EmptyAndWrongTypeInputs) {
  EXPECT_TRUE(TrackRidgeSegments(cv::Mat()).empty());
  EXPECT_TRUE(TrackRidgeSegments(cv::Mat::zeros(5, 5, CV_8U)).empty());
  EXPECT_THROW(TrackRidgeSegments(cv::Mat::zeros(5, 5, CV_32F)), Error);
}

// A crossing of two ridge lines whose junction is a dome (Fig. 4.5).
const std::vector<std::string> kCross = {
    "......#......",  //
    "......#......",  //
    "......#......",  //
    "......#......",  //
    "......#......",  //
    "#############",  //
    "......#......",  //
    "......#......",  //
    "......#......",  //
    "......#......",  //
    "......#......",  //
};
const std::vector<std::string> kCrossTypes = {
    "......R......",  //
    "......R......",  //
    "......R......",  //
    "......R......",  //
    ".....DDD.....",  //
    "RRRRRDDDRRRRR",  //
    ".....DDD.....",  //
    "......R......",  //
    "......R......",  //
    "......R......",  //
    "......R......",  //
};

std::vector<std::vector<cv::Point>> Wrinkles(const std::vector<std::string>& ridges,
                                             const std::vector<std::string>& types,
                                             const JunctionOptions& jo = {}) {
  const cv::Mat st = DrawShapeTypes(types);
  const JunctionCut cut = CutRidgesAtJunctions(DrawMask(ridges), st, jo);
  const auto segs = TrackRidgeSegments(cut.ridges);
  const auto init = RejoinAtJunctions(segs, cut, jo);
  return GroupSegments(segs, init, st, 0.001, GroupingOptions{});
}

TEST(Junctions, CrossingIsCutIntoFourArmsAndRejoinedIntoTwoLines) {
  const cv::Mat st = DrawShapeTypes(kCrossTypes);
  const JunctionCut cut = CutRidgesAtJunctions(DrawMask(kCross), st, JunctionOptions{});
  EXPECT_EQ(cut.junction_count, 1);
  EXPECT_EQ(cv::countNonZero(cut.ridges), 23 - 5);  // the five ridge pixels on the dome
  EXPECT_EQ(TrackRidgeSegments(cut.ridges).size(), 4u);

  const auto w = Wrinkles(kCross, kCrossTypes);
  ASSERT_EQ(w.size(), 2u);
  // One wrinkle is the horizontal line (row 5), the other the vertical one (column 6).
  for (const auto& g : w) {
    const bool horizontal = std::all_of(g.begin(), g.end(), [](cv::Point p) { return p.y == 5; });
    const bool vertical = std::all_of(g.begin(), g.end(), [](cv::Point p) { return p.x == 6; });
    EXPECT_TRUE(horizontal != vertical);
    EXPECT_EQ(g.size(), horizontal ? 13u - 3u : 11u - 3u);  // minus the junction pixels
  }
}

TEST(Junctions, WithoutTheCutACrossingStaysOneWrinkle) {
  JunctionOptions off;
  off.enabled = false;
  const auto w = Wrinkles(kCross, kCrossTypes, off);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].size(), 23u);
}

TEST(Junctions, TeeGivesTheBarAndTheStem) {
  const auto w = Wrinkles(
      {
          ".............",  //
          "#############",  //
          "......#......",  //
          "......#......",  //
          "......#......",  //
      },
      {
          ".....DDD.....",  //
          "RRRRRDDDRRRRR",  //
          ".....DDD.....",  //
          "......R......",  //
          "......R......",  //
      });
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0].size(), 10u);  // the bar without its three junction pixels
  EXPECT_TRUE(Contains(w[0], {0, 1}) && Contains(w[0], {12, 1}));
  EXPECT_EQ(w[1].size(), 2u);  // the stem below the junction
}

TEST(Junctions, VeeIsSplitAtItsApexAndNotRejoined) {
  const auto w = Wrinkles(
      {
          "#...........#",  //
          ".#.........#.",  //
          "..#.......#..",  //
          "...#.....#...",  //
          "....#...#....",  //
          ".....#.#.....",  //
          "......#......",  //
      },
      {
          "R...........R",  //
          ".R.........R.",  //
          "..R.......R..",  //
          "...R.....R...",  //
          "....R...R....",  //
          ".....DDD.....",  //
          ".....DDD.....",  //
      });
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0].size(), 5u);
  EXPECT_EQ(w[1].size(), 5u);
  EXPECT_TRUE(Contains(w[0], {0, 0}) != Contains(w[1], {0, 0}));
}

TEST(GroupSegments, MergesOnlyInsideOneRidgeRegion) {
  const cv::Mat r = DrawMask({"####...####"});
  const auto segs = TrackRidgeSegments(r);
  ASSERT_EQ(segs.size(), 2u);
  GroupingOptions g;
  // The gap lies in the same 'ridge' region: Eq. 3.7 distance is finite, the two merge.
  EXPECT_EQ(GroupSegments(segs, {}, DrawShapeTypes({"RRRRRRRRRRR"}), 0.001, g).size(), 1u);
  // Two regions: infinite distance.
  EXPECT_EQ(GroupSegments(segs, {}, DrawShapeTypes({"RRRR...RRRR"}), 0.001, g).size(), 2u);
  // No shape types at all: nothing can be shown to share a region.
  EXPECT_EQ(GroupSegments(segs, {}, cv::Mat(), 0.001, g).size(), 2u);
  // Without the region constraint everything merges.
  g.require_ridge_region = false;
  EXPECT_EQ(GroupSegments(segs, {}, cv::Mat(), 0.001, g).size(), 1u);
}

TEST(GroupSegments, MaxGapIsMetricThroughThePixelPitch) {
  const auto segs = TrackRidgeSegments(DrawMask({"####...####"}));
  const cv::Mat st = DrawShapeTypes({"RRRRRRRRRRR"});
  GroupingOptions g;
  g.max_gap = 0.0035;  // the gap between (3,0) and (7,0) is 4 px = 4 mm at 1 mm/px
  EXPECT_EQ(GroupSegments(segs, {}, st, 0.001, g).size(), 2u);
  g.max_gap = 0.0045;
  EXPECT_EQ(GroupSegments(segs, {}, st, 0.001, g).size(), 1u);
  EXPECT_THROW(GroupSegments(segs, {0}, st, 0.001, g), Error);  // wrong number of group ids
}

TEST(Options, IsValidExplains) {
  std::string why;
  JunctionOptions j;
  EXPECT_TRUE(j.IsValid(&why));
  j.rejoin_angle = -1;
  EXPECT_FALSE(j.IsValid(&why));
  EXPECT_THAT(why, ::testing::HasSubstr("rejoin_angle"));
  GroupingOptions g;
  g.max_gap = -1;
  EXPECT_FALSE(g.IsValid(&why));
  EXPECT_THAT(why, ::testing::HasSubstr("max_gap"));
}

}  // namespace
}  // namespace cb::perception
