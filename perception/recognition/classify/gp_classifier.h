#pragma once
// The multi-class GP classifier of thesis 6.3.3-6.3.4: Laplace approximation (gp_laplace.h),
// one kernel shared by the C latent functions, hyper-parameters by maximising the approximate
// log marginal likelihood with BFGS from several starting points, keeping the best (Fig. 6.3).
// Scores are predictive probabilities (Eq. 6.8).

#include <cstdint>
#include <vector>

#include "perception/recognition/classify/bfgs.h"
#include "perception/recognition/classify/classifier.h"
#include "perception/recognition/classify/gp_laplace.h"
#include "perception/recognition/classify/kernels.h"

namespace cb::perception::recognition {

struct GpOptions {
  KernelType kernel = KernelType::kRbf;
  /// Maximise log q(y|X, theta) over the log kernel parameters; if false, use `log_params`.
  bool optimise = true;
  /// Starting points of the search (log parameters); empty = the defaults from the data scale
  /// (DefaultStarts).
  std::vector<Eigen::VectorXd> starts;
  /// The kernel's log parameters when not optimising; empty = the first default start.
  Eigen::VectorXd log_params;
  /// Draws of the predictive latent for Eq. 6.8 (antithetic pairs) and their seed.
  int draws = 2000;
  std::uint64_t seed = 1;
  LaplaceOptions laplace;
  BfgsOptions bfgs;
};

/// One BFGS run of the hyper-parameter search.
struct GpRestart {
  Eigen::VectorXd start;
  Eigen::VectorXd result;
  double log_marginal = 0;
  int iterations = 0;
  int evaluations = 0;
};

class GpClassifier : public Classifier {
 public:
  static constexpr const char* kName = "gp-laplace";
  explicit GpClassifier(GpOptions options = {});

  std::string Name() const override { return kName; }
  void Train(const Eigen::MatrixXd& features, const Eigen::VectorXi& labels) override;
  Eigen::MatrixXd PredictScores(const Eigen::MatrixXd& features) const override;
  bool ScoresAreProbabilities() const override { return true; }

  /// Predictive mean and covariance of the C latents (Algorithm 3.4, Eq. 6.6-6.7).
  LatentPrediction PredictLatent(const Eigen::MatrixXd& features) const;
  const Kernel& kernel() const { return kernel_; }
  const MulticlassLaplaceMode& mode() const { return mode_; }
  const std::vector<GpRestart>& search() const { return search_; }

  /// log q(y|X, theta) and (if `gradient`) its gradient w.r.t. kernel.log_params, on n x D
  /// features and n x C one-hot targets.
  /// `warm` (optional): Newton starts from warm->a and the new mode is stored there (the
  /// hyper-parameter search passes the previous mode; the result differs only within the
  /// Newton tolerance).
  static double LogMarginal(const Kernel& kernel, const Eigen::MatrixXd& features,
                            const Eigen::MatrixXd& one_hot, Eigen::VectorXd* gradient,
                            const LaplaceOptions& laplace = {},
                            MulticlassLaplaceMode* warm = nullptr);
  /// RBF: log alpha 0 with log beta = log(median pairwise distance x {0.5, 1, 2});
  /// linear: alpha^2 mean |x|^2 in {0.1, 1, 10}.
  static std::vector<Eigen::VectorXd> DefaultStarts(KernelType type, const Eigen::MatrixXd& features);
  static Eigen::MatrixXd OneHot(const Eigen::VectorXi& labels, int classes);

 protected:
  void WriteBody(ModelWriter& out) const override;
  void ReadBody(ModelReader& in) override;

 private:
  void Fit();  // the mode at kernel_ on x_, y_ (from f = 0, so a reload reproduces it exactly)

  GpOptions options_;
  Kernel kernel_;
  Eigen::MatrixXd x_, y_;
  MulticlassLaplaceMode mode_;
  Eigen::MatrixXd draws_;
  std::vector<GpRestart> search_;
};

}  // namespace cb::perception::recognition
