#pragma once
// cb::stats: the statistics the benchmark reports need (thesis 3.7.3 reports means and sample
// SDs over 8 experiments; for larger suites we add 95 % Student t intervals and a paired
// Wilcoxon signed-rank test between methods). Pure functions, no state, deterministic.
//
// Empty or too-small inputs give NaN (never a throw): a report prints "n/a" for them.

#include <span>
#include <string>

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

}  // namespace cb::stats
