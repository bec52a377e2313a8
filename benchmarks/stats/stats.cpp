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

double NormalQuantile(double p) {
  if (!(p > 0.0) || !(p < 1.0)) return kNaN;
  if (p == 0.5) return 0.0;
  // solve in the lower tail, where erfc keeps the relative precision of small p
  if (p > 0.5) return -NormalQuantile(1.0 - p);
  // bracket [lo, 0] with Phi(lo) <= p, then halve it; Phi is monotone
  double lo = -1.0;
  double hi = 0.0;
  while (NormalCdf(lo) > p) {
    hi = lo;
    lo *= 2.0;
    if (lo < -1e3) return -std::numeric_limits<double>::infinity();
  }
  for (int i = 0; i < 200 && hi - lo > 1e-15 * -lo; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (NormalCdf(mid) > p) {
      hi = mid;
    } else {
      lo = mid;
    }
  }
  return 0.5 * (lo + hi);
}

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

ProportionInterval WilsonInterval(int successes, int n, double level) {
  ProportionInterval r;
  r.successes = successes;
  r.n = n;
  r.level = level;
  r.rate = r.low = r.high = kNaN;
  if (n <= 0 || successes < 0 || successes > n || !(level > 0.0) || !(level < 1.0)) return r;
  const double nn = n;
  const double p = successes / nn;
  const double z = NormalQuantile(0.5 * (1.0 + level));
  const double z2 = z * z;
  const double denom = 1.0 + z2 / nn;
  const double centre = (p + z2 / (2.0 * nn)) / denom;
  const double half = z / denom * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn));
  r.rate = p;
  // the bounds are exactly 0 and 1 at the ends; the formula only reaches them up to rounding
  r.low = successes == 0 ? 0.0 : std::max(0.0, centre - half);
  r.high = successes == n ? 1.0 : std::min(1.0, centre + half);
  return r;
}

std::string McNemarResult::Describe() const {
  char buf[160];
  std::snprintf(buf, sizeof(buf), "b = %d (A only), c = %d (B only), p = %.4g (exact)", a_only,
                b_only, p_value);
  return buf;
}

McNemarResult McNemarExact(int a_only, int b_only) {
  McNemarResult r;
  r.a_only = a_only;
  r.b_only = b_only;
  r.n_pairs = a_only + b_only;
  r.p_value = kNaN;
  if (a_only < 0 || b_only < 0) return r;
  const int m = a_only + b_only;
  if (m == 0) {
    r.p_value = 1.0;  // no discordant pair: nothing against H0
    return r;
  }
  const int k = std::min(a_only, b_only);
  // P(X <= k) for X ~ Bin(m, 1/2) is I_{1/2}(m - k, k + 1); m - k >= 1 since k <= m / 2
  const double below = RegularizedIncompleteBeta(m - k, k + 1.0, 0.5);
  r.p_value = std::min(1.0, 2.0 * below);
  return r;
}

McNemarResult McNemarExact(const std::vector<bool>& a_reached, const std::vector<bool>& b_reached) {
  if (a_reached.size() != b_reached.size()) {
    McNemarResult r;
    r.p_value = kNaN;
    return r;
  }
  int both = 0, a_only = 0, b_only = 0, neither = 0;
  for (size_t i = 0; i < a_reached.size(); ++i) {
    if (a_reached[i] && b_reached[i]) {
      ++both;
    } else if (a_reached[i]) {
      ++a_only;
    } else if (b_reached[i]) {
      ++b_only;
    } else {
      ++neither;
    }
  }
  McNemarResult r = McNemarExact(a_only, b_only);
  r.both = both;
  r.neither = neither;
  r.n_pairs = static_cast<int>(a_reached.size());
  return r;
}

std::uint64_t UniformIndex(std::mt19937_64& engine, std::uint64_t n) {
  if (n <= 1) return 0;
  // 2^64 mod n, computed in 64 bits as (2^64 - n) mod n; drawing again below it leaves
  // a range whose size is a multiple of n
  const std::uint64_t threshold = (std::uint64_t{0} - n) % n;
  std::uint64_t r = engine();
  while (r < threshold) r = engine();
  return r % n;
}

bool BootstrapOptions::IsValid(std::string* why) const {
  if (resamples < 1) {
    if (why) *why = "resamples must be >= 1, got " + std::to_string(resamples);
    return false;
  }
  if (!(level > 0.0) || !(level < 1.0)) {
    if (why) *why = "level must be in (0, 1), got " + std::to_string(level);
    return false;
  }
  return true;
}

namespace {

// Quantile q of sorted values by linear interpolation between order statistics (Hyndman &
// Fan 1996 type 7).
double SortedQuantileType7(const std::vector<double>& sorted, double q) {
  const double h = (static_cast<double>(sorted.size()) - 1.0) * q;
  const size_t lo = static_cast<size_t>(std::floor(h));
  if (lo + 1 >= sorted.size()) return sorted.back();
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[lo + 1] - sorted[lo]);
}

}  // namespace

BootstrapInterval BootstrapMeanInterval(std::span<const double> values,
                                        const BootstrapOptions& options) {
  BootstrapInterval r;
  r.n = static_cast<int>(values.size());
  r.resamples = options.resamples;
  r.seed = options.seed;
  r.level = options.level;
  r.mean = Mean(values);
  r.low = r.high = kNaN;
  if (values.size() < 2 || !options.IsValid(nullptr)) return r;
  // a NaN would also break the strict weak order std::sort needs
  for (double v : values) {
    if (!std::isfinite(v)) return r;
  }
  std::mt19937_64 engine(options.seed);
  const std::uint64_t n = values.size();
  std::vector<double> means(static_cast<size_t>(options.resamples));
  for (double& m : means) {
    double sum = 0.0;
    for (std::uint64_t i = 0; i < n; ++i) sum += values[UniformIndex(engine, n)];
    m = sum / static_cast<double>(n);
  }
  std::sort(means.begin(), means.end());
  r.low = SortedQuantileType7(means, 0.5 * (1.0 - options.level));
  r.high = SortedQuantileType7(means, 0.5 * (1.0 + options.level));
  return r;
}

}  // namespace cb::stats
