#include "perception/recognition/classify/bfgs.h"

#include <cmath>

namespace cb::perception::recognition {

BfgsResult MinimiseBfgs(const std::function<double(const Eigen::VectorXd&, Eigen::VectorXd*)>& objective,
                        const Eigen::VectorXd& start, const BfgsOptions& options) {
  const Eigen::Index n = start.size();
  BfgsResult r;
  r.x = start;
  Eigen::VectorXd g(n);
  r.value = objective(r.x, &g);
  ++r.evaluations;
  Eigen::MatrixXd h = Eigen::MatrixXd::Identity(n, n);  // inverse Hessian estimate
  for (r.iterations = 0; r.iterations < options.max_iterations; ++r.iterations) {
    if (!std::isfinite(r.value) || g.lpNorm<Eigen::Infinity>() < options.gradient_tolerance) break;
    Eigen::VectorXd p = -h * g;
    if (p.dot(g) >= 0) {  // not a descent direction: restart from steepest descent
      h.setIdentity();
      p = -g;
    }
    double step = std::min(1.0, options.max_step / std::max(p.norm(), 1e-300));
    Eigen::VectorXd x_new, g_new(n);
    double v_new = 0;
    bool accepted = false;
    for (int k = 0; k < 30; ++k, step *= 0.5) {
      x_new = r.x + step * p;
      v_new = objective(x_new, &g_new);
      ++r.evaluations;
      if (std::isfinite(v_new) && v_new <= r.value + 1e-4 * step * p.dot(g)) {
        accepted = true;
        break;
      }
    }
    if (!accepted) break;
    const Eigen::VectorXd s = x_new - r.x, y = g_new - g;
    const double improvement = r.value - v_new;
    r.x = x_new;
    r.value = v_new;
    g = g_new;
    const double sy = s.dot(y);
    if (sy > 1e-12 * s.norm() * y.norm()) {
      if (r.iterations == 0) h *= sy / y.squaredNorm();  // N&W Eq. 6.20 scaling
      const double rho = 1.0 / sy;
      const Eigen::MatrixXd v = Eigen::MatrixXd::Identity(n, n) - rho * s * y.transpose();
      h = v * h * v.transpose() + rho * s * s.transpose();
    }
    if (improvement <= options.value_tolerance * std::max(1.0, std::abs(r.value))) {
      ++r.iterations;
      break;
    }
  }
  return r;
}

}  // namespace cb::perception::recognition
