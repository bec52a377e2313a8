#pragma once
// Laplace approximation for Gaussian-process classification, after Rasmussen & Williams 2006
// ("GPML"), chapter 3, and thesis 6.3.3 with appendices B-C. Docs: docs/recognition.md.
//
//   binary (reference case): logistic likelihood, Algorithm 3.1 (mode) and 3.2 (prediction);
//   multi-class: softmax likelihood with C latent functions, Algorithm 3.3 (mode, using the
//   block structure K = diag(K_c), E_c, M = chol(sum_c E_c)) and Algorithm 3.4 (prediction),
//   the softmax averaged over samples of the predictive latent Gaussian (thesis Eq. 6.8).
//
// All C latent functions share one covariance matrix K (one kernel, thesis Eq. 6.9). The
// approximate log marginal likelihood is GPML Eq. 3.44 with the log-determinant written out:
//   log q(y|X) = -1/2 a^T f + y^T f - sum_i log sum_c exp f_i^c - sum_c z_c - sum_i log M_ii,
// where z_c = sum_i log (L_c)_ii, L_c = chol(I + D_c^1/2 K D_c^1/2), since
// |I + K W| = prod_c |I + D_c^1/2 K D_c^1/2| * |sum_c E_c| for W = D - Pi Pi^T.

#include <cstdint>
#include <vector>

#include <Eigen/Dense>

namespace cb::perception::recognition {

struct LaplaceOptions {
  /// Newton stops when the gradient of the log posterior, K^-1 f - d log p(y|f)/df = a - (y - pi)
  /// (GPML Eq. 3.13/3.34), is below this in every entry, or when the log posterior stops changing
  /// (by less than 1e-15 relative: rounding).
  double gradient_tolerance = 1e-10;
  int max_iterations = 100;
};

// ---- binary: targets t_i in {0, 1} (class 1 = "positive") ----------------------------------

struct BinaryLaplaceMode {
  Eigen::VectorXd f;         ///< posterior mode f^
  Eigen::VectorXd a;         ///< f = K a
  Eigen::VectorXd gradient;  ///< d log p(y|f) / df at f^ = t - sigma(f^)
  Eigen::VectorXd sqrt_w;    ///< W^1/2, W = sigma (1 - sigma)
  Eigen::MatrixXd chol_b;    ///< lower Cholesky factor of B = I + W^1/2 K W^1/2
  double log_marginal = 0;   ///< GPML Eq. 3.32
  int iterations = 0;
};

/// GPML Algorithm 3.1 with the logistic likelihood.
BinaryLaplaceMode FindBinaryMode(const Eigen::MatrixXd& k, const Eigen::VectorXd& targets,
                                 const LaplaceOptions& options = {});

struct BinaryPrediction {
  Eigen::VectorXd mean;         ///< E[f*] = k*^T (t - sigma(f^))
  Eigen::VectorXd variance;     ///< V[f*] = k** - v^T v, v = L \ (W^1/2 k*)
  Eigen::VectorXd probability;  ///< int sigma(z) N(z | mean, variance) dz, Gauss-Hermite (64)
};

/// GPML Algorithm 3.2. `k_star` is m x n (test x training), `k_star_star` the m self-covariances.
BinaryPrediction PredictBinary(const BinaryLaplaceMode& mode, const Eigen::MatrixXd& k_star,
                               const Eigen::VectorXd& k_star_star);

// ---- multi-class: Y is n x C one-hot --------------------------------------------------------

struct MulticlassLaplaceMode {
  Eigen::MatrixXd f;   ///< n x C posterior mode (column c = latent function c)
  Eigen::MatrixXd a;   ///< f = K a, column by column
  Eigen::MatrixXd pi;  ///< softmax of f^, row-wise
  std::vector<Eigen::MatrixXd> e;  ///< E_c = D_c^1/2 (I + D_c^1/2 K D_c^1/2)^-1 D_c^1/2
  Eigen::MatrixXd chol_m;          ///< lower Cholesky factor M of sum_c E_c
  double log_marginal = 0;         ///< log q(y|X, theta), see the header comment
  int iterations = 0;
};

/// GPML Algorithm 3.3. `start` (optional) is a previous mode to start Newton from (its f and a).
MulticlassLaplaceMode FindMulticlassMode(const Eigen::MatrixXd& k, const Eigen::MatrixXd& y,
                                         const LaplaceOptions& options = {},
                                         const MulticlassLaplaceMode* start = nullptr);

/// d log q(y|X, theta) / d theta_j for each dK/dtheta_j in `dk` (shared by all classes), at the
/// mode. Derivation (docs/recognition.md, "Gradient"; thesis appendix C; GPML 5.5.1 for the
/// binary case): explicit part 1/2 a^T K' a - 1/2 tr(R K'), R = W (I + K W)^-1
/// = E - E R^ (sum E_c)^-1 R^T E (GPML Eq. 3.41), plus the implicit part through f^:
/// s^T (I + K W)^-1 K' (y - pi), s_k = -1/2 tr(Sigma dW/df_k), Sigma = (K^-1 + W)^-1.
Eigen::VectorXd MulticlassLogMarginalGradient(const MulticlassLaplaceMode& mode,
                                              const Eigen::MatrixXd& k,
                                              const std::vector<Eigen::MatrixXd>& dk,
                                              const Eigen::MatrixXd& y);

struct LatentPrediction {
  Eigen::MatrixXd mean;                   ///< m x C, mu_c = k*^T (y_c - pi_c) (Eq. 6.6)
  std::vector<Eigen::MatrixXd> covariance;  ///< m of C x C (thesis Eq. 6.7)
};

/// GPML Algorithm 3.4, the latent part. `k_star` is m x n, `k_star_star` has m entries.
LatentPrediction PredictMulticlassLatent(const MulticlassLaplaceMode& mode,
                                         const Eigen::MatrixXd& y, const Eigen::MatrixXd& k_star,
                                         const Eigen::VectorXd& k_star_star);

/// S x C standard normal draws from mt19937_64(seed), in antithetic pairs (z, -z); S is rounded
/// up to even. The same draws are used for every test sample, so a sample's probabilities do
/// not depend on what else is in the batch.
Eigen::MatrixXd StandardNormalDraws(int samples, int classes, std::uint64_t seed);

/// Thesis Eq. 6.8: the softmax averaged over f* = mu + L z for each draw z (L L^T = Sigma, by
/// eigen-decomposition with negative rounding eigenvalues clamped to 0). m x C, rows sum to 1.
Eigen::MatrixXd ExpectedSoftmax(const LatentPrediction& latent, const Eigen::MatrixXd& draws);

/// Row-wise softmax, stable.
Eigen::MatrixXd Softmax(const Eigen::MatrixXd& f);

}  // namespace cb::perception::recognition
