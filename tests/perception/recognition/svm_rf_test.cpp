// SVM (LIBSVM, one-versus-all) and random forest (OpenCV RTrees) classifiers
// (perception/recognition/classify/svm.h, random_forest.h).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include <opencv2/core.hpp>

#include "cell/error.h"
#include "perception/recognition/classify/random_forest.h"
#include "perception/recognition/classify/svm.h"
#include "tests/perception/recognition/blobs.h"

namespace cb::perception::recognition {
namespace {

using testing::Accuracy;
using testing::MakeBlobs;

TEST(RecognitionSvm, SeparableBlobsWithDefaultsAndLinear) {
  // Feature scale like the thesis' normalised histograms, where gamma = 10 / D is sensible.
  const auto train = MakeBlobs(15, 5, 20, 1.0, 1, 0.1);
  const auto test = MakeBlobs(40, 5, 20, 1.0, 2, 0.1);
  SvmClassifier rbf;  // C = 10, gamma = 10 / D
  rbf.Train(train.x, train.y);
  EXPECT_DOUBLE_EQ(rbf.gamma(), 10.0 / 20.0);
  EXPECT_EQ(Accuracy(rbf.PredictLabels(test.x), test.y), 1.0);
  SvmOptions o;
  o.kernel = SvmKernel::kLinear;
  SvmClassifier lin(o);
  lin.Train(train.x, train.y);
  EXPECT_EQ(Accuracy(lin.PredictLabels(test.x), test.y), 1.0);
  EXPECT_FALSE(lin.ScoresAreProbabilities());
}

// One-versus-all: column c of the scores is the machine "class c against the rest"; trained on
// its own as a 2-class problem (c -> 1, rest -> 0) it gives the same decision values, and the
// label is their argmax.
TEST(RecognitionSvm, OneVersusAllIsArgmaxOfBinaryMachines) {
  const auto train = MakeBlobs(20, 4, 4, 1.5, 3);  // overlapping: the argmax matters
  const auto test = MakeBlobs(30, 4, 4, 1.5, 4);
  SvmClassifier ova;
  ova.Train(train.x, train.y);
  const Eigen::MatrixXd scores = ova.PredictScores(test.x);
  Eigen::MatrixXd binary(test.x.rows(), 4);
  for (int c = 0; c < 4; ++c) {
    const Eigen::VectorXi y = (train.y.array() == c).cast<int>();
    SvmClassifier one;
    one.Train(train.x, y);
    binary.col(c) = one.PredictScores(test.x).col(1);
  }
  EXPECT_LT((scores - binary).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::VectorXi labels = ova.PredictLabels(test.x);
  for (Eigen::Index i = 0; i < test.x.rows(); ++i) {
    Eigen::Index best;
    binary.row(i).maxCoeff(&best);
    EXPECT_EQ(labels(i), best);
  }
  EXPECT_GT(Accuracy(labels, test.y), 0.4);  // chance is 0.25
}

// Two concentric rings (radius 1 and 2, noise 0.15): a linear-like tiny gamma cannot separate
// them and a huge gamma only memorises, so grouped cross-validation must pick a middle gamma.
TEST(RecognitionSvm, GridSearchPicksTheGoodGammaRegion) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.15);
  std::uniform_real_distribution<double> angle(0.0, 2 * M_PI);
  const int n = 160;
  Eigen::MatrixXd x(n, 2);
  Eigen::VectorXi y(n);
  std::vector<int> groups(n), labels(n);
  for (int i = 0; i < n; ++i) {
    y(i) = labels[i] = i % 2;
    const double r = 1.0 + y(i) + noise(rng), a = angle(rng);
    x(i, 0) = r * std::cos(a);
    x(i, 1) = r * std::sin(a);
    groups[i] = 2 * (i / 8) + y(i);  // "items" of 4 samples of one class
  }
  const auto folds = GroupKFold(groups, labels, 4, 9);
  const std::vector<double> cs{0.1, 10.0}, gammas{1e-4, 1.0, 1e4};
  const auto grid = SvmGridSearch(x, y, folds, SvmKernel::kRbf, cs, gammas);
  ASSERT_EQ(grid.size(), 6u);
  const SvmGridPoint best = BestGridPoint(grid);
  EXPECT_EQ(best.gamma, 1.0);
  EXPECT_GT(best.accuracy, 0.95);
  for (const auto& p : grid) {
    if (p.gamma != 1.0) {
      EXPECT_LT(p.accuracy, 0.8) << "C " << p.c << " gamma " << p.gamma;
    }
  }
}

TEST(RecognitionSvm, ModelFileRoundTripAndBadInput) {
  const auto train = MakeBlobs(10, 3, 6, 2.0, 6);
  const auto test = MakeBlobs(10, 3, 6, 2.0, 7);
  SvmClassifier svm;
  EXPECT_THROW(svm.PredictScores(test.x), Error);
  EXPECT_THROW(svm.Train(train.x, train.y.head(5)), Error);
  svm.Train(train.x, train.y);
  EXPECT_THROW(svm.PredictScores(Eigen::MatrixXd::Zero(1, 7)), Error);
  const std::string path = ::testing::TempDir() + "svm_model.cbm";
  svm.Save(path, "L-S-T-B");
  const auto loaded = LoadClassifier(path, 6, "L-S-T-B");
  EXPECT_EQ(loaded->PredictScores(test.x), svm.PredictScores(test.x));
  EXPECT_THROW(LoadClassifier(path, 6, "BSP"), Error);
  std::remove(path.c_str());
}

RandomForestOptions SmallForest() {
  RandomForestOptions o;
  o.trees = 200;
  return o;
}

TEST(RecognitionRandomForest, SeparableBlobsAndVoteFractions) {
  const auto train = MakeBlobs(15, 5, 20, 1.0, 11, 0.1);
  const auto test = MakeBlobs(40, 5, 20, 1.0, 12, 0.1);
  RandomForestClassifier rf;  // defaults: 2000 trees, D/5 features per split
  rf.Train(train.x, train.y);
  const Eigen::MatrixXd p = rf.PredictScores(test.x);
  EXPECT_LT((p.rowwise().sum().array() - 1.0).abs().maxCoeff(), 1e-12);
  // Vote fractions are multiples of 1/2000.
  EXPECT_LT(((p * 2000.0).array() - (p * 2000.0).array().round()).abs().maxCoeff(), 1e-9);
  EXPECT_EQ(Accuracy(rf.PredictLabels(test.x), test.y), 1.0);
}

// Finding (OpenCV 4.6): RTrees draws from the thread's cv::theRNG(), so two trainings differ
// unless it is seeded; RandomForestClassifier seeds it with its own seed for the training and
// restores it after, so the same seed gives the same forest whatever the caller's RNG state.
TEST(RecognitionRandomForest, DeterministicWhateverTheGlobalSeed) {
  const auto train = MakeBlobs(20, 3, 10, 1.0, 13);
  const auto test = MakeBlobs(30, 3, 10, 1.0, 14);
  cv::setRNGSeed(1);
  RandomForestClassifier a(SmallForest());
  a.Train(train.x, train.y);
  cv::setRNGSeed(12345);
  const double next = cv::theRNG().uniform(0.0, 1.0);
  cv::setRNGSeed(12345);
  RandomForestClassifier b(SmallForest());
  b.Train(train.x, train.y);
  EXPECT_EQ(cv::theRNG().uniform(0.0, 1.0), next);  // the caller's RNG state is restored
  const Eigen::MatrixXd pa = a.PredictScores(test.x);
  EXPECT_EQ(pa, b.PredictScores(test.x));
  // Another seed gives another forest (so the comparison above can fail).
  RandomForestOptions other = SmallForest();
  other.seed = 2;
  RandomForestClassifier c(other);
  c.Train(train.x, train.y);
  EXPECT_NE(pa, c.PredictScores(test.x));
}

TEST(RecognitionRandomForest, ModelFileRoundTripAndBadInput) {
  const auto train = MakeBlobs(10, 3, 6, 2.0, 15);
  const auto test = MakeBlobs(10, 3, 6, 2.0, 16);
  RandomForestClassifier rf(SmallForest());
  Eigen::MatrixXd nan = train.x;
  nan(0, 0) = std::nan("");
  EXPECT_THROW(rf.Train(nan, train.y), Error);
  rf.Train(train.x, train.y);
  const std::string path = ::testing::TempDir() + "rf_model.cbm";
  rf.Save(path, "L-S-T-B");
  const auto loaded = LoadClassifier(path, 6, "L-S-T-B");
  EXPECT_EQ(loaded->Name(), "random-forest");
  EXPECT_EQ(loaded->PredictScores(test.x), rf.PredictScores(test.x));
  EXPECT_THROW(LoadClassifier(path, 539, "L-S-T-B"), Error);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace cb::perception::recognition
