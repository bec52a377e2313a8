// FINDDD descriptors and bag of features (finddd.h; thesis 5.4.2, Ramisa et al. 2013).
#include "perception/recognition/features/finddd.h"

#include <cmath>
#include <string>
#include <vector>

#include "cell/error.h"

namespace cb::perception::recognition {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

bool FindddOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = "FindddOptions: " + m;
    return false;
  };
  if (bins != 13) return fail("bins must be 13 (the fixed hemisphere layout)");
  if (cells < 1 || cells > 8) return fail("cells must be in [1, 8]");
  if (region < cells || region > 1001) return fail("region must be in [cells, 1001] px");
  if (stride < 0) return fail("stride must be >= 0 (0 = region / 2)");
  return true;
}

const Eigen::Matrix<double, 13, 3>& FindddBinDirections() {
  static const Eigen::Matrix<double, 13, 3> d = [] {
    Eigen::Matrix<double, 13, 3> m;
    m.row(0) << 0, 0, 1;
    int r = 1;
    for (const auto& [polar, count] : {std::pair<double, int>{kPi / 6, 4}, {kPi / 3, 8}})
      for (int k = 0; k < count; ++k) {
        const double az = 2 * kPi * k / count;
        m.row(r++) << std::sin(polar) * std::cos(az), std::sin(polar) * std::sin(az), std::cos(polar);
      }
    return m;
  }();
  return d;
}

Eigen::Matrix<double, 13, 1> FindddVotes(const Eigen::Vector3d& n) {
  const Eigen::Matrix<double, 13, 3>& d = FindddBinDirections();
  Eigen::Matrix<double, 13, 1> w;
  int nearest = 0;
  double best = -2;
  for (int b = 0; b < 13; ++b) {
    const double c = std::max(-1.0, std::min(1.0, d.row(b).dot(n)));
    if (c > best) best = c, nearest = b;
    w[b] = std::max(0.0, 1.0 - std::acos(c) / (kPi / 4));
  }
  const double s = w.sum();
  if (s > 0) return w / s;
  w.setZero();
  w[nearest] = 1;
  return w;
}

Eigen::MatrixXf FindddDescriptors(const SurfaceMaps& maps, const FindddOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw Error(why);
  if (maps.valid.empty() || maps.fx.empty() || maps.fy.empty()) return Eigen::MatrixXf(0, 0);
  const int rows = maps.valid.rows, cols = maps.valid.cols, nb = 13;
  // One integral image per bin (and one of valid pixels), (rows + 1) x (cols + 1) each.
  const int w1 = cols + 1;
  std::vector<double> integral(static_cast<size_t>(nb + 1) * (rows + 1) * w1, 0.0);
  auto at = [&](int b, int y, int x) -> double& {
    return integral[(static_cast<size_t>(b) * (rows + 1) + y) * w1 + x];
  };
  for (int y = 0; y < rows; ++y) {
    const uint8_t* m = maps.valid.ptr<uint8_t>(y);
    const float* hx = maps.fx.ptr<float>(y);
    const float* hy = maps.fy.ptr<float>(y);
    std::vector<double> row(static_cast<size_t>(nb + 1), 0.0);
    for (int x = 0; x < cols; ++x) {
      if (m[x]) {
        const Eigen::Vector3d n = Eigen::Vector3d(-hx[x], -hy[x], 1.0).normalized();
        const Eigen::Matrix<double, 13, 1> v = FindddVotes(n);
        for (int b = 0; b < nb; ++b) row[b] += v[b];
        row[nb] += 1;
      }
      for (int b = 0; b <= nb; ++b) at(b, y + 1, x + 1) = at(b, y, x + 1) + row[b];
    }
  }
  auto box = [&](int b, int y0, int x0, int y1, int x1) {  // sum over [y0, y1) x [x0, x1)
    return at(b, y1, x1) - at(b, y0, x1) - at(b, y1, x0) + at(b, y0, x0);
  };
  const int step = o.stride > 0 ? o.stride : std::max(1, o.region / 2);
  const int dim = o.cells * o.cells * nb;
  std::vector<Eigen::VectorXf> out;
  for (int y0 = 0; y0 + o.region <= rows; y0 += step)
    for (int x0 = 0; x0 + o.region <= cols; x0 += step) {
      if (box(nb, y0, x0, y0 + o.region, x0 + o.region) < double(o.region) * o.region) continue;
      Eigen::VectorXf d(dim);
      for (int cy = 0; cy < o.cells; ++cy)
        for (int cx = 0; cx < o.cells; ++cx) {
          const int ya = y0 + cy * o.region / o.cells, yb = y0 + (cy + 1) * o.region / o.cells;
          const int xa = x0 + cx * o.region / o.cells, xb = x0 + (cx + 1) * o.region / o.cells;
          for (int b = 0; b < nb; ++b)
            d[(cy * o.cells + cx) * nb + b] = static_cast<float>(box(b, ya, xa, yb, xb));
        }
      const float norm = d.norm();
      if (norm > 0) d /= norm;
      out.push_back(d);
    }
  Eigen::MatrixXf m(static_cast<Eigen::Index>(out.size()), dim);
  for (size_t i = 0; i < out.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = out[i].transpose();
  return m;
}

Eigen::VectorXd BagOfFeatures(const Eigen::MatrixXf& descriptors, const Codebook& codebook) {
  if (codebook.K() == 0) throw Error("BagOfFeatures: empty codebook");
  Eigen::VectorXd h = Eigen::VectorXd::Zero(codebook.K());
  if (descriptors.rows() == 0) return h;
  if (descriptors.cols() != codebook.D())
    throw Error("BagOfFeatures: descriptors of dimension " + std::to_string(descriptors.cols()) +
                " for a codebook of D = " + std::to_string(codebook.D()));
  const Eigen::VectorXf cn = codebook.words.rowwise().squaredNorm();
  for (Eigen::Index i = 0; i < descriptors.rows(); ++i) {
    // argmin |x - b_j|^2 = argmin (|b_j|^2 - 2 x . b_j)
    const Eigen::VectorXf s = cn - 2.0f * (codebook.words * descriptors.row(i).transpose());
    Eigen::Index j;
    s.minCoeff(&j);
    h[j] += 1;
  }
  return h / h.norm();
}

FeatureLayout FindddLayout() { return FeatureLayout{{{"finddd", 512}}}; }

FeatureVector ComputeFindddFeatures(const SurfaceMaps& maps, const Codebook& codebook,
                                    const FindddOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(why);
  const int dim = options.cells * options.cells * options.bins;
  if (codebook.K() != 512 || codebook.D() != dim)
    throw Error("ComputeFindddFeatures: the FINDDD codebook must have K = 512 words of D = " +
                std::to_string(dim) + " (it has K = " + std::to_string(codebook.K()) + ", D = " +
                std::to_string(codebook.D()) + ")");
  FeatureVector out;
  out.layout = FindddLayout();
  const Eigen::MatrixXf d = FindddDescriptors(maps, options);
  out.values = d.rows() > 0 ? BagOfFeatures(d, codebook) : Eigen::VectorXd::Zero(512);
  out.bsp_descriptors = static_cast<int>(d.rows());
  return out;
}

}  // namespace cb::perception::recognition
