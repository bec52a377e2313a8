// The Laplace GP classifiers (perception/recognition/classify/gp_laplace.h, gp_classifier.h)
// against quantities derived independently: dense-matrix versions of GPML Eq. 3.44, central
// finite differences, the exact 2-class / binary correspondence, and synthetic blobs.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "cell/error.h"
#include "perception/recognition/classify/gp_classifier.h"
#include "perception/recognition/classify/gp_laplace.h"
#include "perception/recognition/classify/kernels.h"
#include "tests/perception/recognition/blobs.h"

namespace cb::perception::recognition {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using testing::Accuracy;
using testing::MakeBlobs;

Kernel Rbf(double log_alpha, double log_beta) {
  Kernel k;
  k.type = KernelType::kRbf;
  k.log_params = Eigen::Vector2d(log_alpha, log_beta);
  return k;
}

TEST(RecognitionGpLaplace, MulticlassModeSatisfiesFixedPointAndDenseMarginal) {
  const auto b = MakeBlobs(6, 3, 4, 1.5, 11);
  const MatrixXd y = GpClassifier::OneHot(b.y, 3);
  const MatrixXd k = Rbf(0.5, 0.3).Gram(b.x);
  const MulticlassLaplaceMode m = FindMulticlassMode(k, y);
  const Eigen::Index n = k.rows(), c = 3;
  // Mode: f = K (y - pi) (GPML Eq. 3.35 with the gradient of the log posterior zero).
  EXPECT_LT((m.f - k * (y - m.pi)).cwiseAbs().maxCoeff(), 1e-10 * k.cwiseAbs().rowwise().sum().maxCoeff());
  // Dense log q = -1/2 f^T K^-1 f + y^T f - sum log sum exp f - 1/2 log|I + K W|.
  MatrixXd kbig = MatrixXd::Zero(n * c, n * c), w = MatrixXd::Zero(n * c, n * c);
  VectorXd f(n * c), yv(n * c);
  for (Eigen::Index j = 0; j < c; ++j) {
    kbig.block(j * n, j * n, n, n) = k;
    f.segment(j * n, n) = m.f.col(j);
    yv.segment(j * n, n) = y.col(j);
  }
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index p = 0; p < c; ++p)
      for (Eigen::Index q = 0; q < c; ++q)
        w(p * n + i, q * n + i) = (p == q ? m.pi(i, p) : 0.0) - m.pi(i, p) * m.pi(i, q);
  double lse = 0;
  for (Eigen::Index i = 0; i < n; ++i) lse += std::log(m.f.row(i).array().exp().sum());
  const double logdet =
      (MatrixXd::Identity(n * c, n * c) + kbig * w).partialPivLu().matrixLU().diagonal().array().abs().log().sum();
  const double dense = -0.5 * f.dot(kbig.llt().solve(f)) + yv.dot(f) - lse - 0.5 * logdet;
  EXPECT_NEAR(m.log_marginal, dense, 1e-8 * std::abs(dense));
}

TEST(RecognitionGpLaplace, BinaryModeSatisfiesFixedPoint) {
  const auto b = MakeBlobs(10, 2, 3, 1.0, 5);
  const VectorXd t = b.y.cast<double>();
  const MatrixXd k = Rbf(0.7, 0.2).Gram(b.x);
  const BinaryLaplaceMode m = FindBinaryMode(k, t);
  // f = K (t - sigma(f)) (GPML Eq. 3.17); Newton stops at |a - grad| < 1e-10, so the residual in
  // f is bounded by 1e-10 |K|_inf.
  EXPECT_LT((m.f - k * m.gradient).cwiseAbs().maxCoeff(), 1e-10 * k.cwiseAbs().rowwise().sum().maxCoeff());
  const VectorXd p = t - m.gradient;
  EXPECT_LT((m.gradient - (t - (1.0 + (-m.f.array()).exp()).inverse().matrix())).norm(), 1e-12);
  EXPECT_TRUE((p.array() > 0).all() && (p.array() < 1).all());
}

// Central differences of log q against MulticlassLogMarginalGradient.
void CheckGradient(const Kernel& kernel, const MatrixXd& x, const MatrixXd& y) {
  LaplaceOptions tight;
  tight.gradient_tolerance = 1e-13;
  tight.max_iterations = 200;
  VectorXd grad;
  GpClassifier::LogMarginal(kernel, x, y, &grad, tight);
  for (Eigen::Index j = 0; j < grad.size(); ++j) {
    const double h = 1e-3;  // truncation ~h^2; below 1e-4 rounding in log q (~1e-8) dominates
    Kernel up = kernel, down = kernel;
    up.log_params(j) += h;
    down.log_params(j) -= h;
    const double fd = (GpClassifier::LogMarginal(up, x, y, nullptr, tight) -
                       GpClassifier::LogMarginal(down, x, y, nullptr, tight)) / (2 * h);
    EXPECT_NEAR(grad(j), fd, 1e-5 * std::max(1.0, std::abs(fd)))
        << "parameter " << j << " at " << kernel.log_params.transpose();
  }
}

TEST(RecognitionGpLaplace, MulticlassGradientMatchesFiniteDifferences) {
  const auto b = MakeBlobs(8, 4, 5, 2.0, 21);
  const MatrixXd y = GpClassifier::OneHot(b.y, 4);
  for (const auto& p : {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(1.0, 0.8), Eigen::Vector2d(-0.5, 1.5),
                        Eigen::Vector2d(1.5, -0.3)}) {
    CheckGradient(Rbf(p(0), p(1)), b.x, y);
  }
  for (double la : {-1.0, 0.0, 0.7}) {
    Kernel lin;
    lin.type = KernelType::kLinear;
    lin.log_params = VectorXd::Constant(1, la);
    CheckGradient(lin, b.x, y);
  }
}

// With C = 2 and independent latents f1, f2 of covariance K, the likelihood depends only on
// g = f1 - f2 (softmax = sigmoid(f1 - f2)), which is a GP with covariance 2K, and f1 + f2 is
// independent of g a priori and untouched by the data. So the Laplace mode has f2 = -f1 and
// g^ = binary mode for 2K, log q equals the binary log q for 2K, and mu1 - mu2, Sigma11 +
// Sigma22 - 2 Sigma12 are the binary predictive mean and variance for 2K, exactly.
TEST(RecognitionGpLaplace, TwoClassSoftmaxEqualsBinaryWithDoubledKernel) {
  const auto train = MakeBlobs(15, 2, 3, 1.2, 31);
  const auto test = MakeBlobs(20, 2, 3, 1.2, 32);
  const Kernel kern = Rbf(0.3, 0.4);
  const MatrixXd k = kern.Gram(train.x);
  const MatrixXd ks = kern.Cross(test.x, train.x);
  const VectorXd kss = kern.Diagonal(test.x);
  // Binary positive class = class 0 (g = f_0 - f_1).
  const VectorXd t = (train.y.array() == 0).cast<double>();
  const BinaryLaplaceMode bm = FindBinaryMode(2.0 * k, t);
  const BinaryPrediction bp = PredictBinary(bm, 2.0 * ks, 2.0 * kss);
  const MatrixXd y = GpClassifier::OneHot(train.y, 2);
  const MulticlassLaplaceMode mm = FindMulticlassMode(k, y);
  EXPECT_NEAR(mm.log_marginal, bm.log_marginal, 1e-9 * std::abs(bm.log_marginal));
  EXPECT_LT((mm.f.col(0) - mm.f.col(1) - bm.f).cwiseAbs().maxCoeff(), 1e-8);
  const LatentPrediction lp = PredictMulticlassLatent(mm, y, ks, kss);
  const MatrixXd p = ExpectedSoftmax(lp, StandardNormalDraws(4000, 2, 7));
  for (Eigen::Index i = 0; i < test.x.rows(); ++i) {
    const MatrixXd& s = lp.covariance[static_cast<std::size_t>(i)];
    EXPECT_NEAR(lp.mean(i, 0) - lp.mean(i, 1), bp.mean(i), 1e-8);
    EXPECT_NEAR(s(0, 0) + s(1, 1) - 2 * s(0, 1), bp.variance(i), 1e-8);
    // Monte Carlo of Eq. 6.8 against Gauss-Hermite: 4000 draws, sd of sigma(g) <= 0.5.
    EXPECT_NEAR(p(i, 0), bp.probability(i), 4 * 0.5 / std::sqrt(4000.0));
    if (std::abs(bp.probability(i) - 0.5) > 0.05) {
      EXPECT_EQ(p(i, 0) > 0.5, bp.probability(i) > 0.5);
    }
  }
}

GpOptions FixedRbf(double log_alpha, double log_beta) {
  GpOptions o;
  o.optimise = false;
  o.log_params = Eigen::Vector2d(log_alpha, log_beta);
  return o;
}

TEST(RecognitionGpClassifier, SeparatedBlobsAreClassifiedAndProbabilitiesSumToOne) {
  const auto train = MakeBlobs(12, 5, 8, 6.0, 41);
  const auto test = MakeBlobs(40, 5, 8, 6.0, 42);
  GpClassifier gp;  // default: RBF, BFGS from three starts
  gp.Train(train.x, train.y);
  EXPECT_EQ(gp.search().size(), 3u);
  // The kept parameters are the best restart's (the search warm-starts Newton, so its values
  // match a fresh mode only to the Newton tolerance).
  for (const GpRestart& r : gp.search()) {
    EXPECT_GE(gp.mode().log_marginal, r.log_marginal - 1e-7 * std::abs(r.log_marginal));
  }
  const MatrixXd p = gp.PredictScores(test.x);
  EXPECT_LT((p.rowwise().sum().array() - 1.0).abs().maxCoeff(), 1e-12);
  EXPECT_GE(p.minCoeff(), 0.0);
  EXPECT_EQ(Accuracy(gp.PredictLabels(test.x), test.y), 1.0);
  // The optimum beats the starting points it came from.
  for (const GpRestart& r : gp.search()) {
    Kernel k;
    k.log_params = r.start;
    EXPECT_GE(r.log_marginal, GpClassifier::LogMarginal(k, train.x, GpClassifier::OneHot(train.y, 5), nullptr));
  }
}

// Reliability: on overlapping blobs, in bins of predicted confidence (max probability), the
// observed accuracy is within 3 binomial standard errors (from the bin count) plus 0.05 of the
// bin's mean confidence.
TEST(RecognitionGpClassifier, OverlappingBlobsGiveCalibratedConfidence) {
  const auto train = MakeBlobs(60, 3, 2, 1.5, 51);
  const auto test = MakeBlobs(1000, 3, 2, 1.5, 52);
  GpClassifier gp;
  gp.Train(train.x, train.y);
  const MatrixXd p = gp.PredictScores(test.x);
  const Eigen::VectorXi pred = gp.PredictLabels(test.x);
  const int bins = 5;
  std::vector<double> conf(bins, 0), hits(bins, 0), count(bins, 0);
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    const double c = p.row(i).maxCoeff();
    const int bin = std::min(bins - 1, static_cast<int>((c - 1.0 / 3) / (2.0 / 3) * bins));
    conf[bin] += c;
    hits[bin] += pred(i) == test.y(i);
    count[bin] += 1;
  }
  int checked = 0;
  for (int bin = 0; bin < bins; ++bin) {
    if (count[bin] < 50) continue;
    const double mc = conf[bin] / count[bin], acc = hits[bin] / count[bin];
    const double se = std::sqrt(mc * (1 - mc) / count[bin]);
    std::printf("bin %d: n %4.0f, mean confidence %.3f, accuracy %.3f\n", bin, count[bin], mc, acc);
    EXPECT_NEAR(acc, mc, 3 * se + 0.05) << "bin " << bin << " n " << count[bin];
    ++checked;
  }
  EXPECT_GE(checked, 3);
}

TEST(RecognitionGpClassifier, DeterministicAndModelFileRoundTrip) {
  const auto train = MakeBlobs(10, 3, 4, 2.0, 61);
  const auto test = MakeBlobs(10, 3, 4, 2.0, 62);
  GpClassifier a, b;
  a.Train(train.x, train.y);
  b.Train(train.x, train.y);
  const MatrixXd pa = a.PredictScores(test.x);
  EXPECT_EQ(pa, b.PredictScores(test.x));
  const std::string path = ::testing::TempDir() + "gp_model.cbm";
  a.Save(path, "L-S-T-B");
  const auto loaded = LoadClassifier(path, 4, "L-S-T-B");
  EXPECT_EQ(loaded->Name(), "gp-laplace");
  EXPECT_EQ(loaded->PredictScores(test.x), pa);
  EXPECT_THROW(LoadClassifier(path, 5, "L-S-T-B"), Error);
  EXPECT_THROW(LoadClassifier(path, 4, "LBP"), Error);
  std::remove(path.c_str());
}

TEST(RecognitionGpClassifier, LinearKernelSeparatesLinearBlobs) {
  const auto train = MakeBlobs(10, 3, 6, 5.0, 71);
  const auto test = MakeBlobs(30, 3, 6, 5.0, 72);
  GpOptions o;
  o.kernel = KernelType::kLinear;
  GpClassifier gp(o);
  gp.Train(train.x, train.y);
  EXPECT_GE(Accuracy(gp.PredictLabels(test.x), test.y), 0.97);
}

TEST(RecognitionGpClassifier, BadInputThrows) {
  const auto b = MakeBlobs(5, 3, 4, 2.0, 81);
  GpClassifier gp(FixedRbf(0, 0));
  EXPECT_THROW(gp.PredictScores(b.x), Error);  // not trained
  EXPECT_THROW(gp.Train(b.x, b.y.head(10)), Error);
  Eigen::VectorXi missing = b.y;
  for (Eigen::Index i = 0; i < missing.size(); ++i) if (missing(i) == 1) missing(i) = 2;
  try {
    gp.Train(b.x, missing);
    ADD_FAILURE() << "a class without samples was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("class 1 has no training samples"), std::string::npos);
  }
  MatrixXd nan = b.x;
  nan(3, 2) = std::nan("");
  EXPECT_THROW(gp.Train(nan, b.y), Error);
  gp.Train(b.x, b.y);
  EXPECT_THROW(gp.PredictScores(MatrixXd::Zero(2, 5)), Error);
  EXPECT_THROW(gp.PredictScores(nan), Error);
}

}  // namespace
}  // namespace cb::perception::recognition
