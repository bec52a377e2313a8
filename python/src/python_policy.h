#pragma once
// A policy written in Python behind the C++ Policy interface (docs/python.md, "Policies in
// Python"): any object with decide(observation) -> Decision (or an action, or a list of
// actions) and optionally name, reset() and judge(outcomes). The episode loop calls it like a
// built-in policy; each call takes the GIL and the loop runs without it in between.

#include <pybind11/pybind11.h>

#include <memory>
#include <string>

#include "policies/policy.h"

namespace cb::python {

namespace py = pybind11;

/// What a Python policy sees: the observation with the frame and parse held (shallow copies
/// that share the pixels) so the arrays stay valid after the decision.
struct PyObservation {
  std::shared_ptr<Frame> frame;
  std::shared_ptr<perception::Parse> parse;
  bool fresh = true;
  RobotState robot;
  const robot::RobotModel* model = nullptr;  ///< the cell's; valid while its episode runs
  std::vector<Outcome> last_outcomes;
  int iteration = 0;
  bool may_act = true;

  static PyObservation From(const policies::Observation& o);
  /// The C++ observation pointing into this one (for a built-in policy called from Python).
  policies::Observation View() const;
};

/// The C++ policy to run for `object`: the object itself when it is a built-in policy bound to
/// Python, else a PythonPolicy around it. Throws py::type_error when it has no decide().
std::shared_ptr<policies::Policy> PolicyFor(py::object object);

/// A Decision from what a Python decide() returned: a Decision, one action or a list of
/// actions. Throws py::type_error for anything else.
policies::Decision DecisionFrom(py::handle returned, const std::string& policy_name);

}  // namespace cb::python
