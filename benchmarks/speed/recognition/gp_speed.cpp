// Speed of the multi-class Laplace GP (docs/recognition.md, "Speed"): training on n samples of
// D-dimensional synthetic features with C classes (default 525 x 539, 5 classes: the thesis'
// 2-fold split, 6.5), at fixed hyper-parameters and with the BFGS hyper-parameter search, and
// prediction per sample (in one batch, and one call per sample). Wall and CPU (process) time.
//
//   gp_speed [n] [D] [C] [--no-search]

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
#include <string>

#include "perception/recognition/classify/gp_classifier.h"

namespace rc = cb::perception::recognition;

namespace {

struct Clock {
  std::chrono::steady_clock::time_point wall = std::chrono::steady_clock::now();
  std::clock_t cpu = std::clock();
  void Report(const char* what, double per = 1.0) const {
    const double w = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall).count();
    const double c = double(std::clock() - cpu) / CLOCKS_PER_SEC;
    std::printf("%-40s wall %9.4f s  cpu %9.4f s%s\n", what, w / per, c / per,
                per != 1.0 ? "  (per sample)" : "");
  }
};

// Histogram-like features: non-negative rows summing to 1, each class drawn around its own
// profile (the same profiles for training and test).
Eigen::MatrixXd Profiles(int classes, int d) {
  std::mt19937_64 rng(7);
  std::gamma_distribution<double> g(1.0, 1.0);
  Eigen::MatrixXd profile(classes, d);
  for (int c = 0; c < classes; ++c)
    for (int j = 0; j < d; ++j) profile(c, j) = 0.5 + g(rng);
  return profile;
}

void MakeFeatures(int n, int d, int classes, std::uint64_t seed, Eigen::MatrixXd* x, Eigen::VectorXi* y) {
  const Eigen::MatrixXd profile = Profiles(classes, d);
  std::mt19937_64 rng(seed);
  x->resize(n, d);
  y->resize(n);
  for (int i = 0; i < n; ++i) {
    const int c = i % classes;
    (*y)(i) = c;
    for (int j = 0; j < d; ++j) (*x)(i, j) = std::gamma_distribution<double>(profile(c, j), 1.0)(rng);
    x->row(i) /= x->row(i).sum();
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // progress lines appear as they are measured
  int n = 525, d = 539, classes = 5;
  bool search = true;
  int positional = 0;
  for (int a = 1; a < argc; ++a) {
    const std::string s = argv[a];
    if (s == "--no-search") {
      search = false;
    } else {
      const int v = std::atoi(argv[a]);
      if (v <= 0) {
        std::fprintf(stderr, "usage: gp_speed [n] [D] [C] [--no-search]\n");
        return 1;
      }
      (positional == 0 ? n : positional == 1 ? d : classes) = v;
      ++positional;
    }
  }
  Eigen::MatrixXd x, xt;
  Eigen::VectorXi y, yt;
  MakeFeatures(n, d, classes, 1, &x, &y);
  MakeFeatures(n, d, classes, 2, &xt, &yt);
  std::printf("n %d, D %d, C %d, Eigen threads %d\n", n, d, classes, Eigen::nbThreads());

  rc::GpOptions fixed;
  fixed.optimise = false;
  const auto starts = rc::GpClassifier::DefaultStarts(rc::KernelType::kRbf, x);
  fixed.log_params = starts[1];
  rc::GpClassifier gp(fixed);
  {
    Clock t;
    gp.Train(x, y);
    t.Report("train, fixed hyper-parameters");
  }
  std::printf("  Newton iterations %d, log q %.4f\n", gp.mode().iterations, gp.mode().log_marginal);
  {
    Clock t;
    const Eigen::VectorXi p = gp.PredictLabels(xt);
    t.Report("predict, one batch of n", n);
    std::printf("  test accuracy %.3f\n", (p.array() == yt.array()).cast<double>().mean());
  }
  {
    const int m = std::min(n, 50);
    Clock t;
    for (int i = 0; i < m; ++i) gp.PredictScores(xt.row(i));
    t.Report("predict, one call per sample", m);
  }
  if (search) {
    rc::GpClassifier full;
    Clock t;
    full.Train(x, y);
    t.Report("train with BFGS search (3 starts)");
    int evaluations = 0;
    for (const auto& r : full.search()) {
      evaluations += r.evaluations;
      std::printf("  start [%s] -> [%s] log q %.4f, %d iterations, %d evaluations\n",
                  std::to_string(r.start(1)).c_str(), std::to_string(r.result(1)).c_str(),
                  r.log_marginal, r.iterations, r.evaluations);
    }
    std::printf("  %d evaluations of log q and its gradient in all\n", evaluations);
    const Eigen::VectorXi p = full.PredictLabels(xt);
    std::printf("  test accuracy %.3f\n", (p.array() == yt.array()).cast<double>().mean());
  }
  return 0;
}
