// Tests of the censoring-aware statistics (benchmarks/stats/survival.h) against the classic
// Freireich et al. (1963) 6-MP leukaemia remission data (as tabulated by Gehan 1965, Biometrika
// 52:203, and used throughout Klein & Moeschberger and Collett) and tiny examples. Every
// expected number is derived by hand in the comment above its assertion.

#include "benchmarks/stats/survival.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "benchmarks/stats/stats.h"

namespace cb::stats {
namespace {

using Obs = SurvivalObservation;

// 6-MP group, weeks of remission; false = censored ("+" in Gehan's table)
const std::vector<Obs> kSixMp = {
    {6, true},   {6, true},   {6, true},   {6, false},  {7, true},   {9, false},  {10, true},
    {10, false}, {11, false}, {13, true},  {16, true},  {17, false}, {19, false}, {20, false},
    {22, true},  {23, true},  {25, false}, {32, false}, {32, false}, {34, false}, {35, false}};

// placebo group: all 21 relapsed
std::vector<Obs> Placebo() {
  std::vector<Obs> v;
  for (double t : {1, 1, 2, 2, 3, 4, 4, 5, 5, 8, 8, 8, 8, 11, 11, 12, 12, 15, 17, 22, 23}) {
    v.push_back({t, true});
  }
  return v;
}

std::vector<Obs> Events(const std::vector<double>& times) {
  std::vector<Obs> v;
  for (double t : times) v.push_back({t, true});
  return v;
}

TEST(SurvivalTest, KaplanMeierFreireichSixMp) {
  // t   n_j d_j c_j  S(t_j)                              (c_j: censored in [t_j, t_{j+1}))
  // 6   21  3   1    18/21                 = 0.857143    6+ is at risk at 6
  // 7   17  1   1    0.857143 * 16/17      = 0.806723    9+
  // 10  15  1   2    0.806723 * 14/15      = 0.752941    10+ 11+
  // 13  12  1   0    0.752941 * 11/12      = 0.690196
  // 16  11  1   3    0.690196 * 10/11      = 0.627451    17+ 19+ 20+
  // 22  7   1   0    0.627451 * 6/7        = 0.537815
  // 23  6   1   5    0.537815 * 5/6        = 0.448179    25+ 32+ 32+ 34+ 35+
  const KaplanMeierCurve c = KaplanMeier(kSixMp);
  EXPECT_EQ(c.n, 21);
  EXPECT_EQ(c.n_events, 9);
  EXPECT_EQ(c.n_invalid, 0);
  EXPECT_EQ(c.censored_before_first_event, 0);
  EXPECT_DOUBLE_EQ(c.max_time, 35);
  ASSERT_EQ(c.steps.size(), 7u);
  const double t[] = {6, 7, 10, 13, 16, 22, 23};
  const int n[] = {21, 17, 15, 12, 11, 7, 6};
  const int cens[] = {1, 1, 2, 0, 3, 0, 5};
  const double s[] = {0.857, 0.807, 0.753, 0.690, 0.627, 0.538, 0.448};
  const double s_exact[] = {18.0 / 21,
                            18.0 / 21 * 16 / 17,
                            18.0 / 21 * 16 / 17 * 14 / 15,
                            18.0 / 21 * 16 / 17 * 14 / 15 * 11 / 12,
                            18.0 / 21 * 16 / 17 * 14 / 15 * 11 / 12 * 10 / 11,
                            18.0 / 21 * 16 / 17 * 14 / 15 * 11 / 12 * 10 / 11 * 6 / 7,
                            18.0 / 21 * 16 / 17 * 14 / 15 * 11 / 12 * 10 / 11 * 6 / 7 * 5 / 6};
  for (size_t j = 0; j < 7; ++j) {
    EXPECT_DOUBLE_EQ(c.steps[j].time, t[j]) << j;
    EXPECT_EQ(c.steps[j].at_risk, n[j]) << j;
    EXPECT_EQ(c.steps[j].events, j == 0 ? 3 : 1) << j;
    EXPECT_EQ(c.steps[j].censored, cens[j]) << j;
    EXPECT_NEAR(c.steps[j].survival, s[j], 5e-4) << j;
    EXPECT_NEAR(c.steps[j].survival, s_exact[j], 1e-14) << j;
  }
  // n_{j+1} = n_j - d_j - c_j
  for (size_t j = 0; j + 1 < 7; ++j) {
    EXPECT_EQ(c.steps[j + 1].at_risk, c.steps[j].at_risk - c.steps[j].events - c.steps[j].censored);
  }
}

TEST(SurvivalTest, GreenwoodVarianceAndLogLogBandFreireichSixMp) {
  // Greenwood at 6: S^2 * 3 / (21 * 18) = (36/49) / 126 = 0.0058309, SE = 0.076360
  const KaplanMeierCurve c = KaplanMeier(kSixMp);
  EXPECT_NEAR(std::sqrt(c.steps[0].variance), 0.0764, 5e-5);
  EXPECT_NEAR(c.steps[0].variance, 36.0 / 49.0 / 126.0, 1e-15);
  // at 23: sum d/(n(n-d)) = 1/126 + 1/272 + 1/210 + 1/132 + 1/110 + 1/42 + 1/30
  //   = .0079365 + .0036765 + .0047619 + .0075758 + .0090909 + .0238095 + .0333333 = .0901844,
  // var = 0.448179^2 * 0.0901844 = 0.0181149, SE = 0.13459
  const double sum23 =
      1.0 / 126 + 1.0 / 272 + 1.0 / 210 + 1.0 / 132 + 1.0 / 110 + 1.0 / 42 + 1.0 / 30;
  EXPECT_NEAR(c.steps[6].variance, c.steps[6].survival * c.steps[6].survival * sum23, 1e-15);
  EXPECT_NEAR(std::sqrt(c.steps[6].variance), 0.1346, 5e-5);
  // log(-log) band at 6: log S = log(6/7) = -0.154151, sigma = sqrt(1/126) = 0.0890871,
  // theta = 1.959964 * 0.0890871 / 0.154151 = 1.132706; exp(theta) = 3.104046,
  // exp(-theta) = 0.322160: [(6/7)^3.104046, (6/7)^0.322160] = [0.619718, 0.951552]
  EXPECT_NEAR(c.steps[0].ci_low, 0.619718, 1e-6);
  EXPECT_NEAR(c.steps[0].ci_high, 0.951552, 1e-6);
  // at 10: log S = -0.283753, sigma^2 = 1/126 + 1/272 + 1/210 = 0.0163749, sigma = 0.127965,
  // theta = 1.959964 * 0.127965 / 0.283753 = 0.883899, exp = 2.42031:
  // lower = exp(-0.283753 * 2.42031) = exp(-0.686771) = 0.503203 (just above 1/2)
  EXPECT_NEAR(c.steps[2].ci_low, 0.50320, 1e-5);
  // at 13: log S = -0.370780, sigma^2 = 0.0163749 + 1/132 = 0.0239506, sigma = 0.154760,
  // theta = 0.818065, exp = 2.26614: lower = exp(-0.840240) = 0.431609
  EXPECT_NEAR(c.steps[3].ci_low, 0.43161, 1e-5);
  // the bands of the remaining steps by the same formula (computed, 3 decimals)
  const double low[] = {0.620, 0.563, 0.503, 0.432, 0.368, 0.268, 0.188};
  const double high[] = {0.952, 0.923, 0.889, 0.849, 0.805, 0.747, 0.680};
  for (size_t j = 0; j < 7; ++j) {
    EXPECT_NEAR(c.steps[j].ci_low, low[j], 5e-4) << j;
    EXPECT_NEAR(c.steps[j].ci_high, high[j], 5e-4) << j;
    EXPECT_LT(c.steps[j].ci_low, c.steps[j].survival);
    EXPECT_GT(c.steps[j].ci_high, c.steps[j].survival);
  }
  // a 90 % band is narrower: z = 1.644854, theta = 1.644854 * 0.0890871 / 0.154151 = 0.950597,
  // [(6/7)^2.587254, (6/7)^0.386510] = [exp(-0.398828), exp(-0.059581)] = [0.671107, 0.942159]
  const KaplanMeierCurve c90 = KaplanMeier(kSixMp, 0.90);
  EXPECT_NEAR(c90.steps[0].ci_low, 0.671107, 1e-5);
  EXPECT_NEAR(c90.steps[0].ci_high, 0.942159, 1e-5);
  EXPECT_TRUE(std::isnan(KaplanMeier(kSixMp, 1.0).steps[0].ci_low));
}

TEST(SurvivalTest, CensorMarksFreireichSixMp) {
  // distinct censoring times and S there: 6 (after the 3 events: 6/7), 9 (0.806723),
  // 10 and 11 (0.752941), 17 19 20 (0.627451), 25 32(x2) 34 35 (0.448179)
  const KaplanMeierCurve c = KaplanMeier(kSixMp);
  ASSERT_EQ(c.censor_marks.size(), 11u);
  const double t[] = {6, 9, 10, 11, 17, 19, 20, 25, 32, 34, 35};
  for (size_t i = 0; i < 11; ++i) {
    EXPECT_DOUBLE_EQ(c.censor_marks[i].time, t[i]);
    EXPECT_EQ(c.censor_marks[i].count, t[i] == 32 ? 2 : 1);
  }
  EXPECT_DOUBLE_EQ(c.censor_marks[0].survival, c.steps[0].survival);
  EXPECT_DOUBLE_EQ(c.censor_marks[2].survival, c.steps[2].survival);  // 10+ after the event at 10
  EXPECT_DOUBLE_EQ(c.censor_marks[10].survival, c.steps[6].survival);
}

TEST(SurvivalTest, KaplanMeierPlaceboWithoutCensoring) {
  // without censoring S(t) = #{T > t} / 21: S(5) = 12/21, S(8) = 8/21, S(22) = 1/21, S(23) = 0
  const KaplanMeierCurve c = KaplanMeier(Placebo());
  ASSERT_EQ(c.steps.size(), 12u);
  EXPECT_NEAR(c.steps[4].survival, 12.0 / 21, 1e-15);
  EXPECT_NEAR(c.steps[5].survival, 8.0 / 21, 1e-15);
  EXPECT_NEAR(c.steps[10].survival, 1.0 / 21, 1e-15);
  // greenwood reduces to the binomial S (1 - S) / n without censoring: at 8, (8/21)(13/21)/21
  EXPECT_NEAR(c.steps[5].variance, 8.0 / 21 * 13.0 / 21 / 21, 1e-15);
  // the last one at risk relapses at 23: S = 0 exactly, variance 0, band [0, 0]
  const KaplanMeierStep& last = c.steps.back();
  EXPECT_EQ(last.at_risk, 1);
  EXPECT_EQ(last.survival, 0.0);
  EXPECT_EQ(last.variance, 0.0);
  EXPECT_EQ(last.ci_low, 0.0);
  EXPECT_EQ(last.ci_high, 0.0);
  EXPECT_TRUE(c.censor_marks.empty());
  // S is defined beyond the last observation once it is 0
  EXPECT_EQ(c.SurvivalAt(100), 0.0);
}

TEST(SurvivalTest, MedianAndQuantilesFreireich) {
  // 6-MP: S(22) = 0.538 > 0.5 >= S(23) = 0.448 -> median 23. Lower limit: the lower band is
  // 0.503 at 10 and 0.432 at 13 -> 13. Upper limit: the upper band stays >= 0.680 -> not reached.
  const SurvivalQuantile m = KaplanMeierMedian(KaplanMeier(kSixMp));
  EXPECT_DOUBLE_EQ(m.probability, 0.5);
  EXPECT_DOUBLE_EQ(m.time, 23);
  EXPECT_DOUBLE_EQ(m.ci_low, 13);
  EXPECT_TRUE(std::isnan(m.ci_high));
  EXPECT_EQ(m.Describe(), "23 (95 % CI 13 to NR)");
  // placebo: S(5) = 0.571, S(8) = 0.381 -> median 8.
  // Lower band at 3: S = 16/21, log S = -0.271934, sigma^2 = 2/399 + 2/323 + 1/272 = 0.014881,
  //   theta = 1.959964 * 0.121988 / 0.271934 = 0.879218, lower = exp(-0.271934 e^0.879218)
  //   = 0.51939 > 0.5; at 4: S = 2/3, sigma^2 = 0.014881 + 2/224 = 0.0238095, theta = 0.745877,
  //   lower = exp(-0.405465 * 2.10834) = 0.42535 -> lower limit 4.
  // Upper band at 8: S = 8/21, sigma^2 = 0.0238095 + 2/168 + 4/96 = 0.077381, theta = 0.564934,
  //   upper = exp(-0.965081 e^-0.564934) = 0.57779 > 0.5; at 11: S = 6/21, sigma^2 = 0.077381 +
  //   2/48 = 0.119048, theta = 0.539805, upper = exp(-1.252763 * 0.582838) = 0.48182 -> 11.
  const KaplanMeierCurve p = KaplanMeier(Placebo());
  const SurvivalQuantile pm = KaplanMeierMedian(p);
  EXPECT_DOUBLE_EQ(pm.time, 8);
  EXPECT_DOUBLE_EQ(pm.ci_low, 4);
  EXPECT_DOUBLE_EQ(pm.ci_high, 11);
  EXPECT_NEAR(p.steps[2].ci_low, 0.51939, 1e-5);
  EXPECT_NEAR(p.steps[3].ci_low, 0.42535, 1e-5);
  EXPECT_NEAR(p.steps[5].ci_high, 0.57779, 1e-5);
  EXPECT_NEAR(p.steps[6].ci_high, 0.48182, 1e-5);
  // quartiles: 0.25 -> first S <= 0.75: S(3) = 0.762, S(4) = 0.667 -> 4;
  //            0.75 -> first S <= 0.25: S(11) = 0.286, S(12) = 0.190 -> 12
  EXPECT_DOUBLE_EQ(KaplanMeierQuantile(p, 0.25).time, 4);
  EXPECT_DOUBLE_EQ(KaplanMeierQuantile(p, 0.75).time, 12);
  // 6-MP: 0.25 -> S(13) = 0.690 <= 0.75 < S(10) -> 13; 0.75 is never reached (S >= 0.448)
  const KaplanMeierCurve c = KaplanMeier(kSixMp);
  EXPECT_DOUBLE_EQ(KaplanMeierQuantile(c, 0.25).time, 13);
  EXPECT_TRUE(std::isnan(KaplanMeierQuantile(c, 0.75).time));
  EXPECT_TRUE(std::isnan(KaplanMeierQuantile(c, 0.0).time));
  EXPECT_TRUE(std::isnan(KaplanMeierQuantile(c, 1.0).time));
}

TEST(SurvivalTest, MedianWithoutCensoringIsTheSampleMedian) {
  // 1 2 3 4: S = 3/4, 1/2, 1/4, 0. S(2) = 1/2 exactly up to the next drop at 3 -> (2 + 3) / 2
  const std::vector<double> even = {4, 1, 3, 2};
  EXPECT_DOUBLE_EQ(KaplanMeierMedian(KaplanMeier(Events(even))).time, 2.5);
  EXPECT_DOUBLE_EQ(KaplanMeierMedian(KaplanMeier(Events(even))).time, Median(even));
  // 1 2 3: S(2) = 1/3 <= 1/2 < S(1) = 2/3 -> 2
  const std::vector<double> odd = {3, 1, 2};
  EXPECT_DOUBLE_EQ(KaplanMeierMedian(KaplanMeier(Events(odd))).time, Median(odd));
  // thesis Table 3.1 clustering RNI (sorted 7 7 8 8 10 13 13 27): S(8) = 4/8 exactly, the next
  // drop is at 10 -> 9, the sample median
  const std::vector<double> rni = {27, 8, 7, 13, 10, 13, 7, 8};
  EXPECT_DOUBLE_EQ(KaplanMeierMedian(KaplanMeier(Events(rni))).time, 9.0);
}

TEST(SurvivalTest, CensoredBeforeFirstEventAndAtAnEventTime) {
  // 1+ 2 3 3+ 5: 1+ leaves before t = 2, so n = 4 there: S(2) = 3/4. At 3, 3+ is still at
  // risk: n = 3, S(3) = 3/4 * 2/3 = 1/2 (it would be 3/4 * 1/2 = 3/8 if 3+ were not at risk).
  // At 5: n = 3 - 1 - 1 = 1, S = 0.
  // Greenwood at 3: S^2 (1/(4*3) + 1/(3*2)) = 1/4 * 1/4 = 1/16.
  const std::vector<Obs> v = {{3, false}, {5, true}, {1, false}, {3, true}, {2, true}};
  const KaplanMeierCurve c = KaplanMeier(v);
  EXPECT_EQ(c.censored_before_first_event, 1);
  ASSERT_EQ(c.steps.size(), 3u);
  EXPECT_EQ(c.steps[0].at_risk, 4);
  EXPECT_DOUBLE_EQ(c.steps[0].survival, 0.75);
  EXPECT_EQ(c.steps[1].at_risk, 3);
  EXPECT_EQ(c.steps[1].censored, 1);
  EXPECT_DOUBLE_EQ(c.steps[1].survival, 0.5);
  EXPECT_DOUBLE_EQ(c.steps[1].variance, 1.0 / 16.0);
  EXPECT_EQ(c.steps[2].at_risk, 1);
  EXPECT_EQ(c.steps[2].survival, 0.0);
  ASSERT_EQ(c.censor_marks.size(), 2u);
  EXPECT_DOUBLE_EQ(c.censor_marks[0].survival, 1.0);  // 1+ before any event
  EXPECT_DOUBLE_EQ(c.censor_marks[1].survival, 0.5);
  // S(3) = 1/2 exactly until the drop at 5: median (3 + 5) / 2 = 4
  EXPECT_DOUBLE_EQ(KaplanMeierMedian(c).time, 4.0);
  // right-continuous steps
  EXPECT_DOUBLE_EQ(c.SurvivalAt(0), 1.0);
  EXPECT_DOUBLE_EQ(c.SurvivalAt(1.99), 1.0);
  EXPECT_DOUBLE_EQ(c.SurvivalAt(2), 0.75);
  EXPECT_DOUBLE_EQ(c.SurvivalAt(4.5), 0.5);
  EXPECT_EQ(c.SurvivalAt(5), 0.0);
}

TEST(SurvivalTest, TiedEvents) {
  // 2 2 2 4 4+ 6: at 2, n = 6, d = 3: S = 1/2, Greenwood 1/4 * 3/(6*3) = 1/24; at 4, n = 3,
  // d = 1 (4+ at risk): S = 1/3; at 6, n = 1: S = 0. Median: S = 1/2 on [2, 4) -> 3.
  const std::vector<Obs> v = {{2, true}, {4, false}, {2, true}, {6, true}, {4, true}, {2, true}};
  const KaplanMeierCurve c = KaplanMeier(v);
  ASSERT_EQ(c.steps.size(), 3u);
  EXPECT_EQ(c.steps[0].events, 3);
  EXPECT_DOUBLE_EQ(c.steps[0].survival, 0.5);
  EXPECT_DOUBLE_EQ(c.steps[0].variance, 1.0 / 24.0);
  EXPECT_EQ(c.steps[1].at_risk, 3);
  EXPECT_DOUBLE_EQ(c.steps[1].survival, 1.0 / 3.0);
  EXPECT_EQ(c.steps[2].at_risk, 1);
  EXPECT_DOUBLE_EQ(KaplanMeierMedian(c).time, 3.0);
}

TEST(SurvivalTest, AllCensored) {
  // trials that all hit the 30-action cap without reaching the level
  const std::vector<Obs> v = {{30, false}, {30, false}, {12, false}, {30, false}};
  const KaplanMeierCurve c = KaplanMeier(v);
  EXPECT_EQ(c.n, 4);
  EXPECT_EQ(c.n_events, 0);
  EXPECT_EQ(c.censored_before_first_event, 4);
  EXPECT_TRUE(c.steps.empty());
  ASSERT_EQ(c.censor_marks.size(), 2u);
  EXPECT_EQ(c.censor_marks[1].count, 3);
  EXPECT_DOUBLE_EQ(c.SurvivalAt(0), 1.0);
  EXPECT_DOUBLE_EQ(c.SurvivalAt(30), 1.0);
  EXPECT_TRUE(std::isnan(c.SurvivalAt(31)));  // past the follow-up
  const SurvivalQuantile m = KaplanMeierMedian(c);
  EXPECT_TRUE(std::isnan(m.time));
  EXPECT_TRUE(std::isnan(m.ci_low));
  EXPECT_TRUE(std::isnan(m.ci_high));
  EXPECT_EQ(m.Describe(), "NR (95 % CI NR to NR)");
  // S = 1 throughout: RMST(30) = 30 with no uncertainty
  const RestrictedMean r = RestrictedMeanSurvival(c, 30);
  EXPECT_DOUBLE_EQ(r.rmst, 30);
  EXPECT_DOUBLE_EQ(r.std_err, 0);
  EXPECT_FALSE(r.extrapolated);
}

TEST(SurvivalTest, EmptyAndInvalidInput) {
  const std::vector<Obs> none;
  const KaplanMeierCurve c = KaplanMeier(none);
  EXPECT_EQ(c.n, 0);
  EXPECT_TRUE(std::isnan(c.max_time));
  EXPECT_TRUE(std::isnan(c.SurvivalAt(1)));
  EXPECT_TRUE(std::isnan(KaplanMeierMedian(c).time));
  EXPECT_TRUE(std::isnan(RestrictedMeanSurvival(c, 10).rmst));
  const LogRankResult lr = LogRankTest(none, none);
  EXPECT_TRUE(std::isnan(lr.chi2));
  EXPECT_TRUE(std::isnan(lr.p_value));
  // negative, infinite and NaN times are dropped and counted
  const std::vector<Obs> bad = {{-1, true}, {NAN, true}, {INFINITY, false}, {2, true}};
  const KaplanMeierCurve b = KaplanMeier(bad);
  EXPECT_EQ(b.n, 1);
  EXPECT_EQ(b.n_invalid, 3);
  ASSERT_EQ(b.steps.size(), 1u);
  EXPECT_EQ(b.steps[0].survival, 0.0);
  EXPECT_TRUE(std::isnan(RestrictedMeanSurvival(b, -1).rmst));
  EXPECT_TRUE(std::isnan(RestrictedMeanSurvival(b, NAN).rmst));
}

TEST(SurvivalTest, RestrictedMeanWithoutCensoring) {
  // 1 2 3 4, tau = 3: mean of min(T, 3) = (1 + 2 + 3 + 3) / 4 = 2.25; the area is
  // 1 * 1 + 1 * 3/4 + 1 * 1/2 = 2.25. Variance: A(1) = 3/4 + 1/2 = 5/4, A(2) = 1/2, A(3) = 0:
  // (25/16) / (4 * 3) + (1/4) / (3 * 2) = 0.1302083 + 0.0416667 = 0.171875, which is
  // sum (x - 2.25)^2 / 16 = (1.5625 + 0.0625 + 0.5625 + 0.5625) / 16 = 2.75 / 16.
  const KaplanMeierCurve c = KaplanMeier(Events({1, 2, 3, 4}));
  const RestrictedMean r = RestrictedMeanSurvival(c, 3);
  EXPECT_DOUBLE_EQ(r.tau, 3);
  EXPECT_DOUBLE_EQ(r.rmst, 2.25);
  EXPECT_NEAR(r.std_err * r.std_err, 2.75 / 16, 1e-15);
  // 95 % CI: 2.25 -/+ 1.959964 * sqrt(0.171875) = 2.25 -/+ 0.812558 = [1.437442, 3.062558]
  EXPECT_NEAR(r.ci_low, 1.437442, 1e-6);
  EXPECT_NEAR(r.ci_high, 3.062558, 1e-6);
  // tau = 10 past the last event (S = 0 there, nothing extrapolated): the plain mean 2.5
  const RestrictedMean all = RestrictedMeanSurvival(c, 10);
  EXPECT_DOUBLE_EQ(all.rmst, 2.5);
  EXPECT_FALSE(all.extrapolated);
  // sum (x - 2.5)^2 / 16 = 5 / 16
  EXPECT_NEAR(all.std_err * all.std_err, 5.0 / 16, 1e-15);
  // tau before the first event: tau, no uncertainty; tau = 0: 0
  EXPECT_DOUBLE_EQ(RestrictedMeanSurvival(c, 0.5).rmst, 0.5);
  EXPECT_DOUBLE_EQ(RestrictedMeanSurvival(c, 0.5).std_err, 0.0);
  EXPECT_DOUBLE_EQ(RestrictedMeanSurvival(c, 0).rmst, 0.0);
}

TEST(SurvivalTest, RestrictedMeanWithCensoring) {
  // 1 2+ 3 4: S = 3/4 on [1, 3) (2+ leaves, n = 2 at 3), 3/8 on [3, 4), 0 from 4.
  // tau = 4: area 1 + 2 * 3/4 + 1 * 3/8 = 2.875. A(1) = 1.5 + 0.375 = 1.875, A(3) = 0.375,
  // A(4) = 0: var = 1.875^2 / (4 * 3) + 0.375^2 / (2 * 1) = 0.29296875 + 0.0703125
  // = 0.36328125 (SE 0.602728).
  const std::vector<Obs> v = {{1, true}, {2, false}, {3, true}, {4, true}};
  const KaplanMeierCurve c = KaplanMeier(v);
  const RestrictedMean r = RestrictedMeanSurvival(c, 4);
  EXPECT_DOUBLE_EQ(r.rmst, 2.875);
  EXPECT_DOUBLE_EQ(r.std_err * r.std_err, 0.36328125);
  // tau = 2.5: area 1 + 1.5 * 3/4 = 2.125; A(1) = 1.125, var = 1.265625 / 12 = 0.10546875
  const RestrictedMean r25 = RestrictedMeanSurvival(c, 2.5);
  EXPECT_DOUBLE_EQ(r25.rmst, 2.125);
  EXPECT_NEAR(r25.std_err * r25.std_err, 0.10546875, 1e-15);
  // 1 2+, tau = 5: S = 1/2 from 1 and the last observation (2) is censored: S is held at 1/2,
  // area 1 + 4 * 1/2 = 3, flagged. A(1) = 2, var = 4 * 1 / (2 * 1) = 2.
  const std::vector<Obs> w = {{1, true}, {2, false}};
  const RestrictedMean e = RestrictedMeanSurvival(KaplanMeier(w), 5);
  EXPECT_DOUBLE_EQ(e.rmst, 3.0);
  EXPECT_TRUE(e.extrapolated);
  EXPECT_DOUBLE_EQ(e.std_err * e.std_err, 2.0);
  EXPECT_FALSE(RestrictedMeanSurvival(KaplanMeier(w), 2).extrapolated);
}

TEST(SurvivalTest, LogRankFreireich) {
  // pooled event times (a = 6-MP, b = placebo); e_a = d n_a / n, v = d (n_a/n)(n_b/n)(n-d)/(n-1)
  // t   n_a+n_b=n  d_a+d_b=d  e_a     v
  // 1   21+21=42   0+2=2      1.0000  0.4878
  // 2   21+19=40   0+2=2      1.0500  0.4860
  // 3   21+17=38   0+1=1      0.5526  0.2472
  // 4   21+16=37   0+2=2      1.1351  0.4772
  // 5   21+14=35   0+2=2      1.2000  0.4659
  // 6   21+12=33   3+0=3      1.9091  0.6508
  // 7   17+12=29   1+0=1      0.5862  0.2426
  // 8   16+12=28   0+4=4      2.2857  0.8707
  // 10  15+ 8=23   1+0=1      0.6522  0.2268
  // 11  13+ 8=21   0+2=2      1.2381  0.4481
  // 12  12+ 6=18   0+2=2      1.3333  0.4183
  // 13  12+ 4=16   1+0=1      0.7500  0.1875
  // 15  11+ 4=15   0+1=1      0.7333  0.1956
  // 16  11+ 3=14   1+0=1      0.7857  0.1684
  // 17  10+ 3=13   0+1=1      0.7692  0.1775
  // 22   7+ 2= 9   1+1=2      1.5556  0.3025
  // 23   6+ 1= 7   1+1=2      1.7143  0.2041
  // sums: E_a = 19.2505, V = 6.2570; O_a = 9, O_b = 21, E_b = 30 - 19.2505 = 10.7495;
  // chi2 = (9 - 19.2505)^2 / 6.2570 = 105.073 / 6.2570 = 16.793; p = 2 Phi(-4.09792) = 4.169e-5
  const LogRankResult r = LogRankTest(kSixMp, Placebo());
  EXPECT_EQ(r.n[0], 21);
  EXPECT_EQ(r.n[1], 21);
  EXPECT_DOUBLE_EQ(r.observed[0], 9);
  EXPECT_DOUBLE_EQ(r.observed[1], 21);
  EXPECT_NEAR(r.expected[0], 19.2505, 5e-5);
  EXPECT_NEAR(r.expected[1], 10.7495, 5e-5);
  EXPECT_NEAR(r.expected[0] + r.expected[1], 30.0, 1e-12);
  EXPECT_NEAR(r.variance, 6.2570, 5e-5);
  EXPECT_NEAR(r.chi2, 16.79, 5e-3);
  EXPECT_NEAR(r.p_value, 4.17e-5, 5e-8);
  EXPECT_EQ(r.Describe(), "chi2 = 16.79, p = 4.169e-05 (O/E: a 9/19.25, b 21/10.75)");
  // the test is symmetric in the groups
  const LogRankResult s = LogRankTest(Placebo(), kSixMp);
  EXPECT_NEAR(s.chi2, r.chi2, 1e-12);
  EXPECT_DOUBLE_EQ(s.observed[0], 21);
}

TEST(SurvivalTest, LogRankTinyByHand) {
  // a = {1, 2}, b = {3, 4}, all events.
  // t = 1: n = 2 + 2, d = 1 + 0: e_a = 1/2, v = 1 * 1/2 * 1/2 * 3/3 = 1/4
  // t = 2: n = 1 + 2, d = 1 + 0: e_a = 1/3, v = 1/3 * 2/3 * 2/2 = 2/9
  // t = 3, 4: n_a = 0: e_a = 0, v = 0
  // O_a = 2, E_a = 5/6, V = 17/36: chi2 = (7/6)^2 / (17/36) = 49/17 = 2.882353,
  // p = 2 Phi(-1.697749) = 2 * 0.0447775 = 0.0895551
  const LogRankResult r = LogRankTest(Events({1, 2}), Events({3, 4}));
  EXPECT_NEAR(r.expected[0], 5.0 / 6.0, 1e-15);
  EXPECT_NEAR(r.variance, 17.0 / 36.0, 1e-15);
  EXPECT_NEAR(r.chi2, 49.0 / 17.0, 1e-13);
  EXPECT_NEAR(r.p_value, 0.0895551, 1e-7);
  // identical samples: O = E, chi2 = 0, p = 1
  const LogRankResult same = LogRankTest(kSixMp, kSixMp);
  EXPECT_NEAR(same.chi2, 0.0, 1e-15);
  EXPECT_NEAR(same.p_value, 1.0, 1e-15);
  // no events at all, or one group empty: V = 0, no test
  const std::vector<Obs> censored = {{5, false}, {6, false}};
  EXPECT_TRUE(std::isnan(LogRankTest(censored, censored).p_value));
  const std::vector<Obs> none;
  EXPECT_TRUE(std::isnan(LogRankTest(kSixMp, none).chi2));
}

}  // namespace
}  // namespace cb::stats
