#pragma once
// Random forest by OpenCV ml (cv::ml::RTrees; Debian libopencv-ml-dev), thesis 5.4.2: 2000
// trees, D/5 features tried at each split. Scores are the trees' vote fractions.
// Determinism: OpenCV 4.6's RTrees draws from the thread's cv::theRNG() (measured: two trainings
// after different cv::setRNGSeed calls give different forests), so Train seeds it with
// options.seed and restores the caller's state afterwards; same seed and data, same forest
// (test RecognitionRandomForest.DeterministicWhateverTheGlobalSeed, docs/recognition.md).

#include <cstdint>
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
  std::uint64_t seed = 1;      ///< cv::theRNG() seed during training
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
