#include "sim/perturb.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace cb::sim {

void PerturbState(ClothState* state, Perturbation* p) {
  std::mt19937_64 rng(p->seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  p->rotation = p->max_rotation * u(rng);
  p->shift = {p->max_shift * u(rng), p->max_shift * u(rng)};
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& q : state->positions) c += q.head<2>().cast<double>();
  c /= std::max<size_t>(1, state->positions.size());
  const double cs = std::cos(p->rotation), sn = std::sin(p->rotation);
  for (auto& q : state->positions) {
    const Eigen::Vector2d r = q.head<2>().cast<double>() - c;
    const Eigen::Vector2d n = c + p->shift + Eigen::Vector2d(cs * r.x() - sn * r.y(),
                                                             sn * r.x() + cs * r.y());
    q.x() = static_cast<float>(n.x());
    q.y() = static_cast<float>(n.y());
  }
  for (auto& v : state->velocities) v.setZero();
}

}  // namespace cb::sim
