#include "benchmarks/flatten/regression.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "benchmarks/report/flatten_report.h"
#include "benchmarks/report/trials.h"
#include "cell/error.h"

namespace cb::bench {
namespace fs = std::filesystem;

namespace {

std::vector<report::TrialFigures> RunFigures(const std::string& run_dir) {
  const report::TrialsFile file = report::ReadTrialsJsonl(fs::path(run_dir) / "trials.jsonl");
  std::vector<report::TrialFigures> out;
  for (const auto& t : file.trials) out.push_back(report::ComputeTrialFigures(t, {}));
  return out;
}

std::string Fixed(double v) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(1);
  s << v;
  return s.str();
}

}  // namespace

nlohmann::json MakeRegressionBaseline(const std::string& run_dir, const RegressionTolerance& tol) {
  nlohmann::json trials = nlohmann::json::object();
  for (const auto& f : RunFigures(run_dir)) {
    if (f.status != "ok")
      throw Error(run_dir + ": trial " + f.trial_id + " failed (" + f.failure +
                  "): a baseline must come from a clean run");
    // RNI = time to the method's own global flatness >= 50 %: the first iter where it held,
    // else (censored) the iter of the last record
    const report::EventTime& rni = f.Event("own_global");
    trials[f.trial_id] = {{"final_global", f.final_global},
                          {"best_global", f.best_global},
                          {"rni_global", rni.iter},
                          {"rni_global_censored", rni.censored()},
                          {"halt", f.halt},
                          {"iterations", f.n_iterations}};
  }
  return {{"tolerance",
           {{"final_global_points", tol.final_global_points},
            {"rni_iterations", tol.rni_iterations}}},
          {"run", report::ReadRunJson(fs::path(run_dir) / "run.json")},
          {"trials", trials}};
}

std::vector<RegressionCheck> CompareWithBaseline(const std::string& run_dir,
                                                 const std::string& baseline_path) {
  std::ifstream in(baseline_path);
  if (!in) throw Error(baseline_path + ": cannot open regression baseline");
  nlohmann::json base;
  try {
    base = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw Error(baseline_path + ": not JSON: " + e.what());
  }
  if (!base.contains("trials") || !base["trials"].is_object() || !base.contains("tolerance"))
    throw Error(baseline_path + ": needs objects 'trials' and 'tolerance'");
  RegressionTolerance tol;
  try {
    tol.final_global_points = base["tolerance"].at("final_global_points").get<double>();
    tol.rni_iterations = base["tolerance"].at("rni_iterations").get<int>();
  } catch (const nlohmann::json::exception& e) {
    throw Error(baseline_path + ": field 'tolerance': " + e.what());
  }
  const auto figures = RunFigures(run_dir);
  std::vector<RegressionCheck> checks;
  for (const auto& [id, b] : base["trials"].items()) {
    RegressionCheck c;
    c.trial_id = id;
    const report::TrialFigures* f = nullptr;
    for (const auto& x : figures)
      if (x.trial_id == id) f = &x;
    const double b_final = b.at("final_global").get<double>();
    const int b_rni = b.at("rni_global").get<int>();
    const bool b_censored = b.value("rni_global_censored", false);
    std::ostringstream msg;
    msg << id << ": ";
    if (!f) {
      c.regressed = true;
      msg << "missing from the run";
    } else if (f->status != "ok") {
      c.regressed = true;
      msg << "failed: " << f->failure;
    } else {
      const bool worse_final = !(f->final_global >= b_final - tol.final_global_points);
      // censoring-aware: a baseline that reached the level regresses when the run reaches it
      // more than the tolerance later or not at all; a censored baseline has no RNI to lose
      const report::EventTime& rni = f->Event("own_global");
      const bool worse_rni =
          !b_censored && (!rni.reached || rni.iter > b_rni + tol.rni_iterations);
      c.regressed = worse_final || worse_rni;
      msg << "final global flatness " << Fixed(f->final_global) << " % (baseline "
          << Fixed(b_final) << " %, may drop " << Fixed(tol.final_global_points) << "), RNI "
          << (rni.reached ? std::to_string(rni.iter)
                          : "not reached by iteration " + std::to_string(rni.iter))
          << " (baseline "
          << (b_censored ? "not reached by iteration " + std::to_string(b_rni)
                         : std::to_string(b_rni))
          << ", may grow " << tol.rni_iterations << ")";
      if (worse_final) msg << " -- FINAL GLOBAL FLATNESS REGRESSED";
      if (worse_rni) msg << " -- RNI REGRESSED";
    }
    c.message = msg.str();
    checks.push_back(c);
  }
  if (checks.empty()) throw Error(baseline_path + ": baseline has no trials");
  return checks;
}

}  // namespace cb::bench
