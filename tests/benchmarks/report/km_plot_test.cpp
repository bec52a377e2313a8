// Tests of the Kaplan-Meier plot: one polyline per group along the step function, censor ticks
// at the curve's height, the optional band, the legend.

#include "benchmarks/report/km_plot.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace cb::report {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using Obs = stats::SurvivalObservation;

int Count(const std::string& haystack, const std::string& needle) {
  int n = 0;
  for (size_t at = haystack.find(needle); at != std::string::npos;
       at = haystack.find(needle, at + needle.size())) {
    ++n;
  }
  return n;
}

// Freireich 6-MP (11 distinct censoring times) and placebo (no censoring), weeks
std::vector<KaplanMeierGroup> Freireich() {
  const std::vector<Obs> six_mp = {
      {6, true},   {6, true},   {6, true},   {6, false},  {7, true},   {9, false},  {10, true},
      {10, false}, {11, false}, {13, true},  {16, true},  {17, false}, {19, false}, {20, false},
      {22, true},  {23, true},  {25, false}, {32, false}, {32, false}, {34, false}, {35, false}};
  std::vector<Obs> placebo;
  for (double t : {1, 1, 2, 2, 3, 4, 4, 5, 5, 8, 8, 8, 8, 11, 11, 12, 12, 15, 17, 22, 23}) {
    placebo.push_back({t, true});
  }
  return {{"6-MP", stats::KaplanMeier(six_mp)}, {"placebo", stats::KaplanMeier(placebo)}};
}

TEST(KmPlotTest, OnePolylinePerGroupAndOneTickPerCensoringTime) {
  const std::string svg = KaplanMeierSvg(Freireich());
  EXPECT_EQ(Count(svg, "<polyline"), 2);
  // censor ticks are the group's colour at width 1.2 (curves and legend lines are 1.8)
  EXPECT_EQ(Count(svg, "stroke=\"#d62728\" stroke-width=\"1.20\""), 11);
  EXPECT_EQ(Count(svg, "stroke=\"#1f77b4\" stroke-width=\"1.20\""), 0);
  EXPECT_EQ(Count(svg, "<polygon"), 0);  // no band unless asked
  EXPECT_THAT(svg, HasSubstr(">6-MP (n = 21, 9 reached, median 23)</text>"));
  EXPECT_THAT(svg, HasSubstr(">placebo (n = 21, 21 reached, median 8)</text>"));
  EXPECT_THAT(svg, HasSubstr(">fraction not yet reached</text>"));
  EXPECT_THAT(svg, HasSubstr("</svg>\n"));
}

TEST(KmPlotTest, StepCurveAndCensorTickCoordinates) {
  // 2, 4+, 5: S = 1 to 2, 2/3 on [2, 5), 0 at 5; x axis 0..5 (the last observation).
  // Frame: left 70, top 50, 440 x 300: X(x) = 70 + 88 x, Y(y) = 350 - 300 y.
  // Steps (0,1) (2,1) (2,2/3) (5,2/3) (5,0) -> (70,50) (246,50) (246,150) (510,150) (510,350);
  // the tick at 4+ is at x = 422, y = 150 -/+ 5.
  const std::vector<Obs> v = {{2, true}, {4, false}, {5, true}};
  const std::string svg = KaplanMeierSvg({{"a", stats::KaplanMeier(v)}});
  EXPECT_THAT(svg, HasSubstr("points=\"70.00,50.00 246.00,50.00 246.00,150.00 510.00,150.00 "
                             "510.00,350.00\""));
  EXPECT_THAT(svg, HasSubstr("<line x1=\"422.00\" y1=\"145.00\" x2=\"422.00\" y2=\"155.00\" "
                             "stroke=\"#d62728\" stroke-width=\"1.20\"/>"));
  // a curve whose last observation is censored is held flat to it: 1, 3+ on 0..4 (x_max 4):
  // X(x) = 70 + 110 x; (0,1) (1,1) (1,0.5) (3,0.5) -> (70,50) (180,50) (180,200) (400,200)
  KaplanMeierPlotOptions o;
  o.x_max = 4;
  const std::vector<Obs> w = {{1, true}, {3, false}};
  EXPECT_THAT(KaplanMeierSvg({{"b", stats::KaplanMeier(w)}}, o),
              HasSubstr("points=\"70.00,50.00 180.00,50.00 180.00,200.00 400.00,200.00\""));
  // x_max before the last event clips the curve there: 0..1.5, X(x) = 70 + 293.33 x
  o.x_max = 1.5;
  EXPECT_THAT(KaplanMeierSvg({{"c", stats::KaplanMeier(v)}}, o),
              HasSubstr("points=\"70.00,50.00 510.00,50.00\""));
}

TEST(KmPlotTest, BandIsOnePolygonPerGroupBeneathTheCurves) {
  KaplanMeierPlotOptions o;
  o.ci_band = true;
  const std::string svg = KaplanMeierSvg(Freireich(), o);
  EXPECT_EQ(Count(svg, "<polygon"), 2);
  EXPECT_EQ(Count(svg, "<polyline"), 2);
  EXPECT_LT(svg.rfind("<polygon"), svg.find("<polyline"));  // bands drawn first
  EXPECT_THAT(svg, HasSubstr(">pointwise 95 % band (log-log)</text>"));
}

TEST(KmPlotTest, EmptyAndAllCensoredGroups) {
  // an empty group has a legend entry but no curve; an all-censored one stays at 1 with ticks
  const std::vector<Obs> none;
  const std::vector<Obs> capped = {{30, false}, {30, false}, {12, false}};
  const std::string svg =
      KaplanMeierSvg({{"none", stats::KaplanMeier(none)}, {"capped", stats::KaplanMeier(capped)}});
  EXPECT_EQ(Count(svg, "<polyline"), 1);
  EXPECT_THAT(svg, HasSubstr(">none (n = 0, 0 reached, median NR)</text>"));
  EXPECT_THAT(svg, HasSubstr(">capped (n = 3, 0 reached, median NR)</text>"));
  // x 0..30: X = 70 + 14.667 x; S = 1 -> y = 50: (70,50) (510,50); ticks at 12 and 30
  EXPECT_THAT(svg, HasSubstr("points=\"70.00,50.00 510.00,50.00\""));
  EXPECT_EQ(Count(svg, "stroke=\"#1f77b4\" stroke-width=\"1.20\""), 2);
  EXPECT_THAT(KaplanMeierSvg({}), Not(HasSubstr("<polyline")));
}

TEST(KmPlotTest, SaveWritesTheSameDocument) {
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "cb_km_plot_test.svg";
  SaveKaplanMeierSvg(file, Freireich());
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), KaplanMeierSvg(Freireich()));
  std::filesystem::remove(file);
  EXPECT_THROW(SaveKaplanMeierSvg("/nonexistent-dir-xyz/km.svg", Freireich()), std::exception);
}

}  // namespace
}  // namespace cb::report
