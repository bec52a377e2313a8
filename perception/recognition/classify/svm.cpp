#include "perception/recognition/classify/svm.h"

#include <libsvm/svm.h>

#include <cmath>
#include <memory>

#include "cell/error.h"

namespace cb::perception::recognition {
namespace {

void Quiet(const char*) {}

// LIBSVM's sparse rows (index from 1, terminated by -1) for every sample; zeros are skipped.
struct SparseRows {
  std::vector<std::vector<svm_node>> nodes;
  std::vector<svm_node*> rows;
  explicit SparseRows(const Eigen::MatrixXd& x) : nodes(static_cast<std::size_t>(x.rows())) {
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
      auto& r = nodes[static_cast<std::size_t>(i)];
      for (Eigen::Index j = 0; j < x.cols(); ++j) {
        if (x(i, j) != 0.0) r.push_back(svm_node{static_cast<int>(j + 1), x(i, j)});
      }
      r.push_back(svm_node{-1, 0.0});
    }
    for (auto& r : nodes) rows.push_back(r.data());
  }
};

}  // namespace

SvmClassifier::SvmClassifier(SvmOptions options) : options_(options) {
  if (!(options_.c > 0)) throw Error("svm-ova: C must be > 0");
}

void SvmClassifier::Train(const Eigen::MatrixXd& features, const Eigen::VectorXi& labels) {
  const int classes = CheckTrainingData(features, labels, kName);
  const Eigen::Index d = features.cols();
  gamma_ = options_.kernel == SvmKernel::kLinear ? 0.0
           : options_.gamma > 0                  ? options_.gamma
                                                 : 10.0 / static_cast<double>(d);
  svm_set_print_string_function(&Quiet);
  SparseRows sparse(features);
  std::vector<double> y(static_cast<std::size_t>(features.rows()));
  svm_problem problem{static_cast<int>(features.rows()), y.data(), sparse.rows.data()};
  svm_parameter param{};
  param.svm_type = C_SVC;
  param.kernel_type = options_.kernel == SvmKernel::kLinear ? LINEAR : RBF;
  param.gamma = gamma_;
  param.cache_size = 100;
  param.eps = options_.epsilon;
  param.C = options_.c;
  param.shrinking = 1;
  param.probability = 0;
  machines_.clear();
  for (int c = 0; c < classes; ++c) {
    for (Eigen::Index i = 0; i < features.rows(); ++i) y[static_cast<std::size_t>(i)] = labels(i) == c ? 1.0 : -1.0;
    if (const char* err = svm_check_parameter(&problem, &param)) {
      throw Error(std::string(kName) + ": LIBSVM rejected the parameters: " + err);
    }
    std::unique_ptr<svm_model, void (*)(svm_model*)> model(
        svm_train(&problem, &param), [](svm_model* m) { svm_free_and_destroy_model(&m); });
    // LIBSVM's decision value is positive for model->label[0], the first label it met.
    const double sign = model->label[0] == 1 ? 1.0 : -1.0;
    Binary b;
    b.support = Eigen::MatrixXd::Zero(model->l, d);
    b.coef.resize(model->l);
    for (int s = 0; s < model->l; ++s) {
      for (const svm_node* n = model->SV[s]; n->index != -1; ++n) b.support(s, n->index - 1) = n->value;
      b.coef(s) = sign * model->sv_coef[0][s];
    }
    b.rho = sign * model->rho[0];
    // The copy must reproduce LIBSVM's own decision values (checked on a few samples).
    for (Eigen::Index i = 0; i < std::min<Eigen::Index>(features.rows(), 5); ++i) {
      double dec = 0;
      svm_predict_values(model.get(), sparse.rows[static_cast<std::size_t>(i)], &dec);
      if (std::abs(sign * dec - Decision(b, features, i)) > 1e-8 * (1.0 + std::abs(dec))) {
        throw Error(std::string(kName) + ": internal: copied model disagrees with LIBSVM");
      }
    }
    machines_.push_back(std::move(b));
  }
  SetShape(static_cast<int>(d), classes);
}

double SvmClassifier::Decision(const Binary& b, const Eigen::MatrixXd& x, Eigen::Index row) const {
  const Eigen::RowVectorXd xi = x.row(row);
  Eigen::VectorXd k;
  if (options_.kernel == SvmKernel::kLinear) {
    k = b.support * xi.transpose();
  } else {
    k = (-gamma_ * (b.support.rowwise() - xi).rowwise().squaredNorm()).array().exp().matrix();
  }
  return b.coef.dot(k) - b.rho;
}

Eigen::MatrixXd SvmClassifier::PredictScores(const Eigen::MatrixXd& features) const {
  CheckPredictInput(features);
  Eigen::MatrixXd scores(features.rows(), static_cast<Eigen::Index>(machines_.size()));
  for (Eigen::Index i = 0; i < features.rows(); ++i)
    for (std::size_t c = 0; c < machines_.size(); ++c)
      scores(i, static_cast<Eigen::Index>(c)) = Decision(machines_[c], features, i);
  return scores;
}

void SvmClassifier::WriteBody(ModelWriter& out) const {
  out.Scalar("kernel", static_cast<double>(options_.kernel));
  out.Scalar("c", options_.c);
  out.Scalar("gamma", gamma_);
  for (const Binary& b : machines_) {
    out.Matrix("support", b.support);
    out.Matrix("coef", b.coef);
    out.Scalar("rho", b.rho);
  }
}

void SvmClassifier::ReadBody(ModelReader& in) {
  const double k = in.Scalar("kernel");
  if (k != 0.0 && k != 1.0) throw Error(in.path() + ": unknown SVM kernel");
  options_.kernel = static_cast<SvmKernel>(static_cast<int>(k));
  options_.c = in.Scalar("c");
  gamma_ = in.Scalar("gamma");
  machines_.clear();
  for (int c = 0; c < in.header().classes; ++c) {
    Binary b;
    b.support = in.Matrix("support");
    b.coef = in.Matrix("coef");
    b.rho = in.Scalar("rho");
    if (b.support.cols() != in.header().dimension || b.coef.size() != b.support.rows()) {
      throw Error(in.path() + ": support vectors of machine " + std::to_string(c) +
                  " do not match the header's dimension");
    }
    machines_.push_back(std::move(b));
  }
}

std::vector<SvmGridPoint> SvmGridSearch(const Eigen::MatrixXd& features,
                                        const Eigen::VectorXi& labels,
                                        const std::vector<Fold>& folds, SvmKernel kernel,
                                        const std::vector<double>& cs,
                                        const std::vector<double>& gammas) {
  if (cs.empty() || gammas.empty()) throw Error("SvmGridSearch: empty grid");
  std::vector<SvmGridPoint> grid;
  for (double c : cs) {
    for (double g : gammas) {
      SvmOptions o;
      o.kernel = kernel;
      o.c = c;
      o.gamma = g;
      const double acc = CrossValidatedAccuracy(
          [&] { return std::make_unique<SvmClassifier>(o); }, features, labels, folds);
      grid.push_back(SvmGridPoint{c, g, acc});
    }
  }
  return grid;
}

SvmGridPoint BestGridPoint(const std::vector<SvmGridPoint>& grid) {
  if (grid.empty()) throw Error("BestGridPoint: empty grid");
  SvmGridPoint best = grid.front();
  for (const SvmGridPoint& p : grid)
    if (p.accuracy > best.accuracy) best = p;
  return best;
}

}  // namespace cb::perception::recognition
