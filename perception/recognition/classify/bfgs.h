#pragma once
// A small BFGS minimiser (Nocedal & Wright 2006, Algorithm 6.1) with a backtracking Armijo line
// search; the inverse-Hessian update is skipped when the curvature condition s^T y > 0 fails.
// Used for the GP hyper-parameters (thesis 6.3.4: BFGS from several starting points).

#include <functional>

#include <Eigen/Dense>

namespace cb::perception::recognition {

struct BfgsOptions {
  int max_iterations = 40;
  double gradient_tolerance = 1e-3;  ///< stop when |g|_inf < this
  double value_tolerance = 1e-7;     ///< or when the value improves by less (relative)
  double max_step = 2.0;             ///< longest first trial step (in parameter units)
};

struct BfgsResult {
  Eigen::VectorXd x;
  double value = 0;
  int iterations = 0;
  int evaluations = 0;
};

/// Minimises `objective(x, &gradient)`; a non-finite value is treated as "too far" by the line
/// search.
BfgsResult MinimiseBfgs(const std::function<double(const Eigen::VectorXd&, Eigen::VectorXd*)>& objective,
                        const Eigen::VectorXd& start, const BfgsOptions& options = {});

}  // namespace cb::perception::recognition
