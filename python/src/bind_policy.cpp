// Observations, decisions and policies (docs/python.md, "Policies in Python"), and one episode
// of the C++ loop (benchmarks/episode/episode.h) with any policy.

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "benchmarks/episode/episode.h"
#include "benchmarks/episode/episode_record.h"
#include "benchmarks/flatten/flatten_suite.h"
#include "bindings.h"
#include "cell/error.h"
#include "policies/dual_arm/dual_arm_flattening_policy.h"
#include "policies/flattening/single_arm_policy.h"
#include "python_policy.h"

namespace cb::python {
namespace {

using policies::Decision;
using policies::HaltReason;
using policies::Policy;

HaltReason HaltOf(const std::string& name) {
  try {
    return policies::HaltFromName(name);
  } catch (const Error& e) {
    throw py::value_error(e.what());
  }
}

class PythonPolicy : public Policy {
 public:
  explicit PythonPolicy(py::object object) : object_(std::move(object)) {
    if (!py::hasattr(object_, "decide") || !PyCallable_Check(object_.attr("decide").ptr()))
      throw py::type_error(
          "policy: expected an object with a decide(observation) method, got " +
          py::str(py::type::handle_of(object_).attr("__name__")).cast<std::string>());
    name_ = py::hasattr(object_, "name")
                ? py::str(object_.attr("name")).cast<std::string>()
                : py::str(py::type::handle_of(object_).attr("__name__")).cast<std::string>();
  }
  ~PythonPolicy() override {
    py::gil_scoped_acquire gil;
    object_ = py::object();
  }
  std::string Name() const override { return name_; }
  void Reset() override {
    py::gil_scoped_acquire gil;
    try {
      if (py::hasattr(object_, "reset")) object_.attr("reset")();
    } catch (py::error_already_set& e) {
      throw Error("python policy '" + name_ + "': reset: " + e.what());
    }
  }
  Decision Decide(const policies::Observation& observation) override {
    py::gil_scoped_acquire gil;
    try {
      py::object returned = object_.attr("decide")(PyObservation::From(observation));
      return DecisionFrom(returned, name_);
    } catch (py::error_already_set& e) {
      throw Error("python policy '" + name_ + "': decide: " + e.what());
    } catch (const py::builtin_exception& e) {
      throw Error("python policy '" + name_ + "': decide: " + e.what());
    }
  }
  nlohmann::json Judge(const std::vector<Outcome>& outcomes) override {
    py::gil_scoped_acquire gil;
    try {
      if (!py::hasattr(object_, "judge")) return nlohmann::json::object();
      py::object j = object_.attr("judge")(outcomes);
      return j.is_none() ? nlohmann::json::object() : FromPython(j, "judge");
    } catch (py::error_already_set& e) {
      throw Error("python policy '" + name_ + "': judge: " + e.what());
    } catch (const py::builtin_exception& e) {
      throw Error("python policy '" + name_ + "': judge: " + e.what());
    }
  }

 private:
  py::object object_;
  std::string name_;
};

// A built-in policy bound to Python, kept alive by the Python object while the C++ loop runs.
std::shared_ptr<Policy> Borrowed(py::object object) {
  Policy* p = object.cast<Policy*>();
  auto keep = std::make_shared<py::object>(std::move(object));
  return std::shared_ptr<Policy>(p, [keep](Policy*) mutable {
    py::gil_scoped_acquire gil;
    keep.reset();
  });
}

Decision MakeDecision(const std::vector<Action>& actions, const std::string& halt,
                      const std::string& why, const std::string& kind, bool observe_next,
                      bool stop_on_refusal, py::handle details) {
  Decision d;
  d.actions = actions;
  d.halt = HaltOf(halt);
  d.why = why;
  d.kind = kind;
  d.observe_next = observe_next;
  d.stop_on_refusal = stop_on_refusal;
  d.details = details.is_none() ? nlohmann::json::object() : FromPython(details, "details");
  return d;
}

}  // namespace

PyObservation PyObservation::From(const policies::Observation& o) {
  PyObservation p;
  p.frame = std::make_shared<Frame>(*o.frame);
  p.parse = std::make_shared<perception::Parse>(*o.parse);
  p.fresh = o.fresh;
  p.robot = o.robot;
  p.model = o.model;
  p.last_outcomes = o.last_outcomes;
  p.iteration = o.iteration;
  p.may_act = o.may_act;
  return p;
}

policies::Observation PyObservation::View() const {
  policies::Observation o;
  o.frame = frame.get();
  o.parse = parse.get();
  o.fresh = fresh;
  o.robot = robot;
  o.model = model;
  o.last_outcomes = last_outcomes;
  o.iteration = iteration;
  o.may_act = may_act;
  return o;
}

std::shared_ptr<Policy> PolicyFor(py::object object) {
  if (py::isinstance<Policy>(object)) return Borrowed(std::move(object));
  return std::make_shared<PythonPolicy>(std::move(object));
}

Decision DecisionFrom(py::handle returned, const std::string& policy_name) {
  if (py::isinstance<Decision>(returned)) return returned.cast<Decision>();
  try {
    if (py::isinstance<py::list>(returned) || py::isinstance<py::tuple>(returned)) {
      Decision d;
      d.actions = returned.cast<std::vector<Action>>();
      return d;
    }
    Decision d;
    d.actions.push_back(returned.cast<Action>());
    return d;
  } catch (const py::cast_error&) {
    throw py::type_error(
        "policy '" + policy_name + "': decide() returned " +
        py::str(py::type::handle_of(returned).attr("__name__")).cast<std::string>() +
        "; expected a Decision, an action or a list of actions");
  }
}

void BindPolicy(py::module_& m) {
  py::class_<PyObservation>(m, "Observation", "What a policy sees before a decision")
      .def_readonly("frame", &PyObservation::frame)
      .def_readonly("parse", &PyObservation::parse)
      .def_readonly("fresh", &PyObservation::fresh)
      .def_readonly("robot", &PyObservation::robot)
      .def_readonly("last_outcomes", &PyObservation::last_outcomes)
      .def_readonly("iteration", &PyObservation::iteration)
      .def_readonly("may_act", &PyObservation::may_act)
      .def_property_readonly("has_robot_model",
                             [](const PyObservation& o) { return o.model != nullptr; });

  py::class_<Decision>(m, "Decision", "Actions to execute in order, or a halt with its reason")
      .def(py::init(&MakeDecision), py::arg("actions") = std::vector<Action>{},
           py::arg("halt") = "", py::arg("why") = "", py::arg("kind") = "",
           py::arg("observe_next") = true, py::arg("stop_on_refusal") = true,
           py::arg("details") = py::none(),
           "halt: '' (go on) or a stable name (docs/trials_format.md): 'no_wrinkle', 'target', "
           "'flat', 'no_action', ...")
      .def_readwrite("actions", &Decision::actions)
      .def_property(
          "halt", [](const Decision& d) { return std::string(policies::HaltName(d.halt)); },
          [](Decision& d, const std::string& name) { d.halt = HaltOf(name); })
      .def_readwrite("why", &Decision::why)
      .def_readwrite("kind", &Decision::kind)
      .def_readwrite("observe_next", &Decision::observe_next)
      .def_readwrite("stop_on_refusal", &Decision::stop_on_refusal)
      .def_property(
          "details", [](const Decision& d) { return ToPython(d.details); },
          [](Decision& d, py::handle j) { d.details = FromPython(j, "details"); });

  py::class_<Policy, std::shared_ptr<Policy>>(m, "Policy", "A built-in C++ policy")
      .def_property_readonly("name", &Policy::Name)
      .def("reset", &Policy::Reset)
      .def(
          "decide", [](Policy& p, const PyObservation& o) { return p.Decide(o.View()); },
          py::arg("observation"))
      .def(
          "judge",
          [](Policy& p, const std::vector<Outcome>& outcomes) {
            return ToPython(p.Judge(outcomes));
          },
          py::arg("outcomes"));

  py::class_<policies::SingleArmPullPolicy, Policy, std::shared_ptr<policies::SingleArmPullPolicy>>(
      m, "SingleArmPullPolicy",
      "The built-in single-arm pull (thesis 3.6): one pull per decision, the flatten8 policy")
      .def(py::init([](double metres_per_score, double min_pull, double max_pull, double speed,
                       double grasp_radius, double border_inset,
                       std::optional<double> flatness_target) {
             policies::SingleArmPolicyOptions o;
             o.pull.metres_per_score = metres_per_score;
             o.pull.min_pull = min_pull;
             o.pull.max_pull = max_pull;
             o.pull.speed = speed;
             o.pull.grasp_radius = grasp_radius;
             o.pull.border_inset = border_inset;
             o.flatness_target = flatness_target;
             std::string why;
             if (!o.IsValid(&why)) throw py::value_error("SingleArmPullPolicy: " + why);
             return std::make_shared<policies::SingleArmPullPolicy>(o);
           }),
           py::arg("metres_per_score") = policies::SingleArmOptions{}.metres_per_score,
           py::arg("min_pull") = policies::SingleArmOptions{}.min_pull,
           py::arg("max_pull") = policies::SingleArmOptions{}.max_pull,
           py::arg("speed") = policies::SingleArmOptions{}.speed,
           py::arg("grasp_radius") = policies::SingleArmOptions{}.grasp_radius,
           py::arg("border_inset") = policies::SingleArmOptions{}.border_inset,
           py::arg("flatness_target") = std::optional<double>{});

  py::class_<policies::DualArmFlatteningPolicy, Policy,
             std::shared_ptr<policies::DualArmFlatteningPolicy>>(
      m, "DualArmFlatteningPolicy",
      "The built-in dual-arm flattening (thesis 4.5.2, Alg. 7) with the suites' defaults; mode "
      "'dual' or 'single' (one arm of the dual-arm cell)")
      .def(py::init([](const std::string& mode) {
             policies::DualArmOptions o;
             try {
               o.mode = policies::DualArmModeFromName(mode);
             } catch (const Error& e) {
               throw py::value_error(e.what());
             }
             return std::make_shared<policies::DualArmFlatteningPolicy>(o);
           }),
           py::arg("mode") = "dual");

  m.def(
      "halt_names",
      [] {
        std::vector<std::string> names;
        for (int k = 0; k <= static_cast<int>(HaltReason::kMaxAttempts); ++k)
          names.push_back(policies::HaltName(static_cast<HaltReason>(k)));
        return names;
      },
      "The stable halt reason names ('' = go on)");

  m.def(
      "run_episode",
      [](Cell& cell, py::object policy, const std::string& method, int max_iterations,
         int max_border_pixels, bool referee) {
        std::shared_ptr<Policy> p = PolicyFor(std::move(policy));
        bench::EpisodeOptions eopt;
        eopt.max_iterations = max_iterations;
        eopt.max_border_pixels = max_border_pixels;
        if (!referee) eopt.referee.reset();
        std::string why;
        if (!eopt.IsValid(&why)) throw py::value_error("run_episode: " + why);
        perception::ParseOptions popt;
        popt.method = MethodFromName(method);
        nlohmann::json record;
        {
          py::gil_scoped_release release;
          bench::EpisodeResult r = bench::RunEpisode(
              cell, [&popt](const Frame& f) { return bench::PerceiveForFlattening(f, popt); }, *p,
              eopt);
          record = bench::ToJson(r.record);
          p.reset();  // a Python policy lets go of its object under the GIL itself
        }
        return ToPython(record);
      },
      py::arg("cell"), py::arg("policy"), py::arg("method") = "geometry",
      py::arg("max_iterations") = 30, py::arg("max_border_pixels") = 20, py::arg("referee") = true,
      "One episode of the C++ loop on `cell` with `policy` (a Python object with decide(), or "
      "a built-in policy), perception as in flatten8; returns the trial record as a dict "
      "(docs/trials_format.md)");

  m.def(
      "without_timings",
      [](py::handle record) {
        return ToPython(bench::WithoutTimings(FromPython(record, "record")));
      },
      py::arg("record"), "A trial record without its wall-clock fields (for comparisons)");
}

}  // namespace cb::python
