#pragma once
// Cross-validation split by group (item id), thesis 5.4.1-5.4.2 (5-fold x 10) and 6.5 (2-fold
// by item): no group is ever in both the training and the test part of a fold, so
// configurations of one garment cannot leak between them.

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Dense>

#include "perception/recognition/classify/classifier.h"

namespace cb::perception::recognition {

struct Fold {
  std::vector<int> train;  ///< sample indices, ascending
  std::vector<int> test;
};

/// k folds over the distinct groups: groups are ordered by their first sample's label, shuffled
/// within each label by mt19937_64(seed), and dealt round-robin, so each fold gets groups of
/// every label where there are enough (stratified by group). `labels` may be empty (no
/// stratification). Throws cb::Error if k < 2, k > number of groups, or sizes differ.
std::vector<Fold> GroupKFold(const std::vector<int>& groups, const std::vector<int>& labels, int k,
                             std::uint64_t seed);

/// `repeats` GroupKFold splits with seeds seed, seed + 1, ... (k * repeats folds in all).
std::vector<Fold> RepeatedGroupKFold(const std::vector<int>& groups, const std::vector<int>& labels,
                                     int k, int repeats, std::uint64_t seed);

Eigen::MatrixXd SelectRows(const Eigen::MatrixXd& m, const std::vector<int>& rows);
Eigen::VectorXi SelectRows(const Eigen::VectorXi& v, const std::vector<int>& rows);

/// Mean accuracy over the folds of a fresh classifier from `make` trained on each fold.
double CrossValidatedAccuracy(const std::function<std::unique_ptr<Classifier>()>& make,
                              const Eigen::MatrixXd& features, const Eigen::VectorXi& labels,
                              const std::vector<Fold>& folds);

}  // namespace cb::perception::recognition
