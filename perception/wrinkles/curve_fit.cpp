#include "perception/wrinkles/curve_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace cb::perception {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool SetWhy(std::string* why, const std::string& text) {
  if (why) *why = text;
  return false;
}

void FitAndSplitRec(const std::vector<Eigen::Vector2d>& points, const CurveOptions& options,
                    int depth, std::vector<CurvePiece>* out, std::vector<HoughSplit>* splits) {
  if (static_cast<int>(points.size()) < options.min_pixels) return;
  CurvePiece piece;
  if (!FitPolyCurve(points, options.degree, &piece.curve)) return;
  Eigen::Vector2d l1, l2;
  HoughSplit split;
  if (piece.curve.rmse_px <= options.split_rmse_px || depth >= options.max_split_depth ||
      !HoughTwoLines(points, options, options.min_pixels, &l1, &l2, splits ? &split : nullptr)) {
    piece.points = points;
    out->push_back(std::move(piece));
    return;
  }
  // Alg. 6 line 9: each point goes to the nearer line (point-to-line distance).
  std::vector<Eigen::Vector2d> a, b;
  const Eigen::Vector2d n1(std::cos(l1.x()), std::sin(l1.x()));
  const Eigen::Vector2d n2(std::cos(l2.x()), std::sin(l2.x()));
  for (const Eigen::Vector2d& p : points) {
    const double d1 = std::abs(p.dot(n1) - l1.y()), d2 = std::abs(p.dot(n2) - l2.y());
    (d1 <= d2 ? a : b).push_back(p);
    if (splits) split.side.push_back(d1 <= d2 ? 0 : 1);
  }
  if (a.empty() || b.empty()) {
    piece.points = points;
    out->push_back(std::move(piece));
    return;
  }
  if (splits) {
    split.points = points;
    split.rmse_px = piece.curve.rmse_px;
    split.line1 = l1;
    split.line2 = l2;
    splits->push_back(std::move(split));
  }
  FitAndSplitRec(a, options, depth + 1, out, splits);
  FitAndSplitRec(b, options, depth + 1, out, splits);
}

}  // namespace

double PolyCurve::F(double x) const {
  const double t = x / scale;
  double f = 0;
  for (int k = static_cast<int>(coeffs.size()) - 1; k >= 0; --k) f = f * t + coeffs[k];
  return f;
}

double PolyCurve::Slope(double x) const {
  const double t = x / scale;
  double d = 0;
  for (int k = static_cast<int>(coeffs.size()) - 1; k >= 1; --k) d = d * t + k * coeffs[k];
  return d / scale;
}

Eigen::Vector2d PolyCurve::Point(double x) const { return mean + x * axis + F(x) * normal; }

Eigen::Vector2d PolyCurve::Tangent(double x) const {
  return (axis + Slope(x) * normal).normalized();
}

Eigen::Vector2d PolyCurve::Normal(double x) const {
  const Eigen::Vector2d t = Tangent(x);
  return {-t.y(), t.x()};
}

bool CurveOptions::IsValid(std::string* why) const {
  if (degree < 1 || degree > 9) return SetWhy(why, "curve.degree must be in [1, 9]");
  if (!(split_rmse_px > 0)) return SetWhy(why, "curve.split_rmse_px must be > 0");
  if (!(split_angle > 0 && split_angle < kPi / 2))
    return SetWhy(why, "curve.split_angle must be in (0, pi/2) rad");
  if (max_split_depth < 0 || max_split_depth > 10)
    return SetWhy(why, "curve.max_split_depth must be in [0, 10]");
  if (!(hough_theta_step > 0 && hough_theta_step <= kPi / 18))
    return SetWhy(why, "curve.hough_theta_step must be in (0, 10 deg]");
  if (!(hough_rho_step_px > 0 && hough_rho_step_px <= 10))
    return SetWhy(why, "curve.hough_rho_step_px must be in (0, 10]");
  if (min_pixels < degree + 1) return SetWhy(why, "curve.min_pixels must be at least degree + 1");
  if (!(min_length >= 0 && std::isfinite(min_length)))
    return SetWhy(why, "curve.min_length must be finite and >= 0");
  if (!(sample_step_px > 0 && sample_step_px <= 10))
    return SetWhy(why, "curve.sample_step_px must be in (0, 10]");
  if (!(max_bridge_px >= 0 && std::isfinite(max_bridge_px)))
    return SetWhy(why, "curve.max_bridge_px must be finite and >= 0");
  if (!(max_step_ratio > 0)) return SetWhy(why, "curve.max_step_ratio must be > 0");
  return true;
}

bool FitPolyCurve(const std::vector<Eigen::Vector2d>& points, int degree, PolyCurve* curve) {
  const int n = static_cast<int>(points.size());
  if (n < 2 || degree < 0) return false;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points) mean += p;
  mean /= n;
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& p : points) cov += (p - mean) * (p - mean).transpose();
  cov /= n;
  if (!(cov.trace() > 1e-12)) return false;  // all points coincide
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
  Eigen::Vector2d e1 = es.eigenvectors().col(1);  // largest eigenvalue last
  // A fixed sign, so that results do not depend on the eigen solver's choice.
  if (e1.x() < -1e-12 || (std::abs(e1.x()) <= 1e-12 && e1.y() < 0)) e1 = -e1;
  PolyCurve c;
  c.mean = mean;
  c.axis = e1;
  c.normal = Eigen::Vector2d(-e1.y(), e1.x());
  std::vector<double> xs(n), ys(n);
  c.x_min = 1e300;
  c.x_max = -1e300;
  for (int i = 0; i < n; ++i) {
    xs[i] = (points[i] - mean).dot(c.axis);
    ys[i] = (points[i] - mean).dot(c.normal);
    c.x_min = std::min(c.x_min, xs[i]);
    c.x_max = std::max(c.x_max, xs[i]);
  }
  c.scale = std::max({std::abs(c.x_min), std::abs(c.x_max), 1.0});
  // The order cannot exceed (distinct abscissae - 1).
  std::vector<double> sorted = xs;
  std::sort(sorted.begin(), sorted.end());
  int distinct = 1;
  for (int i = 1; i < n; ++i) distinct += sorted[i] - sorted[i - 1] > 1e-9 ? 1 : 0;
  const int d = std::min(degree, distinct - 1);
  Eigen::MatrixXd a(n, d + 1);
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) {
    const double t = xs[i] / c.scale;
    double tk = 1;
    for (int k = 0; k <= d; ++k, tk *= t) a(i, k) = tk;
    y[i] = ys[i];
  }
  c.coeffs = a.colPivHouseholderQr().solve(y);
  double ss = 0;
  for (int i = 0; i < n; ++i) {
    const double r = ys[i] - c.F(xs[i]);
    ss += r * r;
  }
  c.rmse_px = std::sqrt(ss / n);
  *curve = std::move(c);
  return true;
}

bool HoughTwoLines(const std::vector<Eigen::Vector2d>& points, const CurveOptions& options,
                   int min_votes, Eigen::Vector2d* line1, Eigen::Vector2d* line2,
                   HoughSplit* split) {
  if (points.size() < 2) return false;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& p : points) c += p;
  c /= static_cast<double>(points.size());
  double r_max = 0;
  for (const auto& p : points) r_max = std::max(r_max, (p - c).norm());
  r_max += 2 * options.hough_rho_step_px;
  const int n_theta = std::max(1, static_cast<int>(std::lround(kPi / options.hough_theta_step)));
  const int n_rho = static_cast<int>(std::ceil(2 * r_max / options.hough_rho_step_px)) + 2;
  const double theta_step = kPi / n_theta;
  // Votes are split linearly between the two nearest rho bins, so that a line's peak does not
  // depend on where it falls within a bin.
  std::vector<float> acc(static_cast<size_t>(n_theta) * n_rho, 0.0f);
  for (int k = 0; k < n_theta; ++k) {
    const double ct = std::cos(k * theta_step), st = std::sin(k * theta_step);
    float* row = acc.data() + static_cast<size_t>(k) * n_rho;
    for (const auto& p : points) {
      const double f =
          ((p.x() - c.x()) * ct + (p.y() - c.y()) * st + r_max) / options.hough_rho_step_px;
      const int i0 = static_cast<int>(std::floor(f));
      const double w = f - i0;
      if (i0 < 0 || i0 + 1 >= n_rho) continue;
      row[i0] += static_cast<float>(1 - w);
      row[i0 + 1] += static_cast<float>(w);
    }
  }
  auto best = [&](int exclude_k, int* bk, int* bi) {
    float v = -1;
    const int guard = static_cast<int>(std::floor(options.split_angle / theta_step));
    for (int k = 0; k < n_theta; ++k) {
      if (exclude_k >= 0) {
        int dk = std::abs(k - exclude_k);
        dk = std::min(dk, n_theta - dk);  // theta is periodic with period pi
        if (dk <= guard) continue;
      }
      const float* row = acc.data() + static_cast<size_t>(k) * n_rho;
      for (int i = 0; i < n_rho; ++i) {
        if (row[i] > v) {
          v = row[i];
          *bk = k;
          *bi = i;
        }
      }
    }
    return v;
  };
  int k1 = 0, i1 = 0, k2 = 0, i2 = 0;
  best(-1, &k1, &i1);
  const float v2 = best(k1, &k2, &i2);
  if (v2 < min_votes) return false;
  auto to_line = [&](int k, int i) {
    const double theta = k * theta_step;
    const double rho = i * options.hough_rho_step_px - r_max;
    return Eigen::Vector2d(theta, rho + c.x() * std::cos(theta) + c.y() * std::sin(theta));
  };
  *line1 = to_line(k1, i1);
  *line2 = to_line(k2, i2);
  if (split) {
    split->accumulator = cv::Mat(n_theta, n_rho, CV_32F, acc.data()).clone();
    split->rho_min_px = -r_max;
    split->rho_step_px = options.hough_rho_step_px;
    split->peak1 = cv::Point(i1, k1);
    split->peak2 = cv::Point(i2, k2);
  }
  return true;
}

std::vector<CurvePiece> FitAndSplit(const std::vector<Eigen::Vector2d>& points,
                                    const CurveOptions& options,
                                    std::vector<HoughSplit>* splits) {
  std::vector<CurvePiece> out;
  FitAndSplitRec(points, options, 0, &out, splits);
  return out;
}

}  // namespace cb::perception
