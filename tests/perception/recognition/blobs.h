#pragma once
// Synthetic Gaussian blobs for the classifier tests: class c has mean `separation` * e_c (in
// the first C coordinates) and isotropic noise of standard deviation `noise` in D dimensions.

#include <cstdint>
#include <random>

#include <Eigen/Dense>

namespace cb::perception::recognition::testing {

struct Blobs {
  Eigen::MatrixXd x;
  Eigen::VectorXi y;
};

inline Blobs MakeBlobs(int per_class, int classes, int dims, double separation, std::uint64_t seed,
                       double noise = 1.0) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Blobs b;
  b.x.resize(per_class * classes, dims);
  b.y.resize(per_class * classes);
  for (int i = 0; i < per_class * classes; ++i) {
    const int c = i % classes;  // interleaved, so any prefix has every class
    b.y(i) = c;
    for (int j = 0; j < dims; ++j) b.x(i, j) = noise * normal(rng) + (j == c ? separation : 0.0);
  }
  return b;
}

inline double Accuracy(const Eigen::VectorXi& predicted, const Eigen::VectorXi& truth) {
  return (predicted.array() == truth.array()).cast<double>().mean();
}

}  // namespace cb::perception::recognition::testing
