// Tests of the report's SVG writer: ticks, labels, coordinate mapping, escaping, PNG lookup.

#include "benchmarks/report/svg.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <vector>

namespace cb::report {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

TEST(SvgTest, NiceTicksAreRoundAndCoverTheRange) {
  EXPECT_THAT(NiceTicks(0, 100, 5), ElementsAre(0, 20, 40, 60, 80, 100));
  // 0..30 in about 6 steps: raw step 5 -> 0 5 ... 30
  EXPECT_THAT(NiceTicks(0, 30, 6), ElementsAre(0, 5, 10, 15, 20, 25, 30));
  // 0..1 would tick every 0.2; a minimum step of 1 (iteration counts) leaves 0 and 1
  EXPECT_THAT(NiceTicks(0, 1, 6, 1.0), ElementsAre(0, 1));
  EXPECT_THAT(NiceTicks(0.13, 0.61, 4), ElementsAre(0.2, 0.4, 0.6));
  EXPECT_TRUE(NiceTicks(1, 1, 5).empty());
  EXPECT_TRUE(NiceTicks(0, 10, 0).empty());
}

TEST(SvgTest, TickLabelsAreShortAndExact) {
  EXPECT_EQ(FormatTick(20), "20");
  EXPECT_EQ(FormatTick(0.5), "0.5");
  EXPECT_EQ(FormatTick(0.25), "0.25");
  EXPECT_EQ(FormatTick(1000), "1000");
  EXPECT_EQ(FormatTick(0.001), "0.001");
}

TEST(SvgTest, PlotFrameMapsDataToPixelsWithYUp) {
  SvgDocument doc(400, 300);
  PlotFrame frame(&doc, 50, 20, 300, 200, 0, 10, 0, 100);
  EXPECT_DOUBLE_EQ(frame.X(0), 50);
  EXPECT_DOUBLE_EQ(frame.X(10), 350);
  EXPECT_DOUBLE_EQ(frame.Y(0), 220);  // bottom of the rectangle
  EXPECT_DOUBLE_EQ(frame.Y(100), 20);
  EXPECT_DOUBLE_EQ(frame.Y(50), 120);
  // a NaN splits a series into two polylines
  frame.Series({0, 1, 2, 3, 4}, {10, 20, NAN, 40, 50}, Stroke{"#ff0000", 1, ""});
  const std::string svg = doc.str();
  EXPECT_THAT(svg, HasSubstr("points=\"50.00,200.00 80.00,180.00\""));
  EXPECT_THAT(svg, HasSubstr("points=\"140.00,140.00 170.00,120.00\""));
}

TEST(SvgTest, DocumentIsWellFormedAndEscapesText) {
  SvgDocument doc(100, 50);
  doc.Text(10, 20, "a < b & \"c\"", 12);
  const std::string svg = doc.str();
  EXPECT_EQ(svg.rfind("<?xml version=\"1.0\"", 0), 0u);
  EXPECT_THAT(svg, HasSubstr("width=\"100.00\" height=\"50.00\" viewBox=\"0 0 100.00 50.00\""));
  EXPECT_THAT(svg, HasSubstr(">a &lt; b &amp; &quot;c&quot;</text>"));
  EXPECT_THAT(svg, HasSubstr("</svg>\n"));
}

TEST(SvgTest, FindOnPathSearchesEachDirectory) {
  const char* old = std::getenv("PATH");
  const std::string saved = old ? old : "";
  setenv("PATH", "/nonexistent-dir-xyz:/bin:/usr/bin", 1);
  EXPECT_FALSE(FindOnPath("sh").empty());
  EXPECT_TRUE(FindOnPath("no-such-program-xyz").empty());
  setenv("PATH", saved.c_str(), 1);
}

}  // namespace
}  // namespace cb::report
