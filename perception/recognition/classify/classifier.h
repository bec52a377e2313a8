#pragma once
// The common interface of the recognition classifiers (thesis 5.3.5, 5.4.2, 6.3;
// docs/recognition.md). Features are an Eigen matrix, one sample per row; labels are classes
// 0..C-1 and every class must have at least one training sample.

#include <memory>
#include <string>

#include <Eigen/Dense>

#include "perception/recognition/classify/model_file.h"

namespace cb::perception::recognition {

class Classifier {
 public:
  virtual ~Classifier() = default;

  /// The name written in model files ("gp-laplace", "svm-ova", "random-forest").
  virtual std::string Name() const = 0;
  /// Trains on `features` (n x D) and `labels` (n, values 0..C-1, every class present).
  /// Bad input throws cb::Error (see CheckTrainingData).
  virtual void Train(const Eigen::MatrixXd& features, const Eigen::VectorXi& labels) = 0;
  /// m x C scores; larger means more likely. For the GP they are predictive probabilities
  /// (rows sum to 1), for the random forest vote fractions (rows sum to 1), for the SVM the
  /// one-versus-all decision values (not probabilities).
  virtual Eigen::MatrixXd PredictScores(const Eigen::MatrixXd& features) const = 0;
  /// Whether PredictScores gives probabilities.
  virtual bool ScoresAreProbabilities() const = 0;
  /// Row-wise argmax of PredictScores (the lowest class index on ties).
  Eigen::VectorXi PredictLabels(const Eigen::MatrixXd& features) const;

  bool trained() const { return dimension_ > 0; }
  int dimension() const { return dimension_; }
  int classes() const { return classes_; }

  /// Saves the trained model with the tag of the feature set it was trained on.
  void Save(const std::string& path, const std::string& feature_set) const;

 protected:
  /// Called by Train after the checks; records D and C.
  void SetShape(int dimension, int classes) { dimension_ = dimension; classes_ = classes; }
  /// Throws cb::Error unless trained and `features` has D finite columns.
  void CheckPredictInput(const Eigen::MatrixXd& features) const;
  virtual void WriteBody(ModelWriter& out) const = 0;
  virtual void ReadBody(ModelReader& in) = 0;
  friend std::unique_ptr<Classifier> LoadClassifier(const std::string&, int, const std::string&);

 private:
  int dimension_ = 0;
  int classes_ = 0;
};

/// Checks training input: rows == labels, n > 0, D > 0, all finite, labels in 0..C-1 with C =
/// max label + 1 >= 2 and every class present. Returns C. `who` names the caller in messages.
int CheckTrainingData(const Eigen::MatrixXd& features, const Eigen::VectorXi& labels,
                      const std::string& who);

/// An untrained classifier with its default options, by model-file name.
std::unique_ptr<Classifier> MakeClassifier(const std::string& name);

/// Loads a saved model; throws cb::Error if the file is bad, or if it was trained for another
/// feature dimension or feature-set tag than expected.
std::unique_ptr<Classifier> LoadClassifier(const std::string& path, int expected_dimension,
                                           const std::string& expected_feature_set);

}  // namespace cb::perception::recognition
