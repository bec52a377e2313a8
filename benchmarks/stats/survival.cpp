#include "benchmarks/stats/survival.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "benchmarks/stats/stats.h"

namespace cb::stats {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// R's sqrt(.Machine$double.eps): a curve value this close to 1 - p counts as equal to it.
constexpr double kQuantileTolerance = 1.4901161193847656e-8;

bool IsValid(const SurvivalObservation& o) { return std::isfinite(o.time) && o.time >= 0.0; }

// The valid observations sorted by time (events before censorings at equal times; the
// order only matters for readability, the counts are per distinct time).
std::vector<SurvivalObservation> SortedValid(std::span<const SurvivalObservation> observations,
                                             int* n_invalid) {
  std::vector<SurvivalObservation> v;
  v.reserve(observations.size());
  for (const SurvivalObservation& o : observations) {
    if (IsValid(o)) v.push_back(o);
  }
  if (n_invalid) *n_invalid = static_cast<int>(observations.size() - v.size());
  std::stable_sort(v.begin(), v.end(),
                   [](const SurvivalObservation& x, const SurvivalObservation& y) {
                     return x.time < y.time || (x.time == y.time && x.event && !y.event);
                   });
  return v;
}

// The first time at which a step function (values y_j at times x_j, 1 before x_0) drops to
// `target` or below; on an exactly flat stretch at `target`, the midpoint to the next time it
// drops below (quantile.survfit's rule). NaN when it never does.
double FirstCrossing(const std::vector<double>& x, const std::vector<double>& y, double target) {
  for (size_t j = 0; j < y.size(); ++j) {
    if (!(y[j] <= target + kQuantileTolerance)) continue;
    if (std::fabs(y[j] - target) < kQuantileTolerance) {
      for (size_t k = j + 1; k < y.size(); ++k) {
        if (y[k] < y[j]) return 0.5 * (x[j] + x[k]);
      }
    }
    return x[j];
  }
  return kNaN;
}

}  // namespace

double KaplanMeierCurve::SurvivalAt(double t) const {
  if (n == 0 || std::isnan(t)) return kNaN;
  double s = 1.0;
  for (const KaplanMeierStep& step : steps) {
    if (step.time > t) break;
    s = step.survival;
  }
  if (t > max_time && s > 0.0) return kNaN;
  return s;
}

KaplanMeierCurve KaplanMeier(std::span<const SurvivalObservation> observations, double ci_level) {
  KaplanMeierCurve c;
  c.ci_level = ci_level;
  const std::vector<SurvivalObservation> v = SortedValid(observations, &c.n_invalid);
  c.n = static_cast<int>(v.size());
  c.max_time = v.empty() ? kNaN : v.back().time;
  const bool level_ok = ci_level > 0.0 && ci_level < 1.0;
  const double z = level_ok ? NormalQuantile(0.5 * (1.0 + ci_level)) : kNaN;

  int at_risk = c.n;
  double s = 1.0;
  double greenwood = 0.0;  // sum d / (n (n - d)): the variance of log S
  for (size_t i = 0; i < v.size();) {
    const double t = v[i].time;
    int d = 0;
    int censored = 0;
    for (; i < v.size() && v[i].time == t; ++i) (v[i].event ? d : censored) += 1;
    if (d > 0) {
      KaplanMeierStep step;
      step.time = t;
      step.at_risk = at_risk;
      step.events = d;
      s *= 1.0 - static_cast<double>(d) / at_risk;
      if (d < at_risk) {
        greenwood += static_cast<double>(d) / (static_cast<double>(at_risk) * (at_risk - d));
      } else {
        s = 0.0;  // everyone left had the event; exact 0, not a rounding residue
      }
      step.survival = s;
      step.variance = s > 0.0 ? s * s * greenwood : 0.0;
      if (!level_ok) {
        step.ci_low = step.ci_high = kNaN;
      } else if (s > 0.0) {
        const double theta = z * std::sqrt(greenwood) / std::fabs(std::log(s));
        step.ci_low = std::pow(s, std::exp(theta));
        step.ci_high = std::pow(s, std::exp(-theta));
      } else {
        step.ci_low = step.ci_high = 0.0;
      }
      c.steps.push_back(step);
      c.n_events += d;
    }
    if (censored > 0) {
      c.censor_marks.push_back({t, censored, s});
      if (c.steps.empty()) {
        c.censored_before_first_event += censored;
      } else {
        c.steps.back().censored += censored;
      }
    }
    at_risk -= d + censored;
  }
  return c;
}

std::string SurvivalQuantile::Describe() const {
  auto fmt = [](double x) {
    if (std::isnan(x)) return std::string("NR");
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.4g", x);
    return std::string(buf);
  };
  char buf[128];
  std::snprintf(buf, sizeof(buf), "%s (%g %% CI %s to %s)", fmt(time).c_str(), 100.0 * ci_level,
                fmt(ci_low).c_str(), fmt(ci_high).c_str());
  return buf;
}

SurvivalQuantile KaplanMeierQuantile(const KaplanMeierCurve& curve, double probability) {
  SurvivalQuantile q;
  q.probability = probability;
  q.ci_level = curve.ci_level;
  q.time = q.ci_low = q.ci_high = kNaN;
  if (curve.n == 0 || !(probability > 0.0) || !(probability < 1.0)) return q;
  std::vector<double> x, s, low, high;
  for (const KaplanMeierStep& step : curve.steps) {
    x.push_back(step.time);
    s.push_back(step.survival);
    low.push_back(step.ci_low);
    high.push_back(step.ci_high);
  }
  const double target = 1.0 - probability;
  q.time = FirstCrossing(x, s, target);
  // the band contains `target` from where its lower edge drops to it until its upper edge does
  q.ci_low = FirstCrossing(x, low, target);
  q.ci_high = FirstCrossing(x, high, target);
  return q;
}

SurvivalQuantile KaplanMeierMedian(const KaplanMeierCurve& curve) {
  return KaplanMeierQuantile(curve, 0.5);
}

RestrictedMean RestrictedMeanSurvival(const KaplanMeierCurve& curve, double tau, double ci_level) {
  RestrictedMean r;
  r.tau = tau;
  r.ci_level = ci_level;
  r.rmst = r.std_err = r.ci_low = r.ci_high = kNaN;
  if (curve.n == 0 || !(tau >= 0.0) || !std::isfinite(tau)) return r;

  // the steps up to tau; area[j] = integral of S over [t_j, min(t_{j+1}, tau)), where S = S(t_j)
  std::vector<const KaplanMeierStep*> used;
  for (const KaplanMeierStep& step : curve.steps) {
    if (step.time <= tau) used.push_back(&step);
  }
  const double first = used.empty() ? tau : used.front()->time;
  double rmst = first;  // S = 1 on [0, t_1)
  std::vector<double> area(used.size());
  for (size_t j = 0; j < used.size(); ++j) {
    const double end = j + 1 < used.size() ? used[j + 1]->time : tau;
    area[j] = (end - used[j]->time) * used[j]->survival;
    rmst += area[j];
  }
  // A_j = integral_{t_j}^tau S: the tail sums of the areas, built from the last one back
  double var = 0.0;
  double tail = 0.0;
  for (size_t j = used.size(); j-- > 0;) {
    tail += area[j];
    const int n = used[j]->at_risk;
    const int d = used[j]->events;
    if (n > d) var += tail * tail * d / (static_cast<double>(n) * (n - d));
  }
  r.rmst = rmst;
  r.std_err = std::sqrt(var);
  const double s_end = used.empty() ? 1.0 : used.back()->survival;
  r.extrapolated = tau > curve.max_time && s_end > 0.0;
  if (ci_level > 0.0 && ci_level < 1.0) {
    const double z = NormalQuantile(0.5 * (1.0 + ci_level));
    r.ci_low = r.rmst - z * r.std_err;
    r.ci_high = r.rmst + z * r.std_err;
  }
  return r;
}

std::string LogRankResult::Describe() const {
  char buf[192];
  std::snprintf(buf, sizeof(buf), "chi2 = %.4g, p = %.4g (O/E: a %g/%.4g, b %g/%.4g)", chi2,
                p_value, observed[0], expected[0], observed[1], expected[1]);
  return buf;
}

LogRankResult LogRankTest(std::span<const SurvivalObservation> a,
                          std::span<const SurvivalObservation> b) {
  LogRankResult r;
  r.chi2 = r.p_value = kNaN;
  const std::vector<SurvivalObservation> group[2] = {SortedValid(a, nullptr),
                                                     SortedValid(b, nullptr)};
  r.n[0] = static_cast<int>(group[0].size());
  r.n[1] = static_cast<int>(group[1].size());
  int at_risk[2] = {r.n[0], r.n[1]};
  size_t next[2] = {0, 0};
  double var = 0.0;
  // walk the distinct times of the pooled sample in order
  while (next[0] < group[0].size() || next[1] < group[1].size()) {
    double t = std::numeric_limits<double>::infinity();
    for (int g = 0; g < 2; ++g) {
      if (next[g] < group[g].size()) t = std::min(t, group[g][next[g]].time);
    }
    int d[2] = {0, 0};
    int censored[2] = {0, 0};
    for (int g = 0; g < 2; ++g) {
      for (; next[g] < group[g].size() && group[g][next[g]].time == t; ++next[g]) {
        (group[g][next[g]].event ? d[g] : censored[g]) += 1;
      }
    }
    const double n_all = at_risk[0] + at_risk[1];
    const double d_all = d[0] + d[1];
    if (d_all > 0) {
      for (int g = 0; g < 2; ++g) {
        r.observed[g] += d[g];
        r.expected[g] += d_all * at_risk[g] / n_all;
      }
      if (n_all > 1) {
        const double frac = at_risk[0] / n_all;
        var += d_all * frac * (1.0 - frac) * (n_all - d_all) / (n_all - 1.0);
      }
    }
    for (int g = 0; g < 2; ++g) at_risk[g] -= d[g] + censored[g];
  }
  r.variance = var;
  if (var > 0.0) {
    const double diff = r.observed[0] - r.expected[0];
    r.chi2 = diff * diff / var;
    // the chi-square(1) tail is that of |Z|; 2 Phi(-x) avoids the cancellation of 1 - Phi(x)
    r.p_value = std::min(1.0, 2.0 * NormalCdf(-std::sqrt(r.chi2)));
  }
  return r;
}

}  // namespace cb::stats
