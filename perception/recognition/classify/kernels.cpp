#include "perception/recognition/classify/kernels.h"

#include <cmath>

namespace cb::perception::recognition {

Eigen::MatrixXd SquaredDistances(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  Eigen::MatrixXd d = (-2.0 * a) * b.transpose();
  d.colwise() += a.rowwise().squaredNorm();
  d.rowwise() += b.rowwise().squaredNorm().transpose();
  return d.cwiseMax(0.0);
}

Eigen::MatrixXd Kernel::Cross(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) const {
  const double alpha2 = std::exp(2.0 * log_params(0));
  if (type == KernelType::kLinear) return alpha2 * (a * b.transpose());
  const double beta2 = std::exp(2.0 * log_params(1));
  return alpha2 * (SquaredDistances(a, b) * (-0.5 / beta2)).array().exp().matrix();
}

Eigen::MatrixXd Kernel::Gram(const Eigen::MatrixXd& x) const {
  Eigen::MatrixXd k = Cross(x, x);
  if (type == KernelType::kRbf) k.diagonal().setConstant(std::exp(2.0 * log_params(0)));
  // Rounding in the product makes k(i,j) and k(j,i) differ in the last bit; average them.
  return 0.5 * (k + k.transpose());
}

Eigen::VectorXd Kernel::Diagonal(const Eigen::MatrixXd& x) const {
  const double alpha2 = std::exp(2.0 * log_params(0));
  if (type == KernelType::kLinear) return alpha2 * x.rowwise().squaredNorm();
  return Eigen::VectorXd::Constant(x.rows(), alpha2);
}

std::vector<Eigen::MatrixXd> Kernel::GramDerivatives(const Eigen::MatrixXd& x,
                                                     const Eigen::MatrixXd& gram) const {
  std::vector<Eigen::MatrixXd> d;
  d.push_back(2.0 * gram);  // d/dlog alpha of alpha^2 (...)
  if (type == KernelType::kRbf) {
    // d/dlog beta of exp(-r^2 / (2 beta^2)) = (r^2 / beta^2) exp(...)
    const double beta2 = std::exp(2.0 * log_params(1));
    Eigen::MatrixXd r2 = SquaredDistances(x, x);
    r2.diagonal().setZero();
    r2 = 0.5 * (r2 + r2.transpose());
    d.push_back(gram.cwiseProduct(r2) / beta2);
  }
  return d;
}

}  // namespace cb::perception::recognition
