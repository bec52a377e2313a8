// Tests of cb::stats against published table values and examples worked by hand below.

#include "benchmarks/stats/stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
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

TEST(StatsTest, NormalQuantileMatchesTables) {
  // Phi^-1 to 15 digits (Abramowitz & Stegun 26.2 tables; 1.959963984540054 is the 97.5 % point)
  EXPECT_NEAR(NormalQuantile(0.975), 1.959963984540054, 1e-14);
  EXPECT_NEAR(NormalQuantile(0.95), 1.6448536269514722, 1e-14);
  EXPECT_NEAR(NormalQuantile(0.025), -1.959963984540054, 1e-14);
  EXPECT_NEAR(NormalQuantile(0.995), 2.5758293035489004, 1e-14);
  EXPECT_DOUBLE_EQ(NormalQuantile(0.5), 0.0);
  // the far lower tail keeps its relative precision: Phi^-1(1e-10) = -6.361340902404056
  EXPECT_NEAR(NormalQuantile(1e-10), -6.361340902404056, 1e-12);
  for (double p : {1e-300, 1e-12, 0.001, 0.3, 0.7, 0.999}) {
    EXPECT_NEAR(NormalCdf(NormalQuantile(p)) / p, 1.0, 1e-12) << p;
  }
  EXPECT_TRUE(std::isnan(NormalQuantile(0.0)));
  EXPECT_TRUE(std::isnan(NormalQuantile(1.0)));
  EXPECT_TRUE(std::isnan(NormalQuantile(NAN)));
}

TEST(StatsTest, WilsonIntervalWorkedExamples) {
  // 8 / 10 at 95 %: z = 1.959964, z^2 = 3.841459, denom = 1 + z^2/10 = 1.3841459,
  // centre = (0.8 + 0.1920729) / 1.3841459 = 0.716740,
  // half = 1.959964 / 1.3841459 * sqrt(0.8 * 0.2 / 10 + 3.841459 / 400)
  //      = 1.416011 * sqrt(0.0256036) = 0.226577 -> [0.490163, 0.943317]
  const ProportionInterval w = WilsonInterval(8, 10);
  EXPECT_DOUBLE_EQ(w.rate, 0.8);
  EXPECT_NEAR(w.low, 0.4902, 5e-5);
  EXPECT_NEAR(w.high, 0.9433, 5e-5);
  EXPECT_NEAR(w.low, 0.490163, 1e-6);
  EXPECT_NEAR(w.high, 0.943317, 1e-6);
  // 0 / 10: centre = 0.1920729 / 1.3841459 = 0.138767 = half, so [0, 2 * 0.138767 = 0.277533]
  const ProportionInterval none = WilsonInterval(0, 10);
  EXPECT_EQ(none.low, 0.0);
  EXPECT_NEAR(none.high, 0.277533, 1e-6);
  // x = n mirrors x = 0: [1 - 0.277533, 1]
  const ProportionInterval all = WilsonInterval(10, 10);
  EXPECT_NEAR(all.low, 1.0 - 0.277533, 1e-6);
  EXPECT_EQ(all.high, 1.0);
  // 90 %: z = 1.644854, z^2 = 2.705543, denom = 1.2705543, centre = (0.8 + 0.1352771) /
  // 1.2705543 = 0.736117, half = 1.644854 / 1.2705543 * sqrt(0.016 + 0.0067639) = 0.195325
  const ProportionInterval w90 = WilsonInterval(8, 10, 0.90);
  EXPECT_NEAR(w90.low, 0.736117 - 0.195325, 2e-6);
  EXPECT_NEAR(w90.high, 0.736117 + 0.195325, 2e-6);
  // invalid input
  EXPECT_TRUE(std::isnan(WilsonInterval(0, 0).rate));
  EXPECT_TRUE(std::isnan(WilsonInterval(0, 0).low));
  EXPECT_TRUE(std::isnan(WilsonInterval(11, 10).high));
  EXPECT_TRUE(std::isnan(WilsonInterval(-1, 10).low));
  EXPECT_TRUE(std::isnan(WilsonInterval(5, 10, 1.0).low));
}

TEST(StatsTest, McNemarExactWorkedExamples) {
  // b = 1, c = 9: X ~ Bin(10, 1/2), P(X <= 1) = (C(10,0) + C(10,1)) / 2^10 = 11 / 1024,
  // p = 22 / 1024 = 0.021484375
  const McNemarResult r = McNemarExact(1, 9);
  EXPECT_NEAR(r.p_value, 22.0 / 1024.0, 1e-15);
  EXPECT_EQ(r.Describe(), "b = 1 (A only), c = 9 (B only), p = 0.02148 (exact)");
  EXPECT_NEAR(McNemarExact(9, 1).p_value, 22.0 / 1024.0, 1e-15);  // symmetric
  // b = 3, c = 0: P(X <= 0) = 1/8, p = 1/4
  EXPECT_NEAR(McNemarExact(3, 0).p_value, 0.25, 1e-15);
  // b = c = 5: P(X <= 5) = 638 / 1024 > 1/2, capped at 1
  EXPECT_DOUBLE_EQ(McNemarExact(5, 5).p_value, 1.0);
  // b = 2, c = 8: P(X <= 2) = (1 + 10 + 45) / 1024 = 56 / 1024, p = 0.109375
  EXPECT_NEAR(McNemarExact(2, 8).p_value, 112.0 / 1024.0, 1e-15);
  // no discordant pair: p = 1; negative counts: NaN
  EXPECT_DOUBLE_EQ(McNemarExact(0, 0).p_value, 1.0);
  EXPECT_TRUE(std::isnan(McNemarExact(-1, 3).p_value));
  // large m through I_x, no overflow of C(m, k): b = 0, c = 2000 gives 2^-1999, which
  // underflows to 0; 900 vs 1100 (z ~ -4.45) gives p ~ 1e-5, still > 0
  EXPECT_EQ(McNemarExact(0, 2000).p_value, 0.0);
  EXPECT_GT(McNemarExact(900, 1100).p_value, 0.0);
}

TEST(StatsTest, McNemarExactFromPairedOutcomes) {
  // states:  1 2 3 4 5 6 7 8 9 10 11 12
  // A:       y y n n n y n n y n  n  n
  // B:       y n y y y y y y y y  y  n
  // both = {1, 6, 9} = 3, A only = {2} = 1, B only = {3,4,5,7,8,10,11} = 7, neither = {12} = 1
  // P(X <= 1), X ~ Bin(8, 1/2) = 9 / 256, p = 18 / 256 = 0.0703125
  const std::vector<bool> a = {1, 1, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0};
  const std::vector<bool> b = {1, 0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 0};
  const McNemarResult r = McNemarExact(a, b);
  EXPECT_EQ(r.n_pairs, 12);
  EXPECT_EQ(r.both, 3);
  EXPECT_EQ(r.a_only, 1);
  EXPECT_EQ(r.b_only, 7);
  EXPECT_EQ(r.neither, 1);
  EXPECT_NEAR(r.p_value, 18.0 / 256.0, 1e-15);
  const std::vector<bool> shorter = {1, 0};
  EXPECT_TRUE(std::isnan(McNemarExact(a, shorter).p_value));
}

TEST(StatsTest, UniformIndexIsEngineDefinedAndInRange) {
  // The index sequence is a function of the engine's output only; these were produced by an
  // independent Python transcription of [rand.eng.mers] (mt19937_64, checked against the
  // standard's 10000th value 9981545732273789042) and the same rejection rule.
  std::mt19937_64 e8;
  const std::vector<std::uint64_t> want8 = {6, 4, 0, 2, 4, 6, 1, 6, 4, 2};
  for (std::uint64_t w : want8) EXPECT_EQ(UniformIndex(e8, 8), w);
  std::mt19937_64 e3;
  const std::vector<std::uint64_t> want3 = {1, 0, 2, 1, 2, 1, 1, 0, 0, 1};
  for (std::uint64_t w : want3) EXPECT_EQ(UniformIndex(e3, 3), w);
  // n = 2^63 + 1: nearly half the draws are rejected (2^64 mod n = 2^63 - 1); with seed 42 the
  // engine's 4th and 6th outputs are, so the 4th and 5th indices show the rejection
  std::mt19937_64 big(42);
  const std::uint64_t n = (std::uint64_t{1} << 63) + 1;
  const std::vector<std::uint64_t> want_big = {4706788815403344597u, 2564676540648719015u,
                                               4651257987612965641u, 7438999416573663572u,
                                               1375579315383837727u};
  for (std::uint64_t w : want_big) EXPECT_EQ(UniformIndex(big, n), w);
  std::mt19937_64 e;
  EXPECT_EQ(UniformIndex(e, 0), 0u);
  EXPECT_EQ(UniformIndex(e, 1), 0u);
  // all of [0, 7) appear and nothing else
  std::vector<int> seen(7, 0);
  for (int i = 0; i < 700; ++i) {
    const std::uint64_t k = UniformIndex(e, 7);
    ASSERT_LT(k, 7u);
    ++seen[k];
  }
  for (int c : seen) EXPECT_GT(c, 60);  // expected 100 each; 60 is > 4 SD below
}

TEST(StatsTest, BootstrapTinyCaseByHand) {
  // values {1, 2, 4}, seed 5489: the first 15 indices in [0, 3) are (UniformIndex test)
  // 1 0 2 | 1 2 1 | 1 0 0 | 1 0 0 | 1 1 2, so the B = 5 resample means are
  // 7/3, 8/3, 4/3, 4/3, 8/3; sorted 4/3 4/3 7/3 8/3 8/3. level 0.4 -> q = 0.3, 0.7:
  // h = 4 * 0.3 = 1.2 -> 4/3 + 0.2 (7/3 - 4/3) = 1.5333; h = 2.8 -> 7/3 + 0.8 (1/3) = 2.6
  const std::vector<double> x = {1, 2, 4};
  BootstrapOptions o;
  o.resamples = 5;
  o.level = 0.4;
  const BootstrapInterval r = BootstrapMeanInterval(x, o);
  EXPECT_EQ(r.n, 3);
  EXPECT_EQ(r.resamples, 5);
  EXPECT_EQ(r.seed, 5489u);
  EXPECT_DOUBLE_EQ(r.mean, 7.0 / 3.0);
  EXPECT_NEAR(r.low, 4.0 / 3.0 + 0.2, 1e-12);
  EXPECT_NEAR(r.high, 7.0 / 3.0 + 0.8 / 3.0, 1e-12);
}

TEST(StatsTest, BootstrapIsBitForBitReproducible) {
  // Golden values from the independent Python transcription (see UniformIndex test) of the
  // documented procedure, B = 10000; exact equality: the arithmetic is the same IEEE sequence.
  const std::vector<double> x = {1.3, 2.9, 4.1, 7.7, 0.2, 5.5, 3.3};
  const BootstrapInterval r = BootstrapMeanInterval(x);
  EXPECT_EQ(r.resamples, 10000);
  EXPECT_EQ(r.low, 1.9142857142857141);
  EXPECT_EQ(r.high, 5.371428571428572);
  BootstrapOptions o;
  o.seed = 2024;
  const BootstrapInterval s = BootstrapMeanInterval(x, o);
  EXPECT_EQ(s.low, 1.9000000000000001);
  EXPECT_EQ(s.high, 5.357499999999995);
  // the same call twice gives the same bits
  const BootstrapInterval again = BootstrapMeanInterval(x, o);
  EXPECT_EQ(again.low, s.low);
  EXPECT_EQ(again.high, s.high);
}

TEST(StatsTest, BootstrapOfZeroOneSampleFollowsTheBinomial) {
  // 10 zeros and 10 ones: a resample mean is Bin(20, 1/2) / 20. P(X <= 5) = 0.0207 and
  // P(X <= 6) = 0.0577, so of 10000 means ~207 are <= 0.25 and ~577 <= 0.3 (SD ~14, ~23): the
  // 2.5 % point (order statistics 249/250) is 0.3, and likewise the 97.5 % point is 0.7.
  std::vector<double> x(10, 0.0);
  x.insert(x.end(), 10, 1.0);
  const BootstrapInterval r = BootstrapMeanInterval(x);
  EXPECT_DOUBLE_EQ(r.mean, 0.5);
  EXPECT_DOUBLE_EQ(r.low, 0.3);
  EXPECT_DOUBLE_EQ(r.high, 0.7);
}

TEST(StatsTest, BootstrapDegenerateInputs) {
  const std::vector<double> one = {3.0};
  const BootstrapInterval r1 = BootstrapMeanInterval(one);
  EXPECT_DOUBLE_EQ(r1.mean, 3.0);
  EXPECT_TRUE(std::isnan(r1.low));
  EXPECT_TRUE(std::isnan(r1.high));
  const std::vector<double> none;
  EXPECT_TRUE(std::isnan(BootstrapMeanInterval(none).mean));
  const std::vector<double> with_nan = {1.0, NAN, 2.0};
  EXPECT_TRUE(std::isnan(BootstrapMeanInterval(with_nan).low));
  const std::vector<double> constant(6, 2.5);
  const BootstrapInterval c = BootstrapMeanInterval(constant);
  EXPECT_DOUBLE_EQ(c.low, 2.5);
  EXPECT_DOUBLE_EQ(c.high, 2.5);
  BootstrapOptions bad;
  bad.resamples = 0;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_EQ(why, "resamples must be >= 1, got 0");
  EXPECT_TRUE(std::isnan(BootstrapMeanInterval(constant, bad).low));
  bad.resamples = 10;
  bad.level = 1.0;
  EXPECT_FALSE(bad.IsValid(&why));
}

}  // namespace
}  // namespace cb::stats
