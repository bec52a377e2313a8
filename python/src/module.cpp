// The clothbench Python module (docs/python.md): pybind11 over the cell, perception, policy
// and suite layers. cb::Error becomes clothbench.Error (a RuntimeError) with the same message.

#include <pybind11/pybind11.h>

#include "bindings.h"
#include "cell/error.h"

namespace cb::python {

py::object ToPython(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

nlohmann::json FromPython(py::handle object, const char* what) {
  std::string text;
  try {
    text = py::module_::import("json").attr("dumps")(object).cast<std::string>();
  } catch (py::error_already_set& e) {
    throw py::type_error(std::string(what) +
                         ": expected JSON-like data (dict, list, str, "
                         "number, bool, None): " +
                         e.what());
  }
  return nlohmann::json::parse(text);
}

perception::ParseMethod MethodFromName(const std::string& name) {
  try {
    return perception::ParseMethodFromName(name);
  } catch (const Error& e) {
    throw py::value_error(e.what());
  }
}

}  // namespace cb::python

PYBIND11_MODULE(_clothbench, m) {
  namespace py = pybind11;
  m.doc() =
      "clothbench: cells, frames as numpy arrays, the perception core, policies and "
      "suites (docs/python.md)";
  py::register_exception<cb::Error>(m, "Error", PyExc_RuntimeError);
  cb::python::BindCell(m);
  cb::python::BindPerception(m);
  cb::python::BindPolicy(m);
  cb::python::BindSuite(m);
}
