#pragma once
// Covariance functions of the GP classifier, with their derivatives in log-parameter space
// (for the marginal-likelihood gradient, Rasmussen & Williams 2006, section 5.5).
//   RBF (thesis Eq. 6.9, SEiso):  k(x, x') = alpha^2 exp(-|x - x'|^2 / (2 beta^2)),
//                                 log_params = [log alpha, log beta]
//   linear:                       k(x, x') = alpha^2 x^T x',  log_params = [log alpha]
// One kernel (one alpha, one beta) is shared by all C latent functions, as in Eq. 6.9.

#include <vector>

#include <Eigen/Dense>

namespace cb::perception::recognition {

enum class KernelType { kRbf = 0, kLinear = 1 };

struct Kernel {
  KernelType type = KernelType::kRbf;
  Eigen::VectorXd log_params = Eigen::Vector2d(0.0, 0.0);

  static int NumParams(KernelType type) { return type == KernelType::kRbf ? 2 : 1; }
  /// k(a_i, b_j) for rows of a and b.
  Eigen::MatrixXd Cross(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) const;
  /// k(x_i, x_j) over the rows of x (exactly symmetric, exact diagonal).
  Eigen::MatrixXd Gram(const Eigen::MatrixXd& x) const;
  /// k(x_i, x_i).
  Eigen::VectorXd Diagonal(const Eigen::MatrixXd& x) const;
  /// dK/d log_params(j) for each j, given K = Gram(x).
  std::vector<Eigen::MatrixXd> GramDerivatives(const Eigen::MatrixXd& x,
                                               const Eigen::MatrixXd& gram) const;
};

/// |a_i - b_j|^2, clamped at 0.
Eigen::MatrixXd SquaredDistances(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);

}  // namespace cb::perception::recognition
