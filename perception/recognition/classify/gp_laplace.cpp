#include "perception/recognition/classify/gp_laplace.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>

namespace cb::perception::recognition {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

double Sigmoid(double z) {
  return z >= 0 ? 1.0 / (1.0 + std::exp(-z)) : std::exp(z) / (1.0 + std::exp(z));
}

double LogSigmoid(double z) {
  return z >= 0 ? -std::log1p(std::exp(-z)) : z - std::log1p(std::exp(z));
}

// Lower Cholesky factor of an SPD matrix (B and sum E_c are SPD by construction).
MatrixXd CholeskyLower(const MatrixXd& a) { return a.llt().matrixL(); }

// Probabilists' Gauss-Hermite rule (weight N(0,1)) by Golub-Welsch.
void GaussHermite(int n, VectorXd* nodes, VectorXd* weights) {
  MatrixXd jacobi = MatrixXd::Zero(n, n);
  for (int k = 1; k < n; ++k) jacobi(k, k - 1) = jacobi(k - 1, k) = std::sqrt(double(k));
  Eigen::SelfAdjointEigenSolver<MatrixXd> eig(jacobi);
  *nodes = eig.eigenvalues();
  *weights = eig.eigenvectors().row(0).transpose().array().square();
}

// Binary log posterior up to constants: -1/2 a^T f + sum log sigma(y f), y = 2t - 1.
double BinaryPsi(const VectorXd& a, const VectorXd& f, const VectorXd& t) {
  double s = -0.5 * a.dot(f);
  for (Eigen::Index i = 0; i < f.size(); ++i) s += LogSigmoid((2.0 * t(i) - 1.0) * f(i));
  return s;
}

// The curvature terms of Algorithm 3.3 at f: pi, E_c, M, sum_c z_c.
struct Curvature {
  MatrixXd pi;
  std::vector<MatrixXd> e;
  MatrixXd chol_m;
  double sum_z = 0;
};

Curvature MulticlassCurvature(const MatrixXd& k, const MatrixXd& f) {
  const Eigen::Index n = f.rows(), classes = f.cols();
  Curvature cur;
  cur.pi = Softmax(f);
  MatrixXd sum_e = MatrixXd::Zero(n, n);
  for (Eigen::Index c = 0; c < classes; ++c) {
    const VectorXd sd = cur.pi.col(c).cwiseSqrt();
    MatrixXd b = sd.asDiagonal() * k * sd.asDiagonal();
    b.diagonal().array() += 1.0;
    const MatrixXd l = CholeskyLower(b);
    cur.sum_z += l.diagonal().array().log().sum();
    // E_c = D^1/2 B^-1 D^1/2 = X^T X with X = L^-1 D^1/2.
    const MatrixXd x = l.triangularView<Eigen::Lower>().solve(MatrixXd(sd.asDiagonal()));
    MatrixXd e = x.transpose() * x;
    e = 0.5 * (e + e.transpose());
    sum_e += e;
    cur.e.push_back(std::move(e));
  }
  cur.chol_m = CholeskyLower(sum_e);
  return cur;
}

double MulticlassPsi(const MatrixXd& a, const MatrixXd& f, const MatrixXd& y) {
  double s = -0.5 * a.cwiseProduct(f).sum() + y.cwiseProduct(f).sum();
  for (Eigen::Index i = 0; i < f.rows(); ++i) {
    const double mx = f.row(i).maxCoeff();
    s -= mx + std::log((f.row(i).array() - mx).exp().sum());
  }
  return s;
}

// (sum_c E_c)^-1 x through M.
VectorXd SolveM(const MatrixXd& chol_m, const VectorXd& x) {
  const VectorXd t = chol_m.triangularView<Eigen::Lower>().solve(x);
  return chol_m.transpose().triangularView<Eigen::Upper>().solve(t);
}

// R x with R = W (I + K W)^-1 = E - E R^ (sum E_c)^-1 R^T E, column c = class c.
MatrixXd ApplyR(const std::vector<MatrixXd>& e, const MatrixXd& chol_m, const MatrixXd& x) {
  MatrixXd ex(x.rows(), x.cols());
  for (Eigen::Index c = 0; c < x.cols(); ++c) ex.col(c) = e[c] * x.col(c);
  const VectorXd t = SolveM(chol_m, ex.rowwise().sum());
  for (Eigen::Index c = 0; c < x.cols(); ++c) ex.col(c) -= e[c] * t;
  return ex;
}

}  // namespace

MatrixXd Softmax(const MatrixXd& f) {
  MatrixXd p(f.rows(), f.cols());
  for (Eigen::Index i = 0; i < f.rows(); ++i) {
    const Eigen::ArrayXd ex = (f.row(i).array() - f.row(i).maxCoeff()).exp().transpose();
    p.row(i) = (ex / ex.sum()).matrix().transpose();
  }
  return p;
}

BinaryLaplaceMode FindBinaryMode(const MatrixXd& k, const VectorXd& targets,
                                 const LaplaceOptions& options) {
  const Eigen::Index n = k.rows();
  BinaryLaplaceMode m;
  m.f = VectorXd::Zero(n);
  m.a = VectorXd::Zero(n);
  double psi = BinaryPsi(m.a, m.f, targets);
  auto curvature = [&](const VectorXd& f) {
    VectorXd p = f.unaryExpr([](double z) { return Sigmoid(z); });
    m.gradient = targets - p;
    m.sqrt_w = (p.array() * (1.0 - p.array())).sqrt().matrix();
    MatrixXd b = m.sqrt_w.asDiagonal() * k * m.sqrt_w.asDiagonal();
    b.diagonal().array() += 1.0;
    m.chol_b = CholeskyLower(b);
  };
  curvature(m.f);
  for (m.iterations = 0; m.iterations < options.max_iterations;) {
    ++m.iterations;
    // Algorithm 3.1, lines 4-8 (W = sqrt_w^2).
    const VectorXd b = m.sqrt_w.cwiseAbs2().cwiseProduct(m.f) + m.gradient;
    const VectorXd kb = k * b;
    const VectorXd t1 = m.chol_b.triangularView<Eigen::Lower>().solve(m.sqrt_w.cwiseProduct(kb));
    const VectorXd t2 = m.chol_b.transpose().triangularView<Eigen::Upper>().solve(t1);
    VectorXd a = b - m.sqrt_w.cwiseProduct(t2);
    VectorXd f = k * a;
    double psi_new = BinaryPsi(a, f, targets);
    // The logistic posterior is log-concave, so a full Newton step rarely overshoots; halve it
    // if it does (GPML section 3.4.1 mentions this safeguard).
    for (int h = 0; h < 30 && psi_new < psi - 1e-12 * std::max(1.0, std::abs(psi)); ++h) {
      a = 0.5 * (a + m.a);
      f = k * a;
      psi_new = BinaryPsi(a, f, targets);
    }
    m.a = a;
    m.f = f;
    curvature(m.f);
    const double residual = (m.a - m.gradient).cwiseAbs().maxCoeff();
    const bool done = residual <= options.gradient_tolerance ||
                      std::abs(psi_new - psi) <= 1e-15 * std::max(1.0, std::abs(psi));
    psi = psi_new;
    if (done) break;
  }
  m.log_marginal = psi - m.chol_b.diagonal().array().log().sum();
  return m;
}

BinaryPrediction PredictBinary(const BinaryLaplaceMode& mode, const MatrixXd& k_star,
                               const VectorXd& k_star_star) {
  BinaryPrediction out;
  out.mean = k_star * mode.gradient;
  const MatrixXd v = mode.chol_b.triangularView<Eigen::Lower>().solve(
      mode.sqrt_w.asDiagonal() * k_star.transpose());
  out.variance = (k_star_star - v.colwise().squaredNorm().transpose()).cwiseMax(0.0);
  VectorXd nodes, weights;
  GaussHermite(64, &nodes, &weights);
  out.probability.resize(out.mean.size());
  for (Eigen::Index i = 0; i < out.mean.size(); ++i) {
    const double sd = std::sqrt(out.variance(i));
    double p = 0;
    for (Eigen::Index q = 0; q < nodes.size(); ++q) p += weights(q) * Sigmoid(out.mean(i) + sd * nodes(q));
    out.probability(i) = p;
  }
  return out;
}

MulticlassLaplaceMode FindMulticlassMode(const MatrixXd& k, const MatrixXd& y,
                                         const LaplaceOptions& options,
                                         const MulticlassLaplaceMode* start) {
  const Eigen::Index n = y.rows(), classes = y.cols();
  MulticlassLaplaceMode m;
  if (start != nullptr && start->f.rows() == n && start->f.cols() == classes) {
    m.a = start->a;
    m.f = k * m.a;
  } else {
    m.f = MatrixXd::Zero(n, classes);
    m.a = MatrixXd::Zero(n, classes);
  }
  double psi = MulticlassPsi(m.a, m.f, y);
  Curvature cur = MulticlassCurvature(k, m.f);
  for (m.iterations = 0; m.iterations < options.max_iterations;) {
    ++m.iterations;
    // Algorithm 3.3 lines 10-13: b = W f + y - pi, W = D - Pi Pi^T applied sample by sample.
    const MatrixXd pf = cur.pi.cwiseProduct(m.f);
    MatrixXd b = pf - cur.pi.cwiseProduct(pf.rowwise().sum().replicate(1, classes)) + y - cur.pi;
    const MatrixXd kb = k * b;
    MatrixXd c(n, classes);
    for (Eigen::Index j = 0; j < classes; ++j) c.col(j) = cur.e[j] * kb.col(j);
    const VectorXd t = SolveM(cur.chol_m, c.rowwise().sum());
    MatrixXd a = b - c;
    for (Eigen::Index j = 0; j < classes; ++j) a.col(j) += cur.e[j] * t;
    MatrixXd f = k * a;
    double psi_new = MulticlassPsi(a, f, y);
    // Step halving, as in the binary case.
    for (int h = 0; h < 30 && psi_new < psi - 1e-12 * std::max(1.0, std::abs(psi)); ++h) {
      a = 0.5 * (a + m.a);
      f = k * a;
      psi_new = MulticlassPsi(a, f, y);
    }
    m.a = a;
    m.f = f;
    cur = MulticlassCurvature(k, m.f);
    const double residual = (m.a - (y - cur.pi)).cwiseAbs().maxCoeff();
    const bool done = residual <= options.gradient_tolerance ||
                      std::abs(psi_new - psi) <= 1e-15 * std::max(1.0, std::abs(psi));
    psi = psi_new;
    if (done) break;
  }
  m.pi = cur.pi;
  m.e = std::move(cur.e);
  m.chol_m = std::move(cur.chol_m);
  m.log_marginal = psi - cur.sum_z - m.chol_m.diagonal().array().log().sum();
  return m;
}

VectorXd MulticlassLogMarginalGradient(const MulticlassLaplaceMode& mode, const MatrixXd& k,
                                       const std::vector<MatrixXd>& dk, const MatrixXd& y) {
  const Eigen::Index n = y.rows(), classes = y.cols();
  const auto lm = mode.chol_m.triangularView<Eigen::Lower>();
  // Diagonal blocks R_cc = E_c - G_c^T G_c (G_c = M^-1 E_c) and the per-sample C x C blocks of
  // Sigma = (K^-1 + W)^-1 = K - K R K: Sigma_{ci,c'i} = delta_cc' (K_ii - (K E_c K)_ii)
  // + U_c(:,i) . U_c'(:,i), U_c = M^-1 E_c K.
  std::vector<MatrixXd> r(classes), u(classes);
  MatrixXd sigma_diag(n, classes);  // (K - K E_c K)_ii
  for (Eigen::Index c = 0; c < classes; ++c) {
    const MatrixXd g = lm.solve(mode.e[c]);
    r[c] = mode.e[c] - g.transpose() * g;
    const MatrixXd ek = mode.e[c] * k;
    sigma_diag.col(c) = k.diagonal() - k.cwiseProduct(ek).colwise().sum().transpose();
    u[c] = lm.solve(ek);
  }
  // s_{i,c} = -1/2 tr(Sigma_i dW_i/df_i^c), W_i = diag(p) - p p^T, dp_a/df_c = p_a (d_ac - p_c):
  // tr(S dW) = sum_a dp_a (S_aa - 2 (S p)_a).
  MatrixXd s(n, classes);
  MatrixXd block(classes, classes);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index c = 0; c < classes; ++c) {
      for (Eigen::Index d = c; d < classes; ++d) {
        block(c, d) = block(d, c) = u[c].col(i).dot(u[d].col(i)) + (c == d ? sigma_diag(i, c) : 0.0);
      }
    }
    const VectorXd p = mode.pi.row(i).transpose();
    const VectorXd h = block.diagonal() - 2.0 * block * p;
    const double ph = p.dot(h);
    for (Eigen::Index c = 0; c < classes; ++c) s(i, c) = -0.5 * p(c) * (h(c) - ph);
  }
  const MatrixXd grad_loglik = y - mode.pi;
  VectorXd grad(static_cast<Eigen::Index>(dk.size()));
  for (std::size_t j = 0; j < dk.size(); ++j) {
    const MatrixXd& kd = dk[j];
    double explicit_part = 0.5 * (mode.a.transpose() * kd * mode.a).trace();
    for (Eigen::Index c = 0; c < classes; ++c) explicit_part -= 0.5 * r[c].cwiseProduct(kd).sum();
    // df^/dtheta = (I + K W)^-1 K' (y - pi) = x - K R x, x = K' (y - pi) (thesis Eq. C.10).
    const MatrixXd x = kd * grad_loglik;
    const MatrixXd df = x - k * ApplyR(mode.e, mode.chol_m, x);
    grad(static_cast<Eigen::Index>(j)) = explicit_part + s.cwiseProduct(df).sum();
  }
  return grad;
}

LatentPrediction PredictMulticlassLatent(const MulticlassLaplaceMode& mode, const MatrixXd& y,
                                         const MatrixXd& k_star, const VectorXd& k_star_star) {
  const Eigen::Index m = k_star.rows(), classes = y.cols();
  LatentPrediction out;
  out.mean = k_star * (y - mode.pi);
  // Algorithm 3.4 lines 6-10: b_c = E_c k*, Sigma_cc' = delta (k** - k*^T b_c) + b_c^T
  // (sum E)^-1 b_c'; with T_c = M^-1 b_c the second term is T_c . T_c'.
  std::vector<MatrixXd> b(classes), t(classes);
  const auto lm = mode.chol_m.triangularView<Eigen::Lower>();
  for (Eigen::Index c = 0; c < classes; ++c) {
    b[c] = mode.e[c] * k_star.transpose();  // n x m
    t[c] = lm.solve(b[c]);
  }
  out.covariance.assign(static_cast<std::size_t>(m), MatrixXd(classes, classes));
  for (Eigen::Index i = 0; i < m; ++i) {
    MatrixXd& cov = out.covariance[static_cast<std::size_t>(i)];
    for (Eigen::Index c = 0; c < classes; ++c) {
      for (Eigen::Index d = c; d < classes; ++d) {
        double v = t[c].col(i).dot(t[d].col(i));
        if (c == d) v += k_star_star(i) - k_star.row(i).dot(b[c].col(i));
        cov(c, d) = cov(d, c) = v;
      }
    }
  }
  return out;
}

MatrixXd StandardNormalDraws(int samples, int classes, std::uint64_t seed) {
  const int half = (std::max(samples, 2) + 1) / 2;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  MatrixXd z(2 * half, classes);
  for (int s = 0; s < half; ++s) {
    for (int c = 0; c < classes; ++c) {
      z(2 * s, c) = normal(rng);
      z(2 * s + 1, c) = -z(2 * s, c);
    }
  }
  return z;
}

MatrixXd ExpectedSoftmax(const LatentPrediction& latent, const MatrixXd& draws) {
  const Eigen::Index m = latent.mean.rows(), classes = latent.mean.cols();
  MatrixXd out(m, classes);
  for (Eigen::Index i = 0; i < m; ++i) {
    Eigen::SelfAdjointEigenSolver<MatrixXd> eig(latent.covariance[static_cast<std::size_t>(i)]);
    const MatrixXd root =
        eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
    MatrixXd f = draws * root.transpose();
    f.rowwise() += latent.mean.row(i);
    out.row(i) = Softmax(f).colwise().mean();
  }
  return out;
}

}  // namespace cb::perception::recognition
