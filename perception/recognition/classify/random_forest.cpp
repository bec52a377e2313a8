#include "perception/recognition/classify/random_forest.h"

#include <algorithm>

#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include "cell/error.h"

namespace cb::perception::recognition {
namespace {

constexpr const char* kNode = "opencv_ml_rtrees";

cv::Mat ToFloatMat(const Eigen::MatrixXd& x) {
  cv::Mat m(static_cast<int>(x.rows()), static_cast<int>(x.cols()), CV_32F);
  for (int i = 0; i < m.rows; ++i)
    for (int j = 0; j < m.cols; ++j) m.at<float>(i, j) = static_cast<float>(x(i, j));
  return m;
}

}  // namespace

RandomForestClassifier::RandomForestClassifier(RandomForestOptions options) : options_(options) {
  if (options_.trees < 1) throw Error("random-forest: need at least one tree");
}

RandomForestClassifier::~RandomForestClassifier() = default;

void RandomForestClassifier::Train(const Eigen::MatrixXd& features, const Eigen::VectorXi& labels) {
  const int classes = CheckTrainingData(features, labels, kName);
  const int d = static_cast<int>(features.cols());
  cv::Ptr<cv::ml::RTrees> rf = cv::ml::RTrees::create();
  rf->setMaxDepth(options_.max_depth);
  rf->setMinSampleCount(options_.min_samples);
  rf->setRegressionAccuracy(0);
  rf->setUseSurrogates(false);
  rf->setMaxCategories(std::max(2, classes));
  rf->setCVFolds(0);
  rf->setUse1SERule(false);
  rf->setTruncatePrunedTree(false);
  rf->setCalculateVarImportance(false);
  rf->setActiveVarCount(options_.features_per_split > 0 ? options_.features_per_split
                                                        : std::max(1, d / 5));
  rf->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER, options_.trees, 0));
  cv::Mat responses(static_cast<int>(labels.size()), 1, CV_32S);
  for (int i = 0; i < responses.rows; ++i) responses.at<int>(i) = labels(i);
  // Mark every feature ordered and the response categorical (classification).
  cv::Mat var_type(d + 1, 1, CV_8U, cv::Scalar(cv::ml::VAR_ORDERED));
  var_type.at<uchar>(d) = cv::ml::VAR_CATEGORICAL;
  auto data = cv::ml::TrainData::create(ToFloatMat(features), cv::ml::ROW_SAMPLE, responses,
                                        cv::noArray(), cv::noArray(), cv::noArray(), var_type);
  const cv::RNG saved = cv::theRNG();
  cv::setRNGSeed(static_cast<int>(options_.seed & 0x7fffffff));
  const bool ok = rf->train(data);
  cv::theRNG() = saved;
  if (!ok) throw Error(std::string(kName) + ": OpenCV RTrees training failed");
  forest_ = std::shared_ptr<cv::ml::RTrees>(rf);
  SetShape(d, classes);
}

Eigen::MatrixXd RandomForestClassifier::PredictScores(const Eigen::MatrixXd& features) const {
  CheckPredictInput(features);
  cv::Mat votes;
  forest_->getVotes(ToFloatMat(features), votes, 0);
  // Row 0 holds the class labels of the columns; the rest are vote counts per sample.
  Eigen::MatrixXd scores = Eigen::MatrixXd::Zero(features.rows(), classes());
  for (int j = 0; j < votes.cols; ++j) {
    const int label = votes.at<int>(0, j);
    if (label < 0 || label >= classes()) throw Error(std::string(kName) + ": unexpected vote label");
    for (int i = 0; i < static_cast<int>(features.rows()); ++i) scores(i, label) = votes.at<int>(i + 1, j);
  }
  for (Eigen::Index i = 0; i < scores.rows(); ++i) {
    const double total = scores.row(i).sum();
    if (total > 0) scores.row(i) /= total;
  }
  return scores;
}

void RandomForestClassifier::WriteBody(ModelWriter& out) const {
  cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs << kNode << "{";
  forest_->write(fs);
  fs << "}";
  out.Text("opencv_rtrees_yaml", fs.releaseAndGetString());
}

void RandomForestClassifier::ReadBody(ModelReader& in) {
  const std::string yaml = in.Text("opencv_rtrees_yaml");
  cv::Ptr<cv::ml::RTrees> rf = cv::ml::RTrees::create();
  try {
    cv::FileStorage fs(yaml, cv::FileStorage::READ | cv::FileStorage::MEMORY);
    rf->read(fs[kNode]);
  } catch (const cv::Exception& e) {
    throw Error(in.path() + ": cannot read the OpenCV forest: " + e.what());
  }
  if (!rf->isTrained() || rf->getVarCount() != in.header().dimension) {
    throw Error(in.path() + ": the stored forest does not match the header's dimension");
  }
  forest_ = std::shared_ptr<cv::ml::RTrees>(rf);
}

}  // namespace cb::perception::recognition
