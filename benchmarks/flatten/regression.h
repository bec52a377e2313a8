#pragma once
// The CI flatness regression: a short, deterministic subset of the flattening benchmark compared
// with a committed baseline trace (results/flatten8/ci_baseline.json).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace cb::bench {

/// How much worse than the baseline a trial may get before it counts as a regression.
/// Same seed, same machine give identical numbers; the slack absorbs another CPU's rounding.
struct RegressionTolerance {
  double final_global_points = 5.0;  ///< final global flatness may drop this many % points
  int rni_iterations = 2;            ///< RNI to 50 % global may grow by this many iterations
};

/// One trial's verdict.
struct RegressionCheck {
  std::string trial_id;
  bool regressed = false;
  std::string message;  ///< e.g. "exp5/geometry: final global flatness 41.0 % < baseline 52.3 % - 5"
};

/// The baseline of a run folder: the trials' final and best global flatness and RNI, plus the
/// tolerance and the run's metadata.
nlohmann::json MakeRegressionBaseline(const std::string& run_dir, const RegressionTolerance& tol);

/// Compares a run folder with a baseline. A trial missing from the run or failed regresses.
/// Throws cb::Error naming the file when the baseline is unreadable or malformed.
std::vector<RegressionCheck> CompareWithBaseline(const std::string& run_dir,
                                                 const std::string& baseline_path);

}  // namespace cb::bench
