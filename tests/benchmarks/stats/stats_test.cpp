// Tests of cb::stats against published table values and examples worked by hand below.

#include "benchmarks/stats/stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace cb::stats {
namespace {

// Thesis Table 3.1, RNI to 50 % global flatness, 8 experiments.
const std::vector<double> kClusteringGlobal = {27, 8, 7, 13, 10, 13, 7, 8};
const std::vector<double> kGeometryGlobal = {11, 6, 6, 14, 10, 15, 5, 5};

TEST(StatsTest, MeanSdMedianReproduceThesisTable31) {
  // clustering: sum 93, mean 11.625; squared deviations sum to 311.875, / 7 = 44.554, sqrt 6.675
  EXPECT_DOUBLE_EQ(Mean(kClusteringGlobal), 11.625);
  EXPECT_NEAR(SampleSd(kClusteringGlobal), 6.675, 5e-4);
  // sorted 7 7 8 8 10 13 13 27: median (8 + 10) / 2
  EXPECT_DOUBLE_EQ(Median(kClusteringGlobal), 9.0);
  // geometry: mean 9, squared deviations 4+9+9+25+1+36+16+16 = 116, / 7 -> sqrt 4.0708
  EXPECT_DOUBLE_EQ(Mean(kGeometryGlobal), 9.0);
  EXPECT_NEAR(SampleSd(kGeometryGlobal), std::sqrt(116.0 / 7.0), 1e-12);
  EXPECT_NEAR(SampleSd(kGeometryGlobal), 4.071, 5e-4);
  EXPECT_DOUBLE_EQ(Median(std::vector<double>{3, 1, 2}), 2.0);
}

TEST(StatsTest, EmptyAndTinySamplesGiveNaN) {
  const std::vector<double> none;
  const std::vector<double> one = {4.0};
  EXPECT_TRUE(std::isnan(Mean(none)));
  EXPECT_TRUE(std::isnan(Median(none)));
  EXPECT_TRUE(std::isnan(SampleSd(one)));
  EXPECT_DOUBLE_EQ(Mean(one), 4.0);
  const Summary s = Summarize(one);
  EXPECT_EQ(s.n, 1);
  EXPECT_TRUE(std::isnan(s.ci_low));
  EXPECT_TRUE(std::isnan(s.ci_high));
}

TEST(StatsTest, IncompleteBetaClosedForms) {
  // I_x(1, 1) = x; I_x(a, 1) = x^a; I_x(1, b) = 1 - (1 - x)^b; I_0.5(a, a) = 1/2
  for (double x : {0.0, 0.1, 0.37, 0.5, 0.9, 1.0}) {
    EXPECT_NEAR(RegularizedIncompleteBeta(1, 1, x), x, 1e-13);
    EXPECT_NEAR(RegularizedIncompleteBeta(3.5, 1, x), std::pow(x, 3.5), 1e-13);
    EXPECT_NEAR(RegularizedIncompleteBeta(1, 4, x), 1 - std::pow(1 - x, 4), 1e-13);
  }
  EXPECT_NEAR(RegularizedIncompleteBeta(7.5, 7.5, 0.5), 0.5, 1e-13);
  EXPECT_NEAR(RegularizedIncompleteBeta(200, 200, 0.5), 0.5, 1e-12);
  EXPECT_TRUE(std::isnan(RegularizedIncompleteBeta(-1, 1, 0.5)));
  EXPECT_TRUE(std::isnan(RegularizedIncompleteBeta(1, 1, 1.5)));
}

TEST(StatsTest, StudentTQuantilesMatchTables) {
  // two-sided 95 % critical values from standard t tables (4 decimals)
  EXPECT_NEAR(StudentTQuantile(0.975, 7), 2.3646, 5e-5);
  EXPECT_NEAR(StudentTQuantile(0.975, 63), 1.9983, 5e-5);
  EXPECT_NEAR(StudentTQuantile(0.975, 1), 12.7062, 5e-5);
  EXPECT_NEAR(StudentTQuantile(0.975, 30), 2.0423, 5e-5);
  EXPECT_NEAR(StudentTQuantile(0.95, 10), 1.8125, 5e-5);
  EXPECT_NEAR(StudentTQuantile(0.995, 10), 3.1693, 5e-5);
  // dof = 1 is the Cauchy law: quantile tan(pi (p - 1/2)), exact
  EXPECT_NEAR(StudentTQuantile(0.9, 1), std::tan(M_PI * 0.4), 1e-9);
  // symmetry, median, and a large dof approaching the normal 1.959964
  EXPECT_NEAR(StudentTQuantile(0.025, 7), -StudentTQuantile(0.975, 7), 1e-12);
  EXPECT_DOUBLE_EQ(StudentTQuantile(0.5, 5), 0.0);
  EXPECT_NEAR(StudentTQuantile(0.975, 1e6), 1.959964, 1e-5);
  EXPECT_TRUE(std::isnan(StudentTQuantile(1.0, 5)));
  EXPECT_TRUE(std::isnan(StudentTQuantile(0.5, 0)));
  // the CDF inverts the quantile
  EXPECT_NEAR(StudentTCdf(StudentTQuantile(0.8, 3.5), 3.5), 0.8, 1e-12);
}

TEST(StatsTest, ConfidenceIntervalOfThesisGeometryRni) {
  // n = 8, mean 9, sd sqrt(116/7): half width = t_{0.975,7} sd / sqrt(8) = 2.3646 * 1.43925 = 3.403
  const Summary s = Summarize(kGeometryGlobal);
  EXPECT_EQ(s.n, 8);
  EXPECT_NEAR(s.ci_high - s.mean, 3.4033, 2e-4);
  EXPECT_NEAR(s.mean - s.ci_low, 3.4033, 2e-4);
  EXPECT_DOUBLE_EQ(s.median, 8.0);
}

TEST(StatsTest, WilcoxonExactHollanderWolfeDepressionData) {
  // Hollander & Wolfe (1973), p. 29: Hamilton depression scale before (x) and after (y).
  const std::vector<double> x = {1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30};
  const std::vector<double> y = {0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29};
  // d = 0.952 -0.147 1.022 0.43 0.62 0.59 0.49 -0.08 0.01
  // |d| ranks: 0.01->1 0.08->2 0.147->3 0.43->4 0.49->5 0.59->6 0.62->7 0.952->8 1.022->9
  // W- = 2 + 3 = 5, W+ = 45 - 5 = 40. Subsets of {1..9} with sum <= 5: {} {1} {2} {3} {1,2}
  // {4} {1,3} {5} {1,4} {2,3} = 10, so p = 2 * 10 / 2^9 = 0.0390625 (R: V = 40, one-sided 0.01953)
  const WilcoxonResult r = WilcoxonSignedRank(x, y);
  EXPECT_EQ(r.n, 9);
  EXPECT_EQ(r.n_zeros, 0);
  EXPECT_FALSE(r.has_ties);
  EXPECT_TRUE(r.exact);
  EXPECT_DOUBLE_EQ(r.w_plus, 40);
  EXPECT_DOUBLE_EQ(r.w_minus, 5);
  EXPECT_DOUBLE_EQ(r.p_value, 20.0 / 512.0);
  EXPECT_EQ(r.Describe(), "n = 9, W+ = 40, W- = 5, p = 0.03906 (exact)");
}

TEST(StatsTest, WilcoxonExactSmallCases) {
  // n = 5, all positive: only the empty subset has sum 0, p = 2 / 32 (the smallest possible)
  const std::vector<double> a = {1, 2, 3, 4, 5};
  const std::vector<double> zero(5, 0.0);
  EXPECT_DOUBLE_EQ(WilcoxonSignedRank(a, zero).p_value, 0.0625);
  // d = 1 -2 3 -4: W+ = 4, W- = 6; subsets of {1..4} with sum <= 4: {} 1 2 3 12 4 13 = 7,
  // p = 2 * 7 / 16 = 0.875
  const std::vector<double> b = {1, -2, 3, -4};
  const std::vector<double> zero4(4, 0.0);
  const WilcoxonResult r = WilcoxonSignedRank(b, zero4);
  EXPECT_DOUBLE_EQ(r.w_plus, 4);
  EXPECT_DOUBLE_EQ(r.p_value, 0.875);
  // swapping the samples swaps W+ and W- and keeps p
  const WilcoxonResult s = WilcoxonSignedRank(zero4, b);
  EXPECT_DOUBLE_EQ(s.w_plus, 6);
  EXPECT_DOUBLE_EQ(s.p_value, 0.875);
  // d = 1 -2 -3 4: W+ = W- = 5 = n(n+1)/4, P(W <= 5) = 10/16, so 2 P > 1 is capped at 1
  const std::vector<double> c = {1, -2, -3, 4};
  EXPECT_DOUBLE_EQ(WilcoxonSignedRank(c, zero4).p_value, 1.0);
}

TEST(StatsTest, WilcoxonNormalApproximationWithZerosAndTies) {
  // d = 0 2 -2 3 3 3 -1 4 5 0 6 7. Zeros dropped: n = 10.
  // |d| sorted: 1(-) 2 2(-) 3 3 3 4 5 6 7 -> ranks 1, 2.5 2.5, 5 5 5, 7, 8, 9, 10
  // W- = 1 + 2.5 = 3.5, W+ = 55 - 3.5 = 51.5. Ties -> normal approximation:
  // mu = 10 * 11 / 4 = 27.5; sigma^2 = 10 * 11 * 21 / 24 - ((2^3 - 2) + (3^3 - 3)) / 48
  //      = 96.25 - 0.625 = 95.625; z = (51.5 - 27.5 - 0.5) / sqrt(95.625) = 2.40315
  // p = 2 (1 - Phi(2.40315)) = 0.01626 (normal table: 1 - Phi(2.40) = .00820, (2.41) = .00798)
  const std::vector<double> d = {0, 2, -2, 3, 3, 3, -1, 4, 5, 0, 6, 7};
  const std::vector<double> zero(d.size(), 0.0);
  const WilcoxonResult r = WilcoxonSignedRank(d, zero);
  EXPECT_EQ(r.n_pairs, 12);
  EXPECT_EQ(r.n_zeros, 2);
  EXPECT_EQ(r.n, 10);
  EXPECT_TRUE(r.has_ties);
  EXPECT_FALSE(r.exact);
  EXPECT_DOUBLE_EQ(r.w_plus, 51.5);
  EXPECT_DOUBLE_EQ(r.w_minus, 3.5);
  EXPECT_NEAR(r.z, 23.5 / std::sqrt(95.625), 1e-12);
  EXPECT_NEAR(r.p_value, 0.01626, 5e-5);
}

TEST(StatsTest, WilcoxonLargeSampleUsesNormalApproximation) {
  // d = 1..30 all positive, no ties, n = 30 > 25: mu = 232.5, sigma^2 = 30*31*61/24 = 2363.75,
  // z = (465 - 232.5 - 0.5) / 48.6184 = 4.7718, p = 2 Phi(-4.7718) ~ 1.83e-6
  std::vector<double> d;
  for (int i = 1; i <= 30; ++i) d.push_back(i);
  const std::vector<double> zero(d.size(), 0.0);
  const WilcoxonResult r = WilcoxonSignedRank(d, zero);
  EXPECT_FALSE(r.exact);
  EXPECT_NEAR(r.z, 232.0 / std::sqrt(2363.75), 1e-12);
  EXPECT_NEAR(r.p_value, 1.83e-6, 0.02e-6);
  // the same n = 25 sample is still exact: p = 2 / 2^25
  d.resize(25);
  const std::vector<double> zero25(25, 0.0);
  const WilcoxonResult e = WilcoxonSignedRank(d, zero25);
  EXPECT_TRUE(e.exact);
  EXPECT_DOUBLE_EQ(e.p_value, 2.0 / 33554432.0);
}

TEST(StatsTest, WilcoxonDegenerateInputs) {
  const std::vector<double> a = {1, 2, 3};
  const std::vector<double> b = {1, 2};
  EXPECT_TRUE(std::isnan(WilcoxonSignedRank(a, b).p_value));  // unequal sizes
  const WilcoxonResult same = WilcoxonSignedRank(a, a);       // all zeros
  EXPECT_EQ(same.n, 0);
  EXPECT_EQ(same.n_zeros, 3);
  EXPECT_TRUE(std::isnan(same.p_value));
  EXPECT_EQ(same.Describe(), "n = 0 (of 3 pairs): no test");
  // a NaN in either sample drops that pair
  const std::vector<double> c = {1, NAN, 3, 4, 5, 6};
  const std::vector<double> z6(6, 0.0);
  EXPECT_EQ(WilcoxonSignedRank(c, z6).n, 5);
  WilcoxonOptions bad;
  bad.max_exact_n = 100;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_EQ(why, "max_exact_n must be in [0, 62], got 100");
}

}  // namespace
}  // namespace cb::stats
