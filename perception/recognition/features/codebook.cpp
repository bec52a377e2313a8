// The k-means codebook and LLC coding of the BSP descriptors (thesis 5.3.4, 5.4.2, Eq. 5.7-5.9;
// Wang et al., "Locality-constrained linear coding for image classification", CVPR 2010).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "cell/error.h"
#include "perception/recognition/features/features.h"

namespace cb::perception::recognition {

namespace {
constexpr const char* kMagic = "clothbench-codebook";
constexpr int kVersion = 1;

// Squared distances of the rows of x (n x D) to the rows of c (K x D): n x K.
Eigen::MatrixXf SquaredDistances(const Eigen::MatrixXf& x, const Eigen::MatrixXf& c) {
  Eigen::MatrixXf d = -2.0f * (x * c.transpose());
  d.colwise() += x.rowwise().squaredNorm();
  d.rowwise() += c.rowwise().squaredNorm().transpose();
  return d.cwiseMax(0.0f);
}
}  // namespace

Eigen::VectorXd Codebook::Weights(double sigma) const {
  const int k = K();
  Eigen::VectorXd w(k);
  const double mean = k > 0 ? sizes.sum() / k : 0.0;  // n_mean = N / K
  for (int j = 0; j < k; ++j) w[j] = 1.0 / (1.0 + std::exp(-sigma * (sizes[j] - mean)));  // Eq. 5.8
  return w;
}

void Codebook::Save(const std::string& path) const {
  if (words.rows() != sizes.size()) throw Error("Codebook::Save: words and sizes differ in K");
  std::ofstream f(path);
  if (!f) throw Error("codebook file " + path + ": cannot open for writing");
  f << kMagic << ' ' << kVersion << '\n' << "kind " << kind << '\n'
    << "K " << K() << '\n' << "D " << D() << '\n' << "sizes";
  char buf[32];
  for (int j = 0; j < K(); ++j) f << ' ' << static_cast<long long>(std::llround(sizes[j]));
  f << '\n';
  for (int j = 0; j < K(); ++j) {
    for (int d = 0; d < D(); ++d) {
      std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(words(j, d)));
      f << (d ? " " : "") << buf;
    }
    f << '\n';
  }
  if (!f) throw Error("codebook file " + path + ": write failed");
}

Codebook Codebook::Load(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw Error("codebook file " + path + ": cannot open");
  auto bad = [&](const std::string& what) { return Error("codebook file " + path + ": " + what); };
  std::string magic, key;
  int version = 0;
  if (!(f >> magic >> version) || magic != kMagic)
    throw bad(std::string("not a codebook (expected first line '") + kMagic + " " +
              std::to_string(kVersion) + "')");
  if (version != kVersion)
    throw bad("version " + std::to_string(version) + " is not supported (this build reads " +
              std::to_string(kVersion) + ")");
  Codebook c;
  int k = 0, d = 0;
  if (!(f >> key >> c.kind) || key != "kind") throw bad("expected 'kind <name>'");
  if (!(f >> key >> k) || key != "K" || k < 1) throw bad("expected 'K <positive integer>'");
  if (!(f >> key >> d) || key != "D" || d < 1) throw bad("expected 'D <positive integer>'");
  if (!(f >> key) || key != "sizes") throw bad("expected 'sizes' and K cluster sizes");
  c.sizes.resize(k);
  for (int j = 0; j < k; ++j)
    if (!(f >> c.sizes[j]) || !(c.sizes[j] >= 0))
      throw bad("cluster size " + std::to_string(j) + " missing or negative");
  c.words.resize(k, d);
  for (int j = 0; j < k; ++j)
    for (int i = 0; i < d; ++i) {
      double x;
      if (!(f >> x)) throw bad("codeword " + std::to_string(j) + " is short (expected " +
                               std::to_string(d) + " values)");
      if (!std::isfinite(x)) throw bad("codeword " + std::to_string(j) + " is not finite");
      c.words(j, i) = static_cast<float>(x);
    }
  std::string extra;
  if (f >> extra) throw bad("unexpected data after the last codeword");
  return c;
}

bool KMeansOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = "KMeansOptions: " + m;
    return false;
  };
  if (K < 1) return fail("K must be >= 1");
  if (max_train < K) return fail("max_train must be >= K");
  if (iterations < 1) return fail("iterations must be >= 1");
  return true;
}

Codebook TrainCodebook(const Eigen::MatrixXf& all, const KMeansOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw Error(why);
  if (all.rows() < o.K)
    throw Error("TrainCodebook: " + std::to_string(all.rows()) + " descriptors for K = " +
                std::to_string(o.K) + " codewords (need at least K)");
  if (!all.allFinite()) throw Error("TrainCodebook: descriptors must be finite");
  std::mt19937_64 rng(o.seed);
  // Up to max_train descriptors sampled without replacement (thesis 5.4.2: 10^5).
  std::vector<int> idx(all.rows());
  std::iota(idx.begin(), idx.end(), 0);
  if (static_cast<int>(idx.size()) > o.max_train) {
    for (int i = 0; i < o.max_train; ++i) {
      std::uniform_int_distribution<int> pick(i, static_cast<int>(idx.size()) - 1);
      std::swap(idx[i], idx[pick(rng)]);
    }
    idx.resize(o.max_train);
    std::sort(idx.begin(), idx.end());
  }
  const int n = static_cast<int>(idx.size()), dim = static_cast<int>(all.cols()), k = o.K;
  Eigen::MatrixXf x(n, dim);
  for (int i = 0; i < n; ++i) x.row(i) = all.row(idx[i]);
  // k-means++ seeding (Arthur & Vassilvitskii 2007).
  Eigen::MatrixXf c(k, dim);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  c.row(0) = x.row(std::uniform_int_distribution<int>(0, n - 1)(rng));
  Eigen::VectorXf best = (x.rowwise() - c.row(0)).rowwise().squaredNorm();
  for (int j = 1; j < k; ++j) {
    const double total = best.cast<double>().sum();
    int chosen = 0;
    if (total > 0) {
      double r = unit(rng) * total, acc = 0;
      for (chosen = 0; chosen < n - 1; ++chosen) {
        acc += best[chosen];
        if (acc >= r) break;
      }
    } else {
      chosen = std::uniform_int_distribution<int>(0, n - 1)(rng);
    }
    c.row(j) = x.row(chosen);
    best = best.cwiseMin((x.rowwise() - c.row(j)).rowwise().squaredNorm());
  }
  // Lloyd iterations, distances in blocks of rows.
  std::vector<int> assign(n, -1);
  Eigen::VectorXf dmin(n);
  constexpr int kBlock = 4096;
  for (int it = 0; it < o.iterations; ++it) {
    bool changed = false;
    for (int s = 0; s < n; s += kBlock) {
      const int m = std::min(kBlock, n - s);
      const Eigen::MatrixXf d = SquaredDistances(x.middleRows(s, m), c);
      for (int i = 0; i < m; ++i) {
        Eigen::Index a;
        dmin[s + i] = d.row(i).minCoeff(&a);
        if (assign[s + i] != a) {
          assign[s + i] = static_cast<int>(a);
          changed = true;
        }
      }
    }
    if (!changed) break;
    Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(k, dim);
    Eigen::VectorXd count = Eigen::VectorXd::Zero(k);
    for (int i = 0; i < n; ++i) {
      sum.row(assign[i]) += x.row(i).cast<double>();
      count[assign[i]] += 1;
    }
    for (int j = 0; j < k; ++j) {
      if (count[j] > 0) {
        c.row(j) = (sum.row(j) / count[j]).cast<float>();
      } else {  // empty cluster: re-seed with the point farthest from its centre
        Eigen::Index far;
        dmin.maxCoeff(&far);
        c.row(j) = x.row(far);
        dmin[far] = 0;
        assign[far] = j;
      }
    }
  }
  Codebook out;
  out.words = c;
  out.sizes = Eigen::VectorXd::Zero(k);
  for (int s = 0; s < n; s += kBlock) {  // final sizes from the final centres
    const int m = std::min(kBlock, n - s);
    const Eigen::MatrixXf d = SquaredDistances(x.middleRows(s, m), c);
    for (int i = 0; i < m; ++i) {
      Eigen::Index a;
      d.row(i).minCoeff(&a);
      out.sizes[a] += 1;
    }
  }
  return out;
}

bool LlcOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = "LlcOptions: " + m;
    return false;
  };
  if (k < 1) return fail("k must be >= 1");
  if (!(sigma >= 0 && std::isfinite(sigma))) return fail("sigma must be finite and >= 0");
  if (!(beta > 0 && beta < 1)) return fail("beta must be in (0, 1)");
  return true;
}

namespace {
// The code of x given its squared distances to every codeword.
void CodeInto(const Eigen::VectorXf& x, const Eigen::MatrixXf& words, const Eigen::VectorXf& d2,
              const Eigen::VectorXd& weights, const LlcOptions& o, Eigen::VectorXd* code) {
  const int kk = static_cast<int>(words.rows());
  const int k = std::min(o.k, kk);
  std::vector<int> order(kk);
  std::iota(order.begin(), order.end(), 0);
  // Locality (Eq. 5.7): the k codewords of least weighted distance omega_j |x - b_j|^2.
  std::partial_sort(order.begin(), order.begin() + k, order.end(), [&](int a, int b) {
    const double wa = weights[a] * d2[a], wb = weights[b] * d2[b];
    return wa < wb || (wa == wb && a < b);
  });
  for (int i = 0; i < k; ++i)
    if ((words.row(order[i]).transpose() - x).squaredNorm() == 0.0f) {  // x is a codeword
      (*code)[order[i]] += 1.0;
      return;
    }
  Eigen::MatrixXd z(k, x.size());
  for (int i = 0; i < k; ++i) z.row(i) = (words.row(order[i]) - x.transpose()).cast<double>();
  Eigen::MatrixXd cov = z * z.transpose();
  cov.diagonal().array() += o.beta * std::max(cov.trace(), 1e-300);
  Eigen::VectorXd w = cov.ldlt().solve(Eigen::VectorXd::Ones(k));
  w /= w.sum();  // sum c = 1
  for (int i = 0; i < k; ++i) (*code)[order[i]] += w[i];
}
}  // namespace

Eigen::VectorXd LlcCode(const Eigen::VectorXf& x, const Codebook& codebook,
                        const Eigen::VectorXd& weights, const LlcOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(why);
  if (x.size() != codebook.D() || weights.size() != codebook.K())
    throw Error("LlcCode: descriptor of dimension " + std::to_string(x.size()) +
                " for a codebook of D = " + std::to_string(codebook.D()));
  const Eigen::VectorXf d2 = (codebook.words.rowwise() - x.transpose()).rowwise().squaredNorm();
  Eigen::VectorXd code = Eigen::VectorXd::Zero(codebook.K());
  CodeInto(x, codebook.words, d2, weights, options, &code);
  return code;
}

Eigen::VectorXd LlcSumPool(const Eigen::MatrixXf& descriptors, const Codebook& codebook,
                           const LlcOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(why);
  if (codebook.K() == 0) throw Error("LlcSumPool: empty codebook");
  if (descriptors.rows() > 0 && descriptors.cols() != codebook.D())
    throw Error("LlcSumPool: descriptors of dimension " + std::to_string(descriptors.cols()) +
                " for a codebook of D = " + std::to_string(codebook.D()));
  const Eigen::VectorXd weights = codebook.Weights(options.sigma);
  Eigen::VectorXd pooled = Eigen::VectorXd::Zero(codebook.K());
  constexpr int kBlock = 1024;
  for (Eigen::Index s = 0; s < descriptors.rows(); s += kBlock) {
    const Eigen::Index m = std::min<Eigen::Index>(kBlock, descriptors.rows() - s);
    const Eigen::MatrixXf d = SquaredDistances(descriptors.middleRows(s, m), codebook.words);
    for (Eigen::Index i = 0; i < m; ++i)
      CodeInto(descriptors.row(s + i).transpose(), codebook.words, d.row(i).transpose(), weights,
               options, &pooled);  // sum pooling, Eq. 5.9
  }
  const double n = pooled.norm();
  if (n > 0) pooled /= n;
  return pooled;
}

}  // namespace cb::perception::recognition
