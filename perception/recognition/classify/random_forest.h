#pragma once
// Random forest by OpenCV ml (cv::ml::RTrees; Debian libopencv-ml-dev), thesis 5.4.2: 2000
// trees, D/5 features tried at each split. Scores are the trees' vote fractions.
// Determinism: OpenCV's RTrees seeds its own generator with a fixed value at every training
// (it does not read cv::theRNG()), so the same data give the same forest; see
// docs/recognition.md and the test RandomForest.DeterministicAndIgnoresGlobalSeed.

#include <memory>

#include "perception/recognition/classify/classifier.h"

namespace cv::ml {
class RTrees;
}

namespace cb::perception::recognition {

struct RandomForestOptions {
  int trees = 2000;
  int features_per_split = 0;  ///< <= 0 means max(1, D / 5)
  int max_depth = 32;          ///< trees are grown to (nearly) pure leaves
  int min_samples = 1;
};

class RandomForestClassifier : public Classifier {
 public:
  static constexpr const char* kName = "random-forest";
  explicit RandomForestClassifier(RandomForestOptions options = {});
  ~RandomForestClassifier() override;

  std::string Name() const override { return kName; }
  void Train(const Eigen::MatrixXd& features, const Eigen::VectorXi& labels) override;
  Eigen::MatrixXd PredictScores(const Eigen::MatrixXd& features) const override;
  bool ScoresAreProbabilities() const override { return true; }

 protected:
  void WriteBody(ModelWriter& out) const override;
  void ReadBody(ModelReader& in) override;

 private:
  RandomForestOptions options_;
  std::shared_ptr<cv::ml::RTrees> forest_;
};

}  // namespace cb::perception::recognition
