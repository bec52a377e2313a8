// The suites from Python (docs/python.md, "Suites"): run_suite("flatten8", ...) with the
// built-in policy or a Python one, writing the same run folder (trials.jsonl, tables, plots)
// as `clothbench run flatten8`. The suite runs without the GIL; a Python policy or progress
// callback takes it for each call.

#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "benchmarks/dual_arm/dual_arm_suite.h"
#include "benchmarks/flatten/flatten_suite.h"
#include "bindings.h"
#include "cell/error.h"
#include "cell/io/cell_yaml.h"
#include "python_policy.h"

namespace cb::python {
namespace {

using ProgressFn = std::function<void(int, int, const std::string&, bool)>;

// The policy factory of a run: a Python class or factory (called per trial, so each trial has
// its own object and trials may run on several threads), or one object (reset before each
// trial; one thread only, since two trials would share its state).
// For the dual-arm suites a class or factory is called with the trial's mode ("dual" or
// "single"), for flatten8 with no argument.
std::function<std::unique_ptr<policies::Policy>(const std::string& mode)> FactoryFor(
    py::object policy, int jobs) {
  if (policy.is_none()) return {};
  const bool instance = py::hasattr(policy, "decide") && !py::isinstance<py::type>(policy);
  if (!instance && !PyCallable_Check(policy.ptr()))
    throw py::type_error(
        "run_suite: policy must be an object with decide(observation), a class "
        "or a factory of such objects");
  if (instance && jobs > 1)
    throw py::value_error("run_suite: one policy object cannot run on " + std::to_string(jobs) +
                          " threads; pass its class (or a factory) so each trial gets its own");
  // dropped under the GIL: the last copy may go on a trial's thread
  auto held = std::shared_ptr<py::object>(new py::object(std::move(policy)), [](py::object* o) {
    py::gil_scoped_acquire gil;
    delete o;
  });
  return [held, instance](const std::string& mode) -> std::unique_ptr<policies::Policy> {
    py::gil_scoped_acquire gil;
    py::object object = instance ? *held : mode.empty() ? (*held)() : (*held)(mode);
    std::shared_ptr<policies::Policy> p = PolicyFor(object);
    // the episode takes a unique_ptr: wrap the shared one
    struct Forward : policies::Policy {
      std::shared_ptr<policies::Policy> inner;
      std::string Name() const override { return inner->Name(); }
      void Reset() override { inner->Reset(); }
      policies::Decision Decide(const policies::Observation& o) override {
        return inner->Decide(o);
      }
      nlohmann::json Judge(const std::vector<Outcome>& outcomes) override {
        return inner->Judge(outcomes);
      }
      ~Forward() override {
        py::gil_scoped_acquire g;
        inner.reset();
      }
    };
    auto f = std::make_unique<Forward>();
    f->inner = std::move(p);
    return f;
  };
}

ProgressFn ProgressFor(py::object progress) {
  if (progress.is_none()) return {};
  auto cb = std::shared_ptr<py::object>(new py::object(std::move(progress)), [](py::object* p) {
    py::gil_scoped_acquire gil;
    delete p;
  });
  return [cb](int finished, int total, const std::string& id, bool failed) {
    py::gil_scoped_acquire gil;
    try {
      (*cb)(finished, total, id, failed);
    } catch (py::error_already_set& e) {
      // a broken display must not stop a run: reported like an error in __del__
      e.discard_as_unraisable("clothbench.run_suite progress callback");
    }
  };
}

py::dict Summary(const bench::RunnerSummary& s, const std::string& out) {
  py::dict d;
  d["run"] = s.run;
  d["skipped"] = s.skipped;
  d["failed"] = s.failed;
  d["dir"] = out;
  return d;
}

// The dual-arm suites (benchmarks/dual_arm/dual_arm_suite.h, thesis 4.6.2).
// Checks the suite's options, runs it with the GIL released (the policy and progress callables
// take it back themselves) and drops those callables before the GIL returns, as the run does.
template <typename Options, typename RunFn>
py::dict RunReleased(Options& o, const std::string& out, RunFn run) {
  std::string why;
  if (!o.IsValid(&why)) throw py::value_error("run_suite: " + why);
  bench::RunnerSummary s;
  {
    py::gil_scoped_release release;
    s = run(o, out);
    o.policy_factory = nullptr;
    o.runner.on_trial_done = nullptr;
  }
  return Summary(s, out);
}

py::dict RunDualArm(const std::string& suite, const std::string& out, py::object policy,
                    std::vector<std::string> only, std::optional<int> max_iterations, int jobs,
                    bool resume, bool pictures, bool write_report,
                    const std::optional<std::string>& cell_yaml, py::object progress, int repeats,
                    std::vector<std::string> modes) {
  bench::DualArmSuiteOptions o;
  o.suite = suite;
  o.only = std::move(only);
  if (max_iterations) o.episode.max_iterations = *max_iterations;
  o.repeats = repeats;
  for (const auto& name : modes) {
    try {
      o.modes.push_back(policies::DualArmModeFromName(name));
    } catch (const Error& e) {
      throw py::value_error(e.what());
    }
  }
  o.runner.jobs = jobs;
  o.runner.resume = resume;
  o.pictures = pictures ? "first" : "none";
  o.write_report = write_report;
  if (cell_yaml) io::ReadCellYaml(*cell_yaml, &o.cell);
  o.command_line = "python: clothbench.run_suite('" + suite + "')";
  if (auto f = FactoryFor(std::move(policy), jobs))
    o.policy_factory = [f](policies::DualArmMode mode) {
      return f(policies::DualArmModeName(mode));
    };
  o.runner.on_trial_done = ProgressFor(std::move(progress));
  return RunReleased(o, out, bench::RunDualArmSuite);
}

}  // namespace

void BindSuite(py::module_& m) {
  m.def(
      "run_suite",
      [](const std::string& suite, const std::string& out, py::object policy,
         std::vector<std::string> methods, std::vector<std::string> only,
         std::optional<int> max_iterations, int jobs, const std::string& configs, uint64_t seed,
         bool resume, bool write_strips, bool write_report, std::optional<std::string> cell_yaml,
         py::object progress, int repeats, std::vector<std::string> modes) {
        if (suite == "benchmark8" || suite == "towels" || suite == "garments")
          return RunDualArm(suite, out, std::move(policy), std::move(only), max_iterations, jobs,
                            resume, write_strips, write_report, cell_yaml, std::move(progress),
                            repeats, std::move(modes));
        if (suite != "flatten8")
          throw py::value_error("run_suite: unknown suite '" + suite +
                                "' (expected flatten8, benchmark8, towels or garments)");
        bench::FlattenSuiteOptions o;
        o.configs = configs;
        o.seed = seed;
        o.only = std::move(only);
        if (!methods.empty()) {
          o.methods.clear();
          for (const auto& name : methods) o.methods.push_back(MethodFromName(name));
        }
        if (max_iterations) o.episode.max_iterations = *max_iterations;
        o.runner.jobs = jobs;
        o.runner.resume = resume;
        o.write_strips = write_strips;
        o.write_report = write_report;
        if (cell_yaml) io::ReadCellYaml(*cell_yaml, &o.cell);
        o.command_line = "python: clothbench.run_suite('" + suite + "')";
        if (auto f = FactoryFor(std::move(policy), jobs)) o.policy_factory = [f] { return f(""); };
        o.runner.on_trial_done = ProgressFor(std::move(progress));
        return RunReleased(o, out, bench::RunFlattenSuite);
      },
      py::arg("suite"), py::arg("out"), py::arg("policy") = py::none(),
      py::arg("methods") = std::vector<std::string>{}, py::arg("only") = std::vector<std::string>{},
      py::arg("max_iterations") = std::nullopt, py::arg("jobs") = 1,
      py::arg("configs") = "flatten8", py::arg("seed") = 1, py::arg("resume") = false,
      py::arg("write_strips") = true, py::arg("write_report") = true,
      py::arg("cell_yaml") = std::nullopt, py::arg("progress") = py::none(), py::arg("repeats") = 0,
      py::arg("modes") = std::vector<std::string>{},
      "Runs flatten8 or a dual-arm suite (benchmark8, towels, garments) into `out` as "
      "`clothbench run` does (trials.jsonl, run.json, tables.md, CSVs, plots); policy None = "
      "the suite's built-in policy; max_iterations None = the suite's default. progress(finished, "
      "total, trial_id, failed) is called after each trial. Returns {run, skipped, failed, dir}");
}

}  // namespace cb::python
