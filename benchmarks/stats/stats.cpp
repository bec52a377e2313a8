#include "benchmarks/stats/stats.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numeric>
#include <vector>

namespace cb::stats {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Continued fraction of I_x(a, b) (the even/odd terms d_{2m}, d_{2m+1} of the standard
// expansion), evaluated with the modified Lentz method. Converges fast for x < (a+1)/(a+b+2).
double BetaContinuedFraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300;  // keeps Lentz's ratios away from division by zero
  constexpr double kEps = 1e-15;    // relative change at which the fraction has converged
  constexpr int kMaxTerms = 10000;  // far above the few hundred terms needed for dof <= 1e6
  double c = 1.0;
  double d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::fabs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double f = d;
  for (int m = 1; m <= kMaxTerms; ++m) {
    const double two_m = 2.0 * m;
    // even term d_{2m}
    double num = m * (b - m) * x / ((a + two_m - 1.0) * (a + two_m));
    d = 1.0 + num * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + num / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    f *= d * c;
    // odd term d_{2m+1}
    num = -(a + m) * (a + b + m) * x / ((a + two_m) * (a + two_m + 1.0));
    d = 1.0 + num * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + num / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    f *= delta;
    if (std::fabs(delta - 1.0) < kEps) break;
  }
  return f;
}

}  // namespace

double Mean(std::span<const double> values) {
  if (values.empty()) return kNaN;
  double sum = 0.0;
  for (double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

double SampleSd(std::span<const double> values) {
  if (values.size() < 2) return kNaN;
  const double mean = Mean(values);
  double ss = 0.0;
  for (double v : values) ss += (v - mean) * (v - mean);
  return std::sqrt(ss / static_cast<double>(values.size() - 1));
}

double Median(std::span<const double> values) {
  if (values.empty()) return kNaN;
  std::vector<double> sorted(values.begin(), values.end());
  std::sort(sorted.begin(), sorted.end());
  const size_t n = sorted.size();
  return n % 2 == 1 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
}

double RegularizedIncompleteBeta(double a, double b, double x) {
  if (!(a > 0.0) || !(b > 0.0) || !(x >= 0.0) || !(x <= 1.0)) return kNaN;
  if (x == 0.0) return 0.0;
  if (x == 1.0) return 1.0;
  // prefactor x^a (1-x)^b / B(a, b), in logs to survive large a, b
  const double log_front =
      std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  const double front = std::exp(log_front);
  // use the symmetry I_x(a,b) = 1 - I_{1-x}(b,a) where the fraction converges slowly
  if (x < (a + 1.0) / (a + b + 2.0)) return front * BetaContinuedFraction(a, b, x) / a;
  return 1.0 - front * BetaContinuedFraction(b, a, 1.0 - x) / b;
}

double StudentTCdf(double t, double dof) {
  if (!(dof > 0.0) || std::isnan(t)) return kNaN;
  if (std::isinf(t)) return t > 0 ? 1.0 : 0.0;
  const double x = dof / (dof + t * t);
  const double tail = 0.5 * RegularizedIncompleteBeta(0.5 * dof, 0.5, x);  // P(T > |t|)
  return t > 0.0 ? 1.0 - tail : tail;
}

double StudentTQuantile(double p, double dof) {
  if (!(p > 0.0) || !(p < 1.0) || !(dof > 0.0)) return kNaN;
  if (p == 0.5) return 0.0;
  if (p < 0.5) return -StudentTQuantile(1.0 - p, dof);
  // bracket [0, hi] with CDF(hi) >= p, then halve it; the CDF is monotone in t
  double lo = 0.0;
  double hi = 1.0;
  while (StudentTCdf(hi, dof) < p) {
    lo = hi;
    hi *= 2.0;
    if (hi > 1e300) return std::numeric_limits<double>::infinity();
  }
  for (int i = 0; i < 200 && hi - lo > 1e-13 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (StudentTCdf(mid, dof) < p) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

double NormalCdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

Summary Summarize(std::span<const double> values, double ci_level) {
  Summary s;
  s.n = static_cast<int>(values.size());
  s.mean = Mean(values);
  s.sd = SampleSd(values);
  s.median = Median(values);
  s.ci_level = ci_level;
  s.ci_low = s.ci_high = kNaN;
  if (s.n >= 2 && ci_level > 0.0 && ci_level < 1.0) {
    const double t = StudentTQuantile(0.5 * (1.0 + ci_level), s.n - 1.0);
    const double half = t * s.sd / std::sqrt(static_cast<double>(s.n));
    s.ci_low = s.mean - half;
    s.ci_high = s.mean + half;
  }
  return s;
}

bool WilcoxonOptions::IsValid(std::string* why) const {
  // 2^62 subsets still fit the uint64 counts of the exact distribution
  if (max_exact_n < 0 || max_exact_n > 62) {
    if (why) *why = "max_exact_n must be in [0, 62], got " + std::to_string(max_exact_n);
    return false;
  }
  return true;
}

std::string WilcoxonResult::Describe() const {
  char buf[160];
  if (n == 0) {
    std::snprintf(buf, sizeof(buf), "n = 0 (of %d pairs): no test", n_pairs);
  } else if (exact) {
    std::snprintf(buf, sizeof(buf), "n = %d, W+ = %g, W- = %g, p = %.4g (exact)", n, w_plus,
                  w_minus, p_value);
  } else {
    std::snprintf(buf, sizeof(buf), "n = %d, W+ = %g, W- = %g, z = %.3f, p = %.4g (normal)", n,
                  w_plus, w_minus, z, p_value);
  }
  return buf;
}

WilcoxonResult WilcoxonSignedRank(std::span<const double> x, std::span<const double> y,
                                  const WilcoxonOptions& options) {
  WilcoxonResult r;
  r.p_value = kNaN;
  if (x.size() != y.size() || !options.IsValid(nullptr)) return r;
  r.n_pairs = static_cast<int>(x.size());

  std::vector<double> d;
  for (size_t i = 0; i < x.size(); ++i) {
    const double di = x[i] - y[i];
    if (std::isnan(di)) continue;  // a missing value in either sample: the pair is not used
    if (di == 0.0) {
      ++r.n_zeros;
      continue;
    }
    d.push_back(di);
  }
  r.n_pairs = static_cast<int>(d.size()) + r.n_zeros;
  r.n = static_cast<int>(d.size());
  if (r.n == 0) return r;

  // average ranks of |d| (ties share the mean of the ranks they span)
  std::vector<size_t> order(d.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t i, size_t j) { return std::fabs(d[i]) < std::fabs(d[j]); });
  std::vector<double> rank(d.size());
  double tie_term = 0.0;  // sum of t^3 - t over tie groups
  for (size_t i = 0; i < order.size();) {
    size_t j = i + 1;
    while (j < order.size() && std::fabs(d[order[j]]) == std::fabs(d[order[i]])) ++j;
    const double avg = 0.5 * (static_cast<double>(i + 1) + static_cast<double>(j));
    for (size_t k = i; k < j; ++k) rank[order[k]] = avg;
    const double t = static_cast<double>(j - i);
    if (j - i > 1) {
      r.has_ties = true;
      tie_term += t * t * t - t;
    }
    i = j;
  }
  for (size_t i = 0; i < d.size(); ++i) (d[i] > 0 ? r.w_plus : r.w_minus) += rank[i];

  const int n = r.n;
  if (n <= options.max_exact_n && !r.has_ties) {
    // count[s] = number of subsets of {1..n} whose ranks sum to s (the null law of W+)
    const int max_sum = n * (n + 1) / 2;
    std::vector<std::uint64_t> count(max_sum + 1, 0);
    count[0] = 1;
    for (int k = 1; k <= n; ++k) {
      for (int s = max_sum; s >= k; --s) count[s] += count[s - k];
    }
    const int w = static_cast<int>(std::min(r.w_plus, r.w_minus));  // integral without ties
    std::uint64_t below = 0;
    for (int s = 0; s <= w; ++s) below += count[s];
    const double total = std::ldexp(1.0, n);
    r.exact = true;
    r.p_value = std::min(1.0, 2.0 * static_cast<double>(below) / total);
    return r;
  }

  const double nn = n;
  const double mu = nn * (nn + 1.0) / 4.0;
  const double var = nn * (nn + 1.0) * (2.0 * nn + 1.0) / 24.0 - tie_term / 48.0;
  double diff = r.w_plus - mu;
  if (options.continuity_correction && diff != 0.0) diff -= diff > 0 ? 0.5 : -0.5;
  r.z = diff / std::sqrt(var);
  r.p_value = std::min(1.0, 2.0 * NormalCdf(-std::fabs(r.z)));
  return r;
}

}  // namespace cb::stats
