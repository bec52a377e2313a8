#include "perception/recognition/classify/classifier.h"

#include <vector>

#include "cell/error.h"
#include "perception/recognition/classify/gp_classifier.h"
#include "perception/recognition/classify/random_forest.h"
#include "perception/recognition/classify/svm.h"

namespace cb::perception::recognition {

Eigen::VectorXi Classifier::PredictLabels(const Eigen::MatrixXd& features) const {
  const Eigen::MatrixXd scores = PredictScores(features);
  Eigen::VectorXi labels(scores.rows());
  for (Eigen::Index i = 0; i < scores.rows(); ++i) {
    Eigen::Index best = 0;
    scores.row(i).maxCoeff(&best);
    labels(i) = static_cast<int>(best);
  }
  return labels;
}

void Classifier::CheckPredictInput(const Eigen::MatrixXd& features) const {
  if (!trained()) throw Error(Name() + ": predict called before train (or load)");
  if (features.cols() != dimension_) {
    throw Error(Name() + ": features have " + std::to_string(features.cols()) +
                " columns, the model was trained on " + std::to_string(dimension_));
  }
  if (!features.allFinite()) throw Error(Name() + ": features contain NaN or infinity");
}

void Classifier::Save(const std::string& path, const std::string& feature_set) const {
  if (!trained()) throw Error(Name() + ": cannot save an untrained model to " + path);
  if (feature_set.empty() || feature_set.find_first_of(" \n\r\t") != std::string::npos) {
    throw Error(path + ": feature-set tag must be one non-empty word, got '" + feature_set + "'");
  }
  ModelWriter out(path, ModelHeader{Name(), dimension_, feature_set, classes_});
  WriteBody(out);
  out.Close();
}

int CheckTrainingData(const Eigen::MatrixXd& features, const Eigen::VectorXi& labels,
                      const std::string& who) {
  if (features.rows() != labels.size()) {
    throw Error(who + ": " + std::to_string(features.rows()) + " feature rows but " +
                std::to_string(labels.size()) + " labels");
  }
  if (features.rows() == 0 || features.cols() == 0) {
    throw Error(who + ": empty training set (" + std::to_string(features.rows()) + " x " +
                std::to_string(features.cols()) + ")");
  }
  if (!features.allFinite()) throw Error(who + ": training features contain NaN or infinity");
  if (labels.minCoeff() < 0) throw Error(who + ": labels must be 0..C-1, found a negative label");
  const int classes = labels.maxCoeff() + 1;
  if (classes < 2) throw Error(who + ": need at least two classes, labels are all 0");
  std::vector<int> count(static_cast<std::size_t>(classes), 0);
  for (Eigen::Index i = 0; i < labels.size(); ++i) ++count[static_cast<std::size_t>(labels(i))];
  for (int c = 0; c < classes; ++c) {
    if (count[static_cast<std::size_t>(c)] == 0) {
      throw Error(who + ": class " + std::to_string(c) + " has no training samples (labels must be "
                  "0..C-1 with every class present)");
    }
  }
  return classes;
}

std::unique_ptr<Classifier> MakeClassifier(const std::string& name) {
  if (name == GpClassifier::kName) return std::make_unique<GpClassifier>();
  if (name == SvmClassifier::kName) return std::make_unique<SvmClassifier>();
  if (name == RandomForestClassifier::kName) return std::make_unique<RandomForestClassifier>();
  throw Error("unknown classifier '" + name + "' (known: " + GpClassifier::kName + ", " +
              SvmClassifier::kName + ", " + RandomForestClassifier::kName + ")");
}

std::unique_ptr<Classifier> LoadClassifier(const std::string& path, int expected_dimension,
                                           const std::string& expected_feature_set) {
  ModelReader in(path);
  const ModelHeader& h = in.header();
  if (h.dimension != expected_dimension) {
    throw Error(path + ": model is for " + std::to_string(h.dimension) +
                "-dimensional features, expected " + std::to_string(expected_dimension));
  }
  if (h.feature_set != expected_feature_set) {
    throw Error(path + ": model is for feature set '" + h.feature_set + "', expected '" +
                expected_feature_set + "'");
  }
  if (h.classes < 2 || h.dimension < 1) throw Error(path + ": bad class count or dimension");
  std::unique_ptr<Classifier> model;
  try {
    model = MakeClassifier(h.classifier);
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
  model->ReadBody(in);
  in.ExpectEnd();
  model->SetShape(h.dimension, h.classes);
  return model;
}

}  // namespace cb::perception::recognition
