#pragma once
// The parts of the clothbench Python module (docs/python.md), one function per area, and the
// helpers they share.

#include <pybind11/pybind11.h>

#include <memory>
#include <nlohmann/json.hpp>

#include "cell/frame.h"
#include "perception/parse.h"

namespace cb::python {

namespace py = pybind11;

void BindCell(py::module_& m);        // camera, frame, actions, outcome, cell, ground truth
void BindPerception(py::module_& m);  // parse and its results
void BindPolicy(py::module_& m);      // observation, decision, policies, run_episode
void BindSuite(py::module_& m);       // run_suite

/// JSON <-> Python objects (dict, list, str, float, int, bool, None) through Python's json.
py::object ToPython(const nlohmann::json& j);
nlohmann::json FromPython(py::handle object, const char* what);

/// The frame and parse handed to Python share the pixels with the C++ objects (cv::Mat is
/// reference counted): copying the structs is cheap.
using FramePtr = std::shared_ptr<Frame>;
using ParsePtr = std::shared_ptr<perception::Parse>;

/// Parses a perception method name; an unknown name is a ValueError naming the accepted ones.
perception::ParseMethod MethodFromName(const std::string& name);

}  // namespace cb::python
