#include "perception/recognition/classify/cross_validation.h"

#include <algorithm>
#include <map>
#include <random>

#include "cell/error.h"

namespace cb::perception::recognition {

std::vector<Fold> GroupKFold(const std::vector<int>& groups, const std::vector<int>& labels, int k,
                             std::uint64_t seed) {
  if (!labels.empty() && labels.size() != groups.size()) {
    throw Error("GroupKFold: " + std::to_string(groups.size()) + " groups but " +
                std::to_string(labels.size()) + " labels");
  }
  // Distinct groups in order of first appearance, with the label of their first sample.
  std::map<int, int> label_of;
  std::vector<int> order;
  for (std::size_t i = 0; i < groups.size(); ++i) {
    if (label_of.emplace(groups[i], labels.empty() ? 0 : labels[i]).second) order.push_back(groups[i]);
  }
  if (k < 2 || k > static_cast<int>(order.size())) {
    throw Error("GroupKFold: k = " + std::to_string(k) + " needs 2 <= k <= number of groups (" +
                std::to_string(order.size()) + ")");
  }
  std::map<int, std::vector<int>> by_label;
  for (int g : order) by_label[label_of[g]].push_back(g);
  std::mt19937_64 rng(seed);
  std::map<int, int> fold_of;
  int next = 0;
  for (auto& [label, gs] : by_label) {
    std::shuffle(gs.begin(), gs.end(), rng);
    for (int g : gs) fold_of[g] = next++ % k;
  }
  std::vector<Fold> folds(static_cast<std::size_t>(k));
  for (std::size_t i = 0; i < groups.size(); ++i) {
    const int f = fold_of[groups[i]];
    for (int j = 0; j < k; ++j) {
      (j == f ? folds[j].test : folds[j].train).push_back(static_cast<int>(i));
    }
  }
  return folds;
}

std::vector<Fold> RepeatedGroupKFold(const std::vector<int>& groups, const std::vector<int>& labels,
                                     int k, int repeats, std::uint64_t seed) {
  if (repeats < 1) throw Error("RepeatedGroupKFold: repeats must be >= 1");
  std::vector<Fold> all;
  for (int r = 0; r < repeats; ++r) {
    std::vector<Fold> f = GroupKFold(groups, labels, k, seed + static_cast<std::uint64_t>(r));
    all.insert(all.end(), f.begin(), f.end());
  }
  return all;
}

Eigen::MatrixXd SelectRows(const Eigen::MatrixXd& m, const std::vector<int>& rows) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(rows.size()), m.cols());
  for (std::size_t i = 0; i < rows.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = m.row(rows[i]);
  return out;
}

Eigen::VectorXi SelectRows(const Eigen::VectorXi& v, const std::vector<int>& rows) {
  Eigen::VectorXi out(static_cast<Eigen::Index>(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) out(static_cast<Eigen::Index>(i)) = v(rows[i]);
  return out;
}

double CrossValidatedAccuracy(const std::function<std::unique_ptr<Classifier>()>& make,
                              const Eigen::MatrixXd& features, const Eigen::VectorXi& labels,
                              const std::vector<Fold>& folds) {
  if (folds.empty()) throw Error("CrossValidatedAccuracy: no folds");
  double sum = 0;
  for (const Fold& fold : folds) {
    std::unique_ptr<Classifier> c = make();
    c->Train(SelectRows(features, fold.train), SelectRows(labels, fold.train));
    const Eigen::VectorXi truth = SelectRows(labels, fold.test);
    sum += (c->PredictLabels(SelectRows(features, fold.test)).array() == truth.array())
               .cast<double>()
               .mean();
  }
  return sum / static_cast<double>(folds.size());
}

}  // namespace cb::perception::recognition
