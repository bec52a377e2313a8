// Recognition experiments (group_cv.h; docs/recognition.md "Experiments").

#include "perception/recognition/experiment/group_cv.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cell/error.h"
#include "perception/recognition/classify/cross_validation.h"
#include "perception/recognition/classify/gp_classifier.h"
#include "perception/recognition/classify/random_forest.h"
#include "perception/recognition/classify/svm.h"

namespace cb::perception::recognition {

const std::vector<std::string>& ExperimentClassifiers() {
  static const std::vector<std::string> k{"svm-linear", "svm-rbf", "rf", "gp", "gp-linear"};
  return k;
}

std::unique_ptr<Classifier> MakeExperimentClassifier(const std::string& name) {
  if (name == "svm-linear" || name == "svm-rbf") {
    SvmOptions o;
    o.kernel = name == "svm-rbf" ? SvmKernel::kRbf : SvmKernel::kLinear;
    return std::make_unique<SvmClassifier>(o);
  }
  if (name == "rf") return std::make_unique<RandomForestClassifier>();
  if (name == "gp" || name == "gp-rbf" || name == "gp-linear") {
    GpOptions o;
    o.kernel = name == "gp-linear" ? KernelType::kLinear : KernelType::kRbf;
    return std::make_unique<GpClassifier>(o);
  }
  std::string known;
  for (const std::string& k : ExperimentClassifiers()) known += (known.empty() ? "" : ", ") + k;
  throw Error("unknown classifier '" + name + "' (known: " + known + ")");
}

Eigen::MatrixXd SelectBlocks(const FeatureTable& table, const std::vector<std::string>& blocks) {
  if (blocks.empty()) throw Error("no feature block selected");
  std::map<std::string, std::pair<int, int>> where;  // name -> (offset, dimension)
  int offset = 0;
  std::string have;
  for (const FeatureBlock& b : table.layout.blocks) {
    where[b.name] = {offset, b.dimension};
    offset += b.dimension;
    have += (have.empty() ? "" : ", ") + b.name;
  }
  if (offset != table.values.cols())
    throw Error("feature table: layout " + table.layout.ToString() + " has " +
                std::to_string(offset) + " values, the rows " +
                std::to_string(table.values.cols()));
  int dim = 0;
  std::vector<std::pair<int, int>> cols;
  for (const FeatureBlock& b : table.layout.blocks)  // the file's order
    if (std::find(blocks.begin(), blocks.end(), b.name) != blocks.end()) {
      cols.push_back(where[b.name]);
      dim += b.dimension;
    }
  for (const std::string& b : blocks)
    if (!where.count(b))
      throw Error("feature block '" + b + "' is not in the feature file (its blocks: " + have + ")");
  Eigen::MatrixXd out(table.values.rows(), dim);
  int at = 0;
  for (const auto& [o, d] : cols) {
    out.middleCols(at, d) = table.values.middleCols(o, d);
    at += d;
  }
  return out;
}

std::vector<std::vector<std::string>> BlockStudySets(const FeatureLayout& layout) {
  std::vector<std::vector<std::string>> sets;
  std::vector<std::string> all, global;
  for (const FeatureBlock& b : layout.blocks) {
    all.push_back(b.name);
    if (b.name != "bsp") global.push_back(b.name);
  }
  if (all.size() > 1)
    for (const std::string& b : all) sets.push_back({b});
  if (global.size() >= 2 && global.size() < all.size()) sets.push_back(global);
  sets.push_back(all);
  return sets;
}

std::string BlockSetName(const std::vector<std::string>& blocks) {
  std::string s;
  for (const std::string& b : blocks) s += (s.empty() ? "" : "+") + b;
  return s;
}

Eigen::VectorXi CategoryLabels(const FeatureTable& table, std::vector<int>* categories) {
  std::set<int> distinct(table.categories.begin(), table.categories.end());
  std::vector<int> cats(distinct.begin(), distinct.end());
  Eigen::VectorXi y(table.Rows());
  for (int i = 0; i < table.Rows(); ++i)
    y[i] = static_cast<int>(std::lower_bound(cats.begin(), cats.end(), table.categories[i]) -
                            cats.begin());
  if (categories) *categories = cats;
  return y;
}

Eigen::MatrixXi ConfusionMatrix(const Eigen::VectorXi& truth, const Eigen::VectorXi& predicted,
                                int classes) {
  if (truth.size() != predicted.size())
    throw Error("confusion matrix: " + std::to_string(truth.size()) + " labels but " +
                std::to_string(predicted.size()) + " predictions");
  Eigen::MatrixXi m = Eigen::MatrixXi::Zero(classes, classes);
  for (Eigen::Index i = 0; i < truth.size(); ++i) {
    if (truth[i] < 0 || truth[i] >= classes || predicted[i] < 0 || predicted[i] >= classes)
      throw Error("confusion matrix: label out of 0.." + std::to_string(classes - 1));
    ++m(truth[i], predicted[i]);
  }
  return m;
}

std::vector<ConfidenceBin> ConfidenceBins(const std::vector<double>& confidence,
                                          const std::vector<bool>& correct,
                                          const std::vector<double>& centres, double half_width) {
  if (confidence.size() != correct.size()) throw Error("confidence bins: sizes differ");
  std::vector<ConfidenceBin> bins;
  for (double x : centres) {
    ConfidenceBin b;
    b.centre = x;
    for (size_t i = 0; i < confidence.size(); ++i) {
      if (confidence[i] >= x - half_width && confidence[i] < x + half_width) {
        ++b.n_in;
        b.correct_in += correct[i];
      }
      if (confidence[i] > x) {
        ++b.n_above;
        b.correct_above += correct[i];
      }
    }
    bins.push_back(b);
  }
  return bins;
}

double StudentT975(int dof) {
  static const double t[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262,
                             2.228,  2.201, 2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101,
                             2.093,  2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052,
                             2.048,  2.045, 2.042};
  if (dof < 1) throw Error("t quantile: dof < 1");
  return dof <= 30 ? t[dof - 1] : 1.96 + 2.4 / dof;  // 1.96 + ~g1/dof beyond the table
}

std::vector<double> CvResult::PerClassAccuracy() const {
  std::vector<double> a;
  for (int c = 0; c < confusion.rows(); ++c) {
    const int n = confusion.row(c).sum();
    a.push_back(n ? static_cast<double>(confusion(c, c)) / n : std::nan(""));
  }
  return a;
}

CvResult RunGroupCv(const Eigen::MatrixXd& features, const Eigen::VectorXi& labels,
                    const std::vector<int>& items, const CvOptions& o,
                    const std::string& feature_set_name) {
  if (features.rows() != labels.size() || static_cast<size_t>(labels.size()) != items.size())
    throw Error("cross-validation: " + std::to_string(features.rows()) + " rows, " +
                std::to_string(labels.size()) + " labels, " + std::to_string(items.size()) +
                " item ids");
  if (o.repeats < 1) throw Error("cross-validation: repeats must be >= 1");
  MakeExperimentClassifier(o.classifier);  // a bad name fails before any work
  CvResult r;
  r.feature_set = feature_set_name;
  r.samples = static_cast<int>(features.rows());
  r.items = static_cast<int>(std::set<int>(items.begin(), items.end()).size());
  r.classes = labels.size() ? labels.maxCoeff() + 1 : 0;
  r.dimension = static_cast<int>(features.cols());
  r.confusion = Eigen::MatrixXi::Zero(r.classes, r.classes);
  const std::vector<int> lab(labels.data(), labels.data() + labels.size());
  for (int rep = 0; rep < o.repeats; ++rep) {
    const std::vector<Fold> folds = GroupKFold(items, lab, o.folds, o.seed + rep);
    int right = 0, total = 0;
    for (const Fold& f : folds) {
      const Eigen::VectorXi ytr = SelectRows(labels, f.train);
      // A fold whose training part lacks a class cannot train a C-class model: say so.
      for (int c = 0; c < r.classes; ++c)
        if (!(ytr.array() == c).any())
          throw Error("cross-validation: a training fold has no sample of class " +
                      std::to_string(c) + " (too few items per class for " +
                      std::to_string(o.folds) + " folds)");
      auto model = MakeExperimentClassifier(o.classifier);
      model->Train(SelectRows(features, f.train), ytr);
      const Eigen::MatrixXd xte = SelectRows(features, f.test);
      const Eigen::MatrixXd scores = model->PredictScores(xte);
      r.probabilistic = model->ScoresAreProbabilities();
      for (int i = 0; i < scores.rows(); ++i) {
        Eigen::Index best;
        const double conf = scores.row(i).maxCoeff(&best);
        const int truth = labels[f.test[i]];
        ++r.confusion(truth, static_cast<int>(best));
        right += truth == best;
        ++total;
        r.confidence.push_back(conf);
        r.correct.push_back(truth == best);
      }
    }
    r.repeat_accuracy.push_back(static_cast<double>(right) / total);
  }
  const int R = static_cast<int>(r.repeat_accuracy.size());
  double mean = 0;
  for (double a : r.repeat_accuracy) mean += a;
  mean /= R;
  r.mean = mean;
  if (R > 1) {
    double ss = 0;
    for (double a : r.repeat_accuracy) ss += (a - mean) * (a - mean);
    const double half = StudentT975(R - 1) * std::sqrt(ss / (R - 1) / R);
    r.ci_low = mean - half;
    r.ci_high = mean + half;
  } else {
    r.ci_low = r.ci_high = mean;
  }
  return r;
}

void WriteConfusionCsv(const std::string& path, const Eigen::MatrixXi& m,
                       const std::vector<std::string>& names) {
  std::ofstream f(path);
  if (!f) throw Error("cannot write " + path);
  f << "true\\predicted";
  for (const auto& n : names) f << "," << n;
  for (const auto& n : names) f << "," << n << "_pct";
  f << "\n";
  for (int r = 0; r < m.rows(); ++r) {
    f << names[r];
    for (int c = 0; c < m.cols(); ++c) f << "," << m(r, c);
    const double n = m.row(r).sum();
    for (int c = 0; c < m.cols(); ++c) {
      char b[32];
      std::snprintf(b, sizeof(b), "%.1f", n > 0 ? 100.0 * m(r, c) / n : 0.0);
      f << "," << b;
    }
    f << "\n";
  }
  if (!f) throw Error("cannot write " + path);
}

void WriteConfusionPng(const std::string& path, const Eigen::MatrixXi& m,
                       const std::vector<std::string>& names, const std::string& title) {
  const int C = static_cast<int>(m.rows());
  const int cell = 80, left = 110, top = 70;
  cv::Mat img(top + cell * (C + 1) + 20, left + cell * C + 20, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto text = [&](const std::string& s, int x, int y, double scale, cv::Scalar colour) {
    cv::putText(img, s, {x, y}, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
  };
  text(title, 8, 22, 0.55, {0, 0, 0});
  text("rows: true class, columns: predicted (% of row)", 8, 44, 0.42, {60, 60, 60});
  for (int c = 0; c < C; ++c) {
    text(names[c], left + c * cell + 4, top - 6, 0.42, {0, 0, 0});
    text(names[c], 6, top + c * cell + cell / 2 + 5, 0.45, {0, 0, 0});
  }
  text("accuracy", 6, top + C * cell + cell / 2 + 5, 0.45, {0, 0, 0});
  for (int r = 0; r < C; ++r) {
    const double n = m.row(r).sum();
    for (int c = 0; c < C; ++c) {
      const double p = n > 0 ? m(r, c) / n : 0.0;
      const int g = static_cast<int>(std::lround(255 * (1 - p)));
      const cv::Rect box(left + c * cell, top + r * cell, cell, cell);
      cv::rectangle(img, box, r == c ? cv::Scalar(g, 255, g) : cv::Scalar(g, g, 255), cv::FILLED);
      cv::rectangle(img, box, {128, 128, 128}, 1);
      char b[32];
      std::snprintf(b, sizeof(b), "%.1f", 100 * p);
      text(b, box.x + 16, box.y + cell / 2 + 2, 0.55, {0, 0, 0});
      std::snprintf(b, sizeof(b), "(%d)", m(r, c));
      text(b, box.x + 16, box.y + cell / 2 + 22, 0.4, {70, 70, 70});
    }
    const cv::Rect acc(left + r * cell, top + C * cell, cell, cell);
    cv::rectangle(img, acc, {128, 128, 128}, 1);
    char b[32];
    std::snprintf(b, sizeof(b), "%.1f", n > 0 ? 100.0 * m(r, r) / n : 0.0);
    text(b, acc.x + 16, acc.y + cell / 2 + 5, 0.55, {0, 0, 0});
  }
  bool ok = false;
  try {
    ok = cv::imwrite(path, img);
  } catch (const cv::Exception& e) {
    throw Error("cannot write " + path + ": " + e.what());
  }
  if (!ok) throw Error("cannot write " + path);
}

}  // namespace cb::perception::recognition
