// The suites from Python (docs/python.md, "Suites"): run_suite("flatten8", ...) with the
// built-in policy or a Python one, writing the same run folder (trials.jsonl, tables, plots)
// as `clothbench run flatten8`. The suite runs without the GIL; a Python policy or progress
// callback takes it for each call.

#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "benchmarks/flatten/flatten_suite.h"
#include "bindings.h"
#include "cell/io/cell_yaml.h"
#include "python_policy.h"

namespace cb::python {
namespace {

// The policy factory of a run: a Python class or factory (called per trial, so each trial has
// its own object and trials may run on several threads), or one object (reset before each
// trial; one thread only, since two trials would share its state).
std::function<std::unique_ptr<policies::Policy>()> FactoryFor(py::object policy, int jobs) {
  if (policy.is_none()) return {};
  const bool instance = py::hasattr(policy, "decide") && !py::isinstance<py::type>(policy);
  if (!instance && !PyCallable_Check(policy.ptr()))
    throw py::type_error("run_suite: policy must be an object with decide(observation), a class "
                         "or a factory of such objects");
  if (instance && jobs > 1)
    throw py::value_error("run_suite: one policy object cannot run on " + std::to_string(jobs) +
                          " threads; pass its class (or a factory) so each trial gets its own");
  // dropped under the GIL: the last copy may go on a trial's thread
  auto held = std::shared_ptr<py::object>(new py::object(std::move(policy)), [](py::object* o) {
    py::gil_scoped_acquire gil;
    delete o;
  });
  return [held, instance]() -> std::unique_ptr<policies::Policy> {
    py::gil_scoped_acquire gil;
    py::object object = instance ? *held : (*held)();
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

}  // namespace

void BindSuite(py::module_& m) {
  m.def("run_suite",
        [](const std::string& suite, const std::string& out, py::object policy,
           std::vector<std::string> methods, std::vector<std::string> only, int max_iterations,
           int jobs, const std::string& configs, uint64_t seed, bool resume, bool write_strips,
           bool write_report, std::optional<std::string> cell_yaml, py::object progress) {
          if (suite != "flatten8")
            throw py::value_error("run_suite: unknown suite '" + suite +
                                  "' (this binding runs 'flatten8'; see docs/python.md)");
          bench::FlattenSuiteOptions o;
          o.configs = configs;
          o.seed = seed;
          o.only = std::move(only);
          if (!methods.empty()) {
            o.methods.clear();
            for (const auto& name : methods) o.methods.push_back(MethodFromName(name));
          }
          o.episode.max_iterations = max_iterations;
          o.runner.jobs = jobs;
          o.runner.resume = resume;
          o.write_strips = write_strips;
          o.write_report = write_report;
          if (cell_yaml) io::ReadCellYaml(*cell_yaml, &o.cell);
          o.command_line = "python: clothbench.run_suite('" + suite + "')";
          o.policy_factory = FactoryFor(std::move(policy), jobs);
          if (!progress.is_none()) {
            auto cb = std::shared_ptr<py::object>(new py::object(progress), [](py::object* p) {
              py::gil_scoped_acquire gil;
              delete p;
            });
            o.runner.on_trial_done = [cb](int finished, int total, const std::string& id,
                                          bool failed) {
              py::gil_scoped_acquire gil;
              try {
                (*cb)(finished, total, id, failed);
              } catch (py::error_already_set& e) {
                // a broken display must not stop a run: reported like an error in __del__
                e.discard_as_unraisable("clothbench.run_suite progress callback");
              }
            };
          }
          std::string why;
          if (!o.IsValid(&why)) throw py::value_error("run_suite: " + why);
          bench::RunnerSummary s;
          {
            py::gil_scoped_release release;
            s = bench::RunFlattenSuite(o, out);
            o.policy_factory = nullptr;
            o.runner.on_trial_done = nullptr;
          }
          py::dict d;
          d["run"] = s.run;
          d["skipped"] = s.skipped;
          d["failed"] = s.failed;
          d["dir"] = out;
          return d;
        },
        py::arg("suite"), py::arg("out"), py::arg("policy") = py::none(),
        py::arg("methods") = std::vector<std::string>{}, py::arg("only") = std::vector<std::string>{},
        py::arg("max_iterations") = 30, py::arg("jobs") = 1, py::arg("configs") = "flatten8",
        py::arg("seed") = 1, py::arg("resume") = false, py::arg("write_strips") = true,
        py::arg("write_report") = true, py::arg("cell_yaml") = std::nullopt,
        py::arg("progress") = py::none(),
        "Runs a suite into `out` as `clothbench run flatten8` does (trials.jsonl, run.json, "
        "tables.md, CSVs, plots); policy None = the built-in single-arm pull. progress(finished, "
        "total, trial_id, failed) is called after each trial. Returns {run, skipped, failed, dir}");
}

}  // namespace cb::python
