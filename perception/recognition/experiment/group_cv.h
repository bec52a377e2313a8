#pragma once
// Recognition experiments on a feature file (thesis 5.4.2 and 6.6): cross-validation split by
// item (classify/cross_validation.h: no item in both the training and the test part), accuracy
// over repeats with a 95 % interval, per-class accuracy, the confusion matrix (Fig. 5.7, Table
// 6.1), per-feature-block runs (Fig. 5.7 / Tables 5.1-5.2) and, for probabilistic classifiers,
// accuracy per confidence interval (Fig. 6.10). docs/recognition.md, "Experiments".

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "perception/recognition/classify/classifier.h"
#include "perception/recognition/features/feature_file.h"

namespace cb::perception::recognition {

/// Classifier names of the experiments: svm-linear, svm-rbf (C = 10, gamma = 10 / D, thesis
/// 5.4.2), rf (2000 trees), gp (RBF, hyper-parameters by maximising log q, thesis 6.3.4),
/// gp-linear. Throws cb::Error naming the known ones for anything else.
std::unique_ptr<Classifier> MakeExperimentClassifier(const std::string& name);
const std::vector<std::string>& ExperimentClassifiers();

/// The columns of the named blocks (in the file's block order) of `table`. Throws cb::Error
/// naming the missing block and the file's blocks.
Eigen::MatrixXd SelectBlocks(const FeatureTable& table, const std::vector<std::string>& blocks);

/// The feature sets of a per-block study: each block alone, the global ones together (every
/// block but bsp, when there are bsp and at least two others: thesis "L-S-T"), all fused.
std::vector<std::vector<std::string>> BlockStudySets(const FeatureLayout& layout);
/// "lbp+si+tsd+bsp".
std::string BlockSetName(const std::vector<std::string>& blocks);

/// Labels 0..C-1 from the table's categories (ascending category numbers -> 0, 1, ...).
Eigen::VectorXi CategoryLabels(const FeatureTable& table, std::vector<int>* categories = nullptr);

/// Row = true class, column = predicted class: counts.
Eigen::MatrixXi ConfusionMatrix(const Eigen::VectorXi& truth, const Eigen::VectorXi& predicted,
                                int classes);

/// Accuracy in confidence bins (thesis Fig. 6.10): for x in `centres`, the accuracy of the
/// predictions whose confidence lies in [x - half_width, x + half_width) and of those above x.
struct ConfidenceBin {
  double centre = 0;
  int n_in = 0, correct_in = 0;      ///< within the interval
  int n_above = 0, correct_above = 0;  ///< confidence > centre
};
std::vector<ConfidenceBin> ConfidenceBins(const std::vector<double>& confidence,
                                          const std::vector<bool>& correct,
                                          const std::vector<double>& centres, double half_width);

struct CvOptions {
  std::string classifier = "svm-rbf";
  int folds = 5;
  int repeats = 10;
  std::uint64_t seed = 1;
};

/// The result of one cross-validated feature set.
struct CvResult {
  std::string feature_set;
  int samples = 0, items = 0, classes = 0, dimension = 0;
  std::vector<double> repeat_accuracy;  ///< pooled accuracy of each repeat (all its test folds)
  double mean = 0, ci_low = 0, ci_high = 0;  ///< mean of the repeats, 95 % t interval
  Eigen::MatrixXi confusion;            ///< summed over all repeats
  std::vector<double> confidence;       ///< max score of each test prediction (probabilistic)
  std::vector<bool> correct;
  bool probabilistic = false;
  /// Per-class accuracy (recall) from the summed confusion matrix.
  std::vector<double> PerClassAccuracy() const;
};

/// Repeated group k-fold on the rows of `features` (items = groups). Throws cb::Error for a
/// bad option (k < 2, more folds than items of some use, repeats < 1).
CvResult RunGroupCv(const Eigen::MatrixXd& features, const Eigen::VectorXi& labels,
                    const std::vector<int>& items, const CvOptions& options,
                    const std::string& feature_set_name);

/// Two-sided 95 % Student-t quantile for `dof` degrees of freedom (dof >= 1).
double StudentT975(int dof);

/// Writes the confusion matrix as CSV (counts and row percentages) and as a PNG picture (row
/// percentages as grey levels with numbers, the per-class accuracy in the bottom row, thesis
/// Fig. 5.7 style). Throws cb::Error naming the file on an I/O failure.
void WriteConfusionCsv(const std::string& path, const Eigen::MatrixXi& confusion,
                       const std::vector<std::string>& class_names);
void WriteConfusionPng(const std::string& path, const Eigen::MatrixXi& confusion,
                       const std::vector<std::string>& class_names, const std::string& title);

}  // namespace cb::perception::recognition
