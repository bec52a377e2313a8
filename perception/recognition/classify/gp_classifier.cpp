#include "perception/recognition/classify/gp_classifier.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "cell/error.h"

namespace cb::perception::recognition {

GpClassifier::GpClassifier(GpOptions options) : options_(std::move(options)) {
  kernel_.type = options_.kernel;
  if (options_.draws < 2) throw Error("gp-laplace: need at least 2 predictive draws");
}

Eigen::MatrixXd GpClassifier::OneHot(const Eigen::VectorXi& labels, int classes) {
  Eigen::MatrixXd y = Eigen::MatrixXd::Zero(labels.size(), classes);
  for (Eigen::Index i = 0; i < labels.size(); ++i) y(i, labels(i)) = 1.0;
  return y;
}

std::vector<Eigen::VectorXd> GpClassifier::DefaultStarts(KernelType type,
                                                         const Eigen::MatrixXd& x) {
  std::vector<Eigen::VectorXd> starts;
  if (type == KernelType::kRbf) {
    const Eigen::MatrixXd d2 = SquaredDistances(x, x);
    std::vector<double> d;
    for (Eigen::Index j = 0; j < x.rows(); ++j)
      for (Eigen::Index i = j + 1; i < x.rows(); ++i) d.push_back(d2(i, j));
    double median = 1.0;
    if (!d.empty()) {
      std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
      median = std::sqrt(d[d.size() / 2]);
    }
    if (!(median > 0)) median = 1.0;
    for (double f : {0.5, 1.0, 2.0}) starts.push_back(Eigen::Vector2d(0.0, std::log(f * median)));
  } else {
    double mean_sq = x.rowwise().squaredNorm().mean();
    if (!(mean_sq > 0)) mean_sq = 1.0;
    for (double v : {0.1, 1.0, 10.0}) {
      starts.push_back(Eigen::VectorXd::Constant(1, 0.5 * std::log(v / mean_sq)));
    }
  }
  return starts;
}

double GpClassifier::LogMarginal(const Kernel& kernel, const Eigen::MatrixXd& features,
                                 const Eigen::MatrixXd& one_hot, Eigen::VectorXd* gradient,
                                 const LaplaceOptions& laplace, MulticlassLaplaceMode* warm) {
  const Eigen::MatrixXd k = kernel.Gram(features);
  MulticlassLaplaceMode mode = FindMulticlassMode(k, one_hot, laplace, warm);
  if (gradient != nullptr) {
    *gradient = MulticlassLogMarginalGradient(mode, k, kernel.GramDerivatives(features, k), one_hot);
  }
  const double lq = mode.log_marginal;
  if (warm != nullptr && std::isfinite(lq)) *warm = std::move(mode);
  return lq;
}

void GpClassifier::Train(const Eigen::MatrixXd& features, const Eigen::VectorXi& labels) {
  const int classes = CheckTrainingData(features, labels, kName);
  x_ = features;
  y_ = OneHot(labels, classes);
  search_.clear();
  const int np = Kernel::NumParams(options_.kernel);
  std::vector<Eigen::VectorXd> starts =
      options_.starts.empty() ? DefaultStarts(options_.kernel, x_) : options_.starts;
  for (const Eigen::VectorXd& s : starts) {
    if (s.size() != np) {
      throw Error(std::string(kName) + ": a starting point has " + std::to_string(s.size()) +
                  " parameters, the kernel has " + std::to_string(np));
    }
  }
  if (!options_.optimise) {
    kernel_.log_params = options_.log_params.size() > 0 ? options_.log_params : starts.front();
    if (kernel_.log_params.size() != np) throw Error(std::string(kName) + ": log_params has the wrong size");
  } else {
    double best = -std::numeric_limits<double>::infinity();
    for (const Eigen::VectorXd& s : starts) {
      Kernel trial = kernel_;
      MulticlassLaplaceMode warm;  // empty: the first evaluation starts from f = 0
      auto objective = [&](const Eigen::VectorXd& p, Eigen::VectorXd* g) {
        // Keep the search in a sane box (exp(+-20) of the data scale); outside it the Gram
        // matrix is numerically constant or the identity.
        if ((p.array().abs() > 40.0).any()) return std::numeric_limits<double>::infinity();
        trial.log_params = p;
        Eigen::VectorXd grad;
        const double lq = LogMarginal(trial, x_, y_, &grad, options_.laplace, &warm);
        *g = -grad;
        return std::isfinite(lq) ? -lq : std::numeric_limits<double>::infinity();
      };
      const BfgsResult r = MinimiseBfgs(objective, s, options_.bfgs);
      search_.push_back(GpRestart{s, r.x, -r.value, r.iterations, r.evaluations});
      if (-r.value > best) {  // strict: the first of equal maxima is kept
        best = -r.value;
        kernel_.log_params = r.x;
      }
    }
    if (!std::isfinite(best)) throw Error(std::string(kName) + ": hyper-parameter search failed");
  }
  SetShape(static_cast<int>(features.cols()), classes);
  Fit();
}

void GpClassifier::Fit() {
  mode_ = FindMulticlassMode(kernel_.Gram(x_), y_, options_.laplace);
  draws_ = StandardNormalDraws(options_.draws, static_cast<int>(y_.cols()), options_.seed);
}

LatentPrediction GpClassifier::PredictLatent(const Eigen::MatrixXd& features) const {
  CheckPredictInput(features);
  return PredictMulticlassLatent(mode_, y_, kernel_.Cross(features, x_), kernel_.Diagonal(features));
}

Eigen::MatrixXd GpClassifier::PredictScores(const Eigen::MatrixXd& features) const {
  return ExpectedSoftmax(PredictLatent(features), draws_);
}

void GpClassifier::WriteBody(ModelWriter& out) const {
  out.Scalar("kernel", static_cast<double>(kernel_.type));
  out.Matrix("log_params", kernel_.log_params);
  out.Scalar("draws", options_.draws);
  out.Text("seed", std::to_string(options_.seed));
  out.Matrix("features", x_);
  out.Matrix("one_hot", y_);
}

void GpClassifier::ReadBody(ModelReader& in) {
  const double type = in.Scalar("kernel");
  if (type != 0.0 && type != 1.0) throw Error(in.path() + ": unknown GP kernel " + std::to_string(type));
  kernel_.type = static_cast<KernelType>(static_cast<int>(type));
  options_.kernel = kernel_.type;
  kernel_.log_params = in.Matrix("log_params");
  if (kernel_.log_params.cols() != 1 || kernel_.log_params.size() != Kernel::NumParams(kernel_.type))
    throw Error(in.path() + ": log_params has the wrong size for the kernel");
  const double draws = in.Scalar("draws");
  if (!(draws >= 2 && draws < 1e7)) throw Error(in.path() + ": bad draw count");
  options_.draws = static_cast<int>(draws);
  try {
    options_.seed = std::stoull(in.Text("seed"));
  } catch (const std::logic_error&) {
    throw Error(in.path() + ": bad seed");
  }
  x_ = in.Matrix("features");
  y_ = in.Matrix("one_hot");
  const ModelHeader& h = in.header();
  if (x_.cols() != h.dimension || y_.cols() != h.classes || y_.rows() != x_.rows() ||
      x_.rows() == 0 || !x_.allFinite()) {
    throw Error(in.path() + ": GP training data do not match the header (dimension " +
                std::to_string(h.dimension) + ", classes " + std::to_string(h.classes) + ")");
  }
  Fit();
}

}  // namespace cb::perception::recognition
