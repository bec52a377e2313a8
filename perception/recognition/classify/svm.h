#pragma once
// SVM by LIBSVM (Chang & Lin 2011; Debian libsvm-dev), one-versus-all as in thesis 5.3.5:
// C binary C-SVC problems (class c against the rest); the predicted class is the argmax of the
// C decision values. LIBSVM's own multi-class mode is one-versus-one, so it is not used.
// Defaults (thesis 5.4.2): C = 10, RBF with gamma = 10 / D. The support vectors, their
// coefficients and rho are copied out of LIBSVM after training, so prediction and the model
// file need no LIBSVM structures.

#include <cstdint>
#include <vector>

#include "perception/recognition/classify/classifier.h"
#include "perception/recognition/classify/cross_validation.h"

namespace cb::perception::recognition {

enum class SvmKernel { kLinear = 0, kRbf = 1 };

struct SvmOptions {
  SvmKernel kernel = SvmKernel::kRbf;
  double c = 10.0;
  double gamma = 0.0;     ///< RBF k = exp(-gamma |x - x'|^2); <= 0 means 10 / D
  double epsilon = 1e-3;  ///< LIBSVM's stopping tolerance (its default)
};

class SvmClassifier : public Classifier {
 public:
  static constexpr const char* kName = "svm-ova";
  explicit SvmClassifier(SvmOptions options = {});

  std::string Name() const override { return kName; }
  void Train(const Eigen::MatrixXd& features, const Eigen::VectorXi& labels) override;
  /// m x C one-versus-all decision values (positive = "class c" side).
  Eigen::MatrixXd PredictScores(const Eigen::MatrixXd& features) const override;
  bool ScoresAreProbabilities() const override { return false; }
  double gamma() const { return gamma_; }

 protected:
  void WriteBody(ModelWriter& out) const override;
  void ReadBody(ModelReader& in) override;

 private:
  struct Binary {
    Eigen::MatrixXd support;   ///< nSV x D
    Eigen::VectorXd coef;      ///< y_i alpha_i, signed so that > 0 means class c
    double rho = 0;
  };
  double Decision(const Binary& b, const Eigen::MatrixXd& x, Eigen::Index row) const;
  SvmOptions options_;
  double gamma_ = 0;
  std::vector<Binary> machines_;
};

struct SvmGridPoint {
  double c = 0, gamma = 0, accuracy = 0;
};

/// Grid search over (C, gamma) by cross-validated accuracy on `folds` (thesis 5.4.2: C in
/// [0.1, 100], gamma in [0.001, 1]). Returns every point in grid order; the best is the first
/// with the highest accuracy. For the linear kernel pass gammas = {0}.
std::vector<SvmGridPoint> SvmGridSearch(const Eigen::MatrixXd& features,
                                        const Eigen::VectorXi& labels,
                                        const std::vector<Fold>& folds, SvmKernel kernel,
                                        const std::vector<double>& cs,
                                        const std::vector<double>& gammas);
SvmGridPoint BestGridPoint(const std::vector<SvmGridPoint>& grid);

}  // namespace cb::perception::recognition
