// The Classifier interface's shared parts: input checks, the model file
// (perception/recognition/classify/model_file.h) and group cross-validation
// (cross_validation.h).

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <set>

#include "cell/error.h"
#include "perception/recognition/classify/classifier.h"
#include "perception/recognition/classify/cross_validation.h"
#include "perception/recognition/classify/svm.h"
#include "tests/perception/recognition/blobs.h"

namespace cb::perception::recognition {
namespace {

// 5 classes x 10 items x 21 configurations, like the thesis dataset (5.4.1).
void ThesisLayout(std::vector<int>* groups, std::vector<int>* labels) {
  for (int c = 0; c < 5; ++c)
    for (int item = 0; item < 10; ++item)
      for (int k = 0; k < 21; ++k) {
        groups->push_back(100 * c + item);
        labels->push_back(c);
      }
}

TEST(RecognitionGroupKFold, NoGroupLeaksAndEverySampleIsTestedOncePerRepeat) {
  std::vector<int> groups, labels;
  ThesisLayout(&groups, &labels);
  const auto folds = RepeatedGroupKFold(groups, labels, 5, 10, 3);
  ASSERT_EQ(folds.size(), 50u);
  for (int r = 0; r < 10; ++r) {
    std::vector<int> tested(groups.size(), 0);
    for (int f = 0; f < 5; ++f) {
      const Fold& fold = folds[static_cast<std::size_t>(5 * r + f)];
      std::set<int> train_groups, test_groups;
      for (int i : fold.train) train_groups.insert(groups[i]);
      for (int i : fold.test) {
        test_groups.insert(groups[i]);
        ++tested[i];
      }
      for (int g : test_groups) EXPECT_EQ(train_groups.count(g), 0u) << "group " << g << " leaks";
      EXPECT_EQ(fold.train.size() + fold.test.size(), groups.size());
      // Stratified by group: each test fold holds 2 items of each of the 5 classes.
      EXPECT_EQ(test_groups.size(), 10u);
      std::set<int> classes;
      for (int g : test_groups) classes.insert(g / 100);
      EXPECT_EQ(classes.size(), 5u);
    }
    for (int t : tested) EXPECT_EQ(t, 1);
  }
  // Repeats use different seeds, so the splits differ; the same seed gives the same split.
  EXPECT_NE(folds[0].test, folds[5].test);
  EXPECT_EQ(GroupKFold(groups, labels, 5, 3)[0].test, folds[0].test);
}

TEST(RecognitionGroupKFold, BadInputThrows) {
  std::vector<int> groups{1, 1, 2, 2, 3};
  EXPECT_THROW(GroupKFold(groups, {}, 4, 1), Error);  // more folds than groups
  EXPECT_THROW(GroupKFold(groups, {}, 1, 1), Error);
  EXPECT_THROW(GroupKFold(groups, {0, 1}, 2, 1), Error);
  EXPECT_THROW(RepeatedGroupKFold(groups, {}, 2, 0, 1), Error);
}

TEST(RecognitionCrossValidation, SeparableBlobsScoreOne) {
  const auto b = testing::MakeBlobs(20, 4, 10, 1.0, 3, 0.1);
  std::vector<int> groups, labels;
  for (Eigen::Index i = 0; i < b.y.size(); ++i) {
    groups.push_back(static_cast<int>(i / 4));
    labels.push_back(b.y(i));
  }
  const auto folds = GroupKFold(groups, labels, 5, 1);
  EXPECT_EQ(CrossValidatedAccuracy([] { return std::make_unique<SvmClassifier>(); }, b.x, b.y, folds), 1.0);
}

TEST(RecognitionTrainingChecks, MessagesNameTheProblem) {
  Eigen::MatrixXd x = Eigen::MatrixXd::Random(6, 3);
  Eigen::VectorXi y(6);
  y << 0, 1, 0, 1, 0, 1;
  EXPECT_EQ(CheckTrainingData(x, y, "t"), 2);
  auto message = [&](const Eigen::MatrixXd& xx, const Eigen::VectorXi& yy) {
    try {
      CheckTrainingData(xx, yy, "t");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(x, y.head(5)), "t: 6 feature rows but 5 labels");
  Eigen::VectorXi neg = y;
  neg(0) = -1;
  EXPECT_NE(message(x, neg).find("negative"), std::string::npos);
  EXPECT_NE(message(x, Eigen::VectorXi::Zero(6)).find("at least two classes"), std::string::npos);
  EXPECT_NE(message(Eigen::MatrixXd(0, 3), Eigen::VectorXi(0)).find("empty"), std::string::npos);
}

TEST(RecognitionModelFile, MalformedFilesThrowNamingTheFile) {
  const std::string dir = ::testing::TempDir();
  EXPECT_THROW(LoadClassifier(dir + "no_such_model.cbm", 3, "x"), Error);
  const std::string bad = dir + "bad_model.cbm";
  { std::ofstream(bad) << "hello\n"; }
  try {
    LoadClassifier(bad, 3, "x");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos);
  }
  { std::ofstream(bad) << "clothbench-classifier 1\nclassifier nope\ndimension 3\nfeature_set x\nclasses 2\n"; }
  EXPECT_THROW(LoadClassifier(bad, 3, "x"), Error);
  // A truncated real model.
  const auto b = testing::MakeBlobs(5, 2, 3, 1.0, 1, 0.1);
  SvmClassifier svm;
  svm.Train(b.x, b.y);
  svm.Save(bad, "x");
  EXPECT_THROW(svm.Save(bad, "two words"), Error);
  std::string text;
  {
    std::ifstream in(bad, std::ios::binary);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  { std::ofstream(bad, std::ios::binary) << text.substr(0, text.size() / 2); }
  EXPECT_THROW(LoadClassifier(bad, 3, "x"), Error);
  std::remove(bad.c_str());
  EXPECT_THROW(MakeClassifier("knn"), Error);
}

}  // namespace
}  // namespace cb::perception::recognition
