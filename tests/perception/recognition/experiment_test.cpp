// Recognition experiments (perception/recognition/experiment/group_cv.h).

#include "perception/recognition/experiment/group_cv.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <set>

#include <opencv2/imgcodecs.hpp>

#include "cell/error.h"
#include "perception/recognition/classify/cross_validation.h"

namespace cb::perception::recognition {
namespace {

namespace fs = std::filesystem;

// 4 classes x 5 items x 3 configurations; layout a:3, b:2; block a separates the classes
// perfectly (a one-hot of the class), block b is noise.
FeatureTable SeparableTable(int classes = 4, int items = 5, int configs = 3) {
  FeatureTable t;
  t.layout = FeatureLayout::Parse("a:" + std::to_string(classes) + ",b:2");
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0, 0.05);
  const int rows = classes * items * configs;
  t.values.resize(rows, classes + 2);
  int r = 0;
  for (int c = 0; c < classes; ++c)
    for (int i = 0; i < items; ++i)
      for (int m = 0; m < configs; ++m, ++r) {
        t.items.push_back(c * items + i + 1);
        t.categories.push_back(c + 1);
        t.configurations.push_back(m + 1);
        for (int k = 0; k < classes; ++k) t.values(r, k) = (k == c ? 1.0 : 0.0) + n(rng);
        t.values(r, classes) = n(rng);
        t.values(r, classes + 1) = n(rng);
      }
  return t;
}

TEST(RecognitionExperiment, SplitNeverPutsAnItemInBothParts) {
  const FeatureTable t = SeparableTable(5, 6, 7);
  const Eigen::VectorXi y = CategoryLabels(t);
  const std::vector<int> lab(y.data(), y.data() + y.size());
  for (int k : {2, 5}) {
    const auto folds = RepeatedGroupKFold(t.items, lab, k, 10, 1);
    ASSERT_EQ(folds.size(), 10u * k);
    for (const Fold& f : folds) {
      std::set<int> train, test;
      for (int i : f.train) train.insert(t.items[i]);
      for (int i : f.test) test.insert(t.items[i]);
      for (int item : test) EXPECT_EQ(train.count(item), 0u) << "item " << item;
      EXPECT_EQ(f.train.size() + f.test.size(), t.items.size());
      // Stratified by item: every class in every training part.
      std::set<int> classes;
      for (int i : f.train) classes.insert(lab[i]);
      EXPECT_EQ(classes.size(), 5u);
    }
  }
}

TEST(RecognitionExperiment, PerfectClassifierGivesADiagonalConfusionMatrix) {
  const FeatureTable t = SeparableTable();
  const Eigen::VectorXi y = CategoryLabels(t);
  EXPECT_EQ(y[0], 0);
  EXPECT_EQ(y[y.size() - 1], 3);
  // The matrix of predictions equal to the truth is diagonal with the class counts.
  const Eigen::MatrixXi m = ConfusionMatrix(y, y, 4);
  EXPECT_EQ(m, Eigen::MatrixXi(Eigen::VectorXi::Constant(4, 15).asDiagonal()));
  // Row = truth, column = prediction.
  Eigen::VectorXi truth(3), pred(3);
  truth << 0, 0, 1;
  pred << 0, 1, 1;
  const Eigen::MatrixXi a = ConfusionMatrix(truth, pred, 2);
  EXPECT_EQ(a(0, 1), 1);
  EXPECT_EQ(a(1, 0), 0);
  // A linear SVM on the separating block: every prediction right in every repeat.
  CvOptions o;
  o.classifier = "svm-linear";
  o.folds = 5;
  o.repeats = 3;
  const CvResult r = RunGroupCv(SelectBlocks(t, {"a"}), y, t.items, o, "a");
  EXPECT_EQ(r.mean, 1.0);
  EXPECT_EQ(r.ci_low, 1.0);
  EXPECT_EQ(r.samples, 60);
  EXPECT_EQ(r.items, 20);
  EXPECT_EQ(r.confusion.sum(), 60 * 3);  // every sample tested once per repeat
  EXPECT_EQ(r.confusion.diagonal().sum(), 60 * 3);
  for (double v : r.PerClassAccuracy()) EXPECT_EQ(v, 1.0);
  // The GP's probabilities are confidences.
  o.classifier = "gp";
  o.repeats = 1;
  o.folds = 2;
  const CvResult g = RunGroupCv(SelectBlocks(t, {"a"}), y, t.items, o, "a");
  EXPECT_TRUE(g.probabilistic);
  EXPECT_EQ(g.mean, 1.0);
  ASSERT_EQ(g.confidence.size(), 60u);
  for (double c : g.confidence) EXPECT_GT(c, 0.25);
}

TEST(RecognitionExperiment, IntervalAndConfidenceBins) {
  EXPECT_DOUBLE_EQ(StudentT975(9), 2.262);
  EXPECT_DOUBLE_EQ(StudentT975(1), 12.706);
  const std::vector<double> conf{0.3, 0.32, 0.5, 0.9, 0.97};
  const std::vector<bool> ok{false, true, true, true, true};
  const auto bins = ConfidenceBins(conf, ok, {0.3, 0.5, 0.95}, 0.05);
  EXPECT_EQ(bins[0].n_in, 2);
  EXPECT_EQ(bins[0].correct_in, 1);
  EXPECT_EQ(bins[0].n_above, 4);  // > 0.3: 0.32, 0.5, 0.9, 0.97
  EXPECT_EQ(bins[1].n_in, 1);
  EXPECT_EQ(bins[2].n_in, 2);     // [0.9, 1.0) holds 0.9 and 0.97
  EXPECT_EQ(bins[2].n_above, 1);
}

TEST(RecognitionExperiment, BlocksAndStudySets) {
  const FeatureTable t = SeparableTable();
  const Eigen::MatrixXd b = SelectBlocks(t, {"b"});
  ASSERT_EQ(b.cols(), 2);
  EXPECT_EQ(b(7, 1), t.values(7, 5));
  // Blocks come in the file's order whatever the order asked.
  EXPECT_EQ(SelectBlocks(t, {"b", "a"}), t.values);
  const auto sets = BlockStudySets(FeatureLayout::Lstb());
  ASSERT_EQ(sets.size(), 6u);  // lbp, si, tsd, bsp, lbp+si+tsd, all
  EXPECT_EQ(BlockSetName(sets[4]), "lbp+si+tsd");
  EXPECT_EQ(BlockSetName(sets[5]), "lbp+si+tsd+bsp");
  EXPECT_EQ(BlockStudySets(FeatureLayout::Parse("finddd:512")).size(), 1u);
}

TEST(RecognitionExperiment, BadInputGivesClearErrors) {
  const FeatureTable t = SeparableTable();
  try {
    SelectBlocks(t, {"bsp"});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("feature block 'bsp' is not in the feature file (its blocks: a, b)"),
              std::string::npos) << e.what();
  }
  // A feature file of another dimension than expected (a 539-d model and a 6-d file).
  const fs::path dir = fs::temp_directory_path() / ("cb_exp_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "f.csv").string();
  WriteFeatureTable(path, t);
  try {
    ReadFeatureTable(path, FeatureLayout::Lstb());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  // Rows whose width does not match the layout.
  FeatureTable bad = t;
  bad.values.conservativeResize(Eigen::NoChange, 5);
  EXPECT_THROW(SelectBlocks(bad, {"a"}), Error);
  // Unknown classifier; too few items for the folds.
  EXPECT_THROW(MakeExperimentClassifier("knn"), Error);
  CvOptions o;
  o.folds = 30;
  EXPECT_THROW(RunGroupCv(t.values, CategoryLabels(t), t.items, o, "x"), Error);
  o.folds = 2;
  std::vector<int> short_items(t.items.begin(), t.items.end() - 1);
  EXPECT_THROW(RunGroupCv(t.values, CategoryLabels(t), short_items, o, "x"), Error);
  fs::remove_all(dir);
}

TEST(RecognitionExperiment, ConfusionFilesAreWritten) {
  const fs::path dir = fs::temp_directory_path() / ("cb_exp_png_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  Eigen::MatrixXi m(2, 2);
  m << 3, 1, 0, 4;
  WriteConfusionCsv((dir / "c.csv").string(), m, {"x", "y"});
  WriteConfusionPng((dir / "c.png").string(), m, {"x", "y"}, "test");
  std::ifstream f(dir / "c.csv");
  std::string header, row;
  std::getline(f, header);
  std::getline(f, row);
  EXPECT_EQ(header, "true\\predicted,x,y,x_pct,y_pct");
  EXPECT_EQ(row, "x,3,1,75.0,25.0");
  const cv::Mat img = cv::imread((dir / "c.png").string());
  EXPECT_FALSE(img.empty());
  EXPECT_THROW(WriteConfusionPng((dir / "no/such/c.png").string(), m, {"x", "y"}, "t"), Error);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cb::perception::recognition
