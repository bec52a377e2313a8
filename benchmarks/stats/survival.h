#pragma once
// Censoring-aware statistics of time-to-event figures. The required number of iterations (RNI)
// to reach a flatness level is one: a trial that stops (action cap or another halt) before
// reaching the level is right-censored at its last observed iteration, and dropping it or
// counting it as the cap biases means and medians. These functions estimate the distribution
// of the time to the event with the Kaplan-Meier estimator and compare two methods with the
// log-rank test. Same rules as the rest of cb::stats: pure, deterministic, NaN (never a throw)
// for empty or too-small inputs.
//
// General references: Klein & Moeschberger (2003), Survival Analysis, 2nd ed., Springer;
// Collett (2015), Modelling Survival Data in Medical Research, 3rd ed., CRC. The conventions
// follow R's survival package (Therneau), so that results can be checked against it.

#include <span>
#include <string>
#include <vector>

namespace cb::stats {

/// One right-censored observation.
struct SurvivalObservation {
  double time = 0;     ///< time of the event or of the censoring (finite, >= 0), e.g. iterations
  bool event = false;  ///< true: the event (level reached) at `time`; false: censored at `time`
};

/// One step of a Kaplan-Meier curve, at a distinct event time t_j.
struct KaplanMeierStep {
  double time = 0;  ///< t_j
  int at_risk = 0;  ///< n_j: observations with time >= t_j (censored at t_j included)
  int events = 0;   ///< d_j: events at t_j
  /// c_j: censored in [t_j, t_{j+1}) (at t_j itself too), so that n_{j+1} = n_j - d_j - c_j.
  int censored = 0;
  double survival = 0;  ///< S(t_j) = prod_{i <= j} (1 - d_i / n_i)
  /// Greenwood's variance S(t_j)^2 sum_{i <= j} d_i / (n_i (n_i - d_i)); 0 where S = 0.
  double variance = 0;
  double ci_low = 0;   ///< pointwise log(-log) confidence bound (see KaplanMeier)
  double ci_high = 0;  ///< pointwise log(-log) confidence bound
};

/// Censoring times of a curve (the tick marks of a plot).
struct CensorMark {
  double time = 0;      ///< a distinct censoring time
  int count = 0;        ///< observations censored at `time`
  double survival = 0;  ///< S(time), the height of the mark
};

/// A Kaplan-Meier estimate of S(t) = P(T > t).
struct KaplanMeierCurve {
  int n = 0;                            ///< observations used
  int n_invalid = 0;                    ///< observations dropped (time negative, infinite or NaN)
  int n_events = 0;                     ///< events among the n
  int censored_before_first_event = 0;  ///< c_0: censored before t_1 (all of them if no event)
  double max_time = 0;     ///< the largest observed time (end of follow-up); NaN when n = 0
  double ci_level = 0.95;  ///< level of the pointwise bands
  std::vector<KaplanMeierStep> steps;    ///< one per distinct event time, ascending
  std::vector<CensorMark> censor_marks;  ///< one per distinct censoring time, ascending
  /// S(t) of the right-continuous step function: 1 before t_1, S(t_j) on [t_j, t_{j+1}).
  /// NaN when n = 0 or t is NaN, and beyond max_time unless the curve has reached 0 (the
  /// estimate is not defined past the last observation).
  double SurvivalAt(double t) const;
};

/// Kaplan-Meier product-limit estimate (Kaplan & Meier 1958, JASA 53:457):
///   S(t) = prod_{t_j <= t} (1 - d_j / n_j)
/// over the distinct event times t_j, with n_j the number still at risk just before t_j; an
/// observation censored at an event time is at risk at it (censoring is taken to happen just
/// after the events, the usual convention). Greenwood's (1926) variance
///   Var S(t_j) = S(t_j)^2 sum_{i <= j} d_i / (n_i (n_i - d_i)),
/// and pointwise bands on the log(-log) scale (Kalbfleisch & Prentice 1980; R survfit's
/// conf.type = "log-log"): with sigma_j^2 = sum_{i <= j} d_i / (n_i (n_i - d_i)) (the variance
/// of log S) and z = Phi^-1((1 + ci_level) / 2),
///   [S^{exp(+z sigma_j / |log S|)}, S^{exp(-z sigma_j / |log S|)}],
/// which stays inside [0, 1]. Where S reaches 0 (n_j = d_j) the variance is 0 and the band is
/// [0, 0] (R reports NA there). Invalid observations are dropped and counted in n_invalid;
/// ci_level outside (0, 1) gives NaN bands.
KaplanMeierCurve KaplanMeier(std::span<const SurvivalObservation> observations,
                             double ci_level = 0.95);

/// A quantile of the time-to-event distribution with its confidence interval.
struct SurvivalQuantile {
  double probability = 0.5;  ///< p: the time by which a fraction p had the event (S = 1 - p)
  double ci_level = 0.95;    ///< level of [ci_low, ci_high] (the curve's band level)
  double time = 0;           ///< the quantile; NaN = not reached (or invalid input)
  double ci_low = 0;         ///< lower confidence limit; NaN = not reached
  double ci_high = 0;        ///< upper confidence limit; NaN = not reached (usual with censoring)
  /// One line such as "23 (95 % CI 13 to NR)", with "NR" for not reached.
  std::string Describe() const;
};

/// Quantile p in (0, 1) of a Kaplan-Meier curve: the first event time at which S(t) <= 1 - p;
/// where S equals 1 - p exactly (within 1.5e-8) on a flat stretch, the midpoint between that
/// time and the next event time (R's quantile.survfit rule, which gives the usual sample median
/// without censoring). The confidence interval of Brookmeyer & Crowley (1982, Biometrics
/// 38:29) is the set of t whose pointwise band contains 1 - p: the lower limit is where the
/// lower band first drops to 1 - p, the upper limit where the upper band does (same rule).
/// NaN for an empty curve or p outside (0, 1).
SurvivalQuantile KaplanMeierQuantile(const KaplanMeierCurve& curve, double probability);

/// KaplanMeierQuantile(curve, 0.5): the median time to the event.
SurvivalQuantile KaplanMeierMedian(const KaplanMeierCurve& curve);

/// Restricted mean survival time with its standard error and a normal confidence interval.
struct RestrictedMean {
  double tau = 0;          ///< horizon
  double ci_level = 0.95;  ///< level of [ci_low, ci_high]
  double rmst = 0;         ///< integral_0^tau S(t) dt (NaN for an empty curve or tau < 0)
  double std_err = 0;      ///< its standard error
  double ci_low = 0;       ///< rmst - z std_err
  double ci_high = 0;      ///< rmst + z std_err
  /// tau lies beyond the last observation while S > 0 there: S was held at its last value.
  bool extrapolated = false;
};

/// Restricted mean survival time to tau (Irwin 1949; Klein & Moeschberger 2003, sec. 4.5; as
/// R's survRM2::rmst2 and survival's print(fit, rmean = tau)): the area under the step curve,
///   mu(tau) = integral_0^tau S(t) dt = sum_{j >= 0, t_j <= tau} (min(t_{j+1}, tau) - t_j) S(t_j)
/// (t_0 = 0 with S = 1, and t_{J+1} = tau after the last event time t_J <= tau), with variance
///   Var mu(tau) = sum_{t_j <= tau} A_j^2 d_j / (n_j (n_j - d_j)),  A_j = integral_{t_j}^tau S,
/// (terms with n_j = d_j are 0: A_j = 0 there) and [mu -/+ z se], z = Phi^-1((1 + level) / 2).
/// Without censoring mu(tau) is the mean of min(T, tau) and the variance is that mean's plug-in
/// variance sum (x - mean)^2 / n^2. For tau beyond the last observation S is held at its last
/// value and `extrapolated` is set (when S > 0 there). NaN for an empty curve, tau < 0 or NaN.
RestrictedMean RestrictedMeanSurvival(const KaplanMeierCurve& curve, double tau,
                                      double ci_level = 0.95);

/// Result of a two-sample log-rank test.
struct LogRankResult {
  int n[2] = {0, 0};            ///< observations used per group (a, b)
  double observed[2] = {0, 0};  ///< O: events per group
  double expected[2] = {0, 0};  ///< E: events expected under H0 per group
  double variance = 0;          ///< V: hypergeometric variance of O_a - E_a
  double chi2 = 0;              ///< (O_a - E_a)^2 / V (NaN when V = 0)
  double p_value = 0;           ///< two-sided, chi-square with 1 dof (NaN when V = 0)
  /// One line such as "chi2 = 16.79, p = 4.169e-05 (O/E: a 9/19.25, b 21/10.75)".
  std::string Describe() const;
};

/// Log-rank (Mantel-Haenszel) test of equal time-to-event distributions in groups a and b
/// (Mantel 1966, Cancer Chemother. Rep. 50:163; Peto & Peto 1972, JRSS A 135:185; R's
/// survdiff with rho = 0). At each distinct event time t_j of the pooled sample, with n_j at
/// risk (n_aj in a) and d_j events (d_aj in a):
///   E_a = sum_j d_j n_aj / n_j,
///   V   = sum_j d_j (n_aj / n_j) (1 - n_aj / n_j) (n_j - d_j) / (n_j - 1)   (0 when n_j = 1),
///   chi2 = (O_a - E_a)^2 / V,  p = P(chi2_1 >= chi2) = 2 (1 - Phi(sqrt(chi2))).
/// Censored at t_j are at risk at t_j, as in KaplanMeier. Invalid observations are dropped.
LogRankResult LogRankTest(std::span<const SurvivalObservation> a,
                          std::span<const SurvivalObservation> b);

}  // namespace cb::stats
