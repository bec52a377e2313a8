#pragma once
// cb::stats: the statistics the benchmark reports need (thesis 3.7.3 reports means and sample
// SDs over 8 experiments; for larger suites we add 95 % Student t intervals and a paired
// Wilcoxon signed-rank test between methods, Wilson intervals of success rates, McNemar's test
// of paired reached / not reached outcomes and a seeded bootstrap interval of the mean).
// Pure functions, no state, deterministic (the bootstrap too: its seed is an explicit option).
// Censoring-aware statistics of time-to-event figures (Kaplan-Meier, log-rank) are in
// benchmarks/stats/survival.h.
//
// Empty or too-small inputs give NaN (never a throw): a report prints "n/a" for them.

#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <vector>

namespace cb::stats {

/// Arithmetic mean; NaN for an empty sample.
double Mean(std::span<const double> values);

/// Sample standard deviation (divisor n - 1, as the thesis's Tables 3.1 and 3.2); NaN for n < 2.
double SampleSd(std::span<const double> values);

/// Median (mean of the two middle values for even n); NaN for an empty sample.
double Median(std::span<const double> values);

/// Regularized incomplete beta function I_x(a, b) for a, b > 0 and x in [0, 1], evaluated by
/// its continued fraction (modified Lentz). NaN for arguments outside that domain.
double RegularizedIncompleteBeta(double a, double b, double x);

/// Cumulative distribution P(T <= t) of Student's t with `dof` > 0 degrees of freedom,
/// through I_x(dof/2, 1/2) with x = dof / (dof + t^2).
double StudentTCdf(double t, double dof);

/// Quantile of Student's t: the t with StudentTCdf(t, dof) = p, for p in (0, 1), found by
/// bisection on the CDF (to ~1e-12 relative). NaN outside the domain.
double StudentTQuantile(double p, double dof);

/// Standard normal CDF Phi(z).
double NormalCdf(double z);

/// Quantile of the standard normal: the z with NormalCdf(z) = p, for p in (0, 1), found by
/// bisection on the CDF (to ~1e-15 relative; the lower tail is solved directly so that small p
/// keep their precision). NaN outside the domain.
double NormalQuantile(double p);

/// Descriptive summary of one sample, with a two-sided confidence interval of the mean.
struct Summary {
  int n = 0;               ///< sample size
  double mean = 0;         ///< arithmetic mean (NaN when n = 0)
  double sd = 0;           ///< sample SD, n - 1 (NaN when n < 2)
  double median = 0;       ///< median (NaN when n = 0)
  double ci_level = 0.95;  ///< confidence level of [ci_low, ci_high]
  double ci_low = 0;       ///< mean - t_{(1+level)/2, n-1} sd / sqrt(n) (NaN when n < 2)
  double ci_high = 0;      ///< mean + t_{(1+level)/2, n-1} sd / sqrt(n) (NaN when n < 2)
};

/// Mean, SD, median and the Student t confidence interval of the mean at `ci_level`
/// (in (0, 1), default 95 %).
Summary Summarize(std::span<const double> values, double ci_level = 0.95);

/// Result of a paired, two-sided Wilcoxon signed-rank test.
struct WilcoxonResult {
  int n_pairs = 0;        ///< pairs given
  int n_zeros = 0;        ///< pairs with x == y, dropped (Wilcoxon's original treatment)
  int n = 0;              ///< pairs used: n_pairs - n_zeros
  bool has_ties = false;  ///< some non-zero |x - y| are equal (they get average ranks)
  double w_plus = 0;      ///< sum of ranks of positive differences x - y
  double w_minus = 0;     ///< sum of ranks of negative differences
  bool exact = false;     ///< p from the exact null distribution (n <= 25, no ties)
  double z = 0;           ///< normal-approximation z (continuity corrected); 0 when exact
  double p_value = 0;     ///< two-sided p; NaN when n = 0
  /// One line such as "n = 8, W+ = 30, W- = 6, p = 0.1484 (exact)".
  std::string Describe() const;
};

/// Options of WilcoxonSignedRank.
struct WilcoxonOptions {
  /// Largest n (after dropping zeros) that uses the exact distribution when there are no ties;
  /// 25 is where the usual tables stop and the normal approximation is already close.
  int max_exact_n = 25;
  /// Continuity correction of 0.5 in the normal approximation (R's wilcox.test default).
  bool continuity_correction = true;
  /// True when the options make sense; otherwise false with the reason in *why.
  bool IsValid(std::string* why) const;
};

/// Paired two-sided Wilcoxon signed-rank test of x against y (differences d = x - y; x and y
/// must have equal sizes, otherwise the result has n_pairs = 0 and p = NaN).
/// Zeros are dropped (Wilcoxon 1945); |d| are ranked with average ranks for ties. For n <= 25
/// without ties p = min(1, 2 P(W <= min(W+, W-))) from the exact distribution (subset-sum
/// counts of 1..n over 2^n). Otherwise z = (W+ - n(n+1)/4 - 0.5 sgn) / sigma with
/// sigma^2 = n(n+1)(2n+1)/24 - sum(t^3 - t)/48 over tie groups of size t, and p = 2 Phi(-|z|).
WilcoxonResult WilcoxonSignedRank(std::span<const double> x, std::span<const double> y,
                                  const WilcoxonOptions& options = {});

/// A binomial proportion (e.g. the fraction of trials that reached a flatness level) with a
/// two-sided confidence interval.
struct ProportionInterval {
  int successes = 0;    ///< successes given
  int n = 0;            ///< trials given
  double level = 0.95;  ///< confidence level of [low, high]
  double rate = 0;      ///< successes / n (NaN when invalid)
  double low = 0;       ///< lower bound (NaN when invalid)
  double high = 0;      ///< upper bound (NaN when invalid)
};

/// Wilson score interval (Wilson 1927, "Probable inference, the law of succession, and
/// statistical inference", JASA 22:209; recommended over the Wald interval by Brown, Cai &
/// DasGupta 2001, Stat. Sci. 16:101). With p = x / n and z = Phi^-1((1 + level) / 2):
///   centre = (p + z^2 / (2n)) / (1 + z^2 / n),
///   half   = z / (1 + z^2 / n) * sqrt(p (1 - p) / n + z^2 / (4 n^2)),
/// [low, high] = centre -/+ half, with low = 0 exactly for x = 0 and high = 1 for x = n.
/// All of rate, low, high are NaN for n <= 0, x outside [0, n] or level outside (0, 1).
ProportionInterval WilsonInterval(int successes, int n, double level = 0.95);

/// McNemar's test of paired binary outcomes (method A and method B on the same states).
struct McNemarResult {
  int n_pairs = 0;     ///< pairs given
  int both = 0;        ///< pairs where both reached (only counted by the paired overload)
  int a_only = 0;      ///< b: A reached, B did not
  int b_only = 0;      ///< c: B reached, A did not
  int neither = 0;     ///< neither reached (only counted by the paired overload)
  double p_value = 0;  ///< exact two-sided p; NaN for invalid input
  /// One line such as "b = 1 (A only), c = 9 (B only), p = 0.02148 (exact)".
  std::string Describe() const;
};

/// Exact (binomial) two-sided McNemar test (McNemar 1947, Psychometrika 12:153; exact form
/// as in Agresti 2013, Categorical Data Analysis, 3rd ed., ch. 11): only the discordant
/// pairs inform, and under H0 b ~ Bin(b + c, 1/2), so
///   p = min(1, 2 P(X <= min(b, c))),  X ~ Bin(b + c, 1/2),
/// with P(X <= k) = I_{1/2}(m - k, k + 1) for m = b + c; p = 1 when b + c = 0 (no evidence).
/// NaN p for negative counts.
McNemarResult McNemarExact(int a_only, int b_only);

/// The same test from the paired outcomes (a[i], b[i] = whether A, B reached on state i);
/// NaN p when the sizes differ.
McNemarResult McNemarExact(const std::vector<bool>& a_reached, const std::vector<bool>& b_reached);

/// A uniform integer in [0, n) for n >= 1 from one engine, by rejection (the method of OpenBSD's
/// arc4random_uniform: draws below 2^64 mod n are redrawn, so r mod n is exactly uniform). Unlike
/// std::uniform_int_distribution, whose algorithm the standard leaves to the implementation,
/// the sequence depends only on the engine, which [rand.eng.mers] specifies bit for bit.
/// Returns 0 for n = 0.
std::uint64_t UniformIndex(std::mt19937_64& engine, std::uint64_t n);

/// Options of BootstrapMeanInterval.
struct BootstrapOptions {
  int resamples = 10000;  ///< B, the number of resamples
  /// Seed of std::mt19937_64; default its standard default_seed, so that a report states it.
  std::uint64_t seed = 5489u;
  double level = 0.95;  ///< confidence level of [low, high]
  /// True when the options make sense; otherwise false with the reason in *why.
  bool IsValid(std::string* why) const;
};

/// A bootstrap confidence interval of the mean.
struct BootstrapInterval {
  int n = 0;               ///< sample size
  int resamples = 0;       ///< B used
  std::uint64_t seed = 0;  ///< seed used
  double level = 0.95;     ///< confidence level
  double mean = 0;         ///< sample mean (NaN when n = 0)
  double low = 0;          ///< percentile (1 - level) / 2 of the resampled means
  double high = 0;         ///< percentile (1 + level) / 2 of the resampled means
};

/// Percentile bootstrap interval of the mean (Efron & Tibshirani 1993, An Introduction to the
/// Bootstrap, ch. 13): B resamples of size n drawn with replacement by UniformIndex from one
/// std::mt19937_64 seeded with options.seed (the n indices of resample 1, then of resample 2,
/// ...); each resample's mean is summed in draw order. [low, high] are the (1 -/+ level) / 2
/// quantiles of the B means, by linear interpolation between order statistics (Hyndman & Fan
/// 1996 type 7, R's quantile default): with h = (B - 1) q, x_(floor h) + frac(h) (x_(floor h + 1)
/// - x_(floor h)) (0-based). Bit-for-bit reproducible for a given seed. low and high are NaN
/// for n < 2, any non-finite value or invalid options (mean stays the sample mean).
BootstrapInterval BootstrapMeanInterval(std::span<const double> values,
                                        const BootstrapOptions& options = {});

}  // namespace cb::stats
