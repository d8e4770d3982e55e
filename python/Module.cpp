// granlc._granlc: the compiled part of the granlc Python module (docs/python.md). The
// Python front (python/granlc/) turns keywords into parameters and results into dicts.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "core/Error.hpp"
#include "core/Version.hpp"
#include "python/CommandRunner.hpp"
#include "python/DirectEquilibrium.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_granlc, m) {
  m.doc() = "granlc compiled core (docs/python.md)";
  m.attr("__version__") = granlc::kVersion;
  // granlc::InputError (ParameterError included) is a ValueError; NumericalError a RuntimeError.
  py::register_exception<granlc::InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<granlc::NumericalError>(m, "NumericalError", PyExc_RuntimeError);

  m.def(
      "run_command",
      [](const std::vector<std::string>& args) {
        granlc::python::CommandOutput r;
        {
          const py::gil_scoped_release unlocked;
          r = granlc::python::runCommand(args);
        }
        return py::make_tuple(r.status, py::bytes(r.out), py::bytes(r.err));
      },
      py::arg("args"), "run `granlc ARGS...` in this process: (exit status, stdout, stderr)");
  m.def(
      "parameters",
      [](const std::string& name) {
        py::list out;
        for (const granlc::python::ParameterInfo& p : granlc::python::commandParameters(name))
          out.append(py::dict(py::arg("key") = p.key, py::arg("type") = p.type, py::arg("default") = p.defaultText,
                              py::arg("unit") = p.unit, py::arg("help") = p.help, py::arg("choices") = p.choices));
        return out;
      },
      py::arg("command"), "the parameters of a registered command, from its ParameterSet");
  m.def("commands", &granlc::python::commandNames, "the names of the registered commands");
  m.def(
      "direct_equilibrium",
      [](const std::vector<std::pair<std::string, std::string>>& given) {
        granlc::python::DirectResult r = granlc::python::directEquilibrium(given);
        return py::make_tuple(py::str(r.summary), r.data);
      },
      py::arg("given"), "granlc equilibrium without a file: (summary JSON, data dict)");
  m.def("direct_equilibrium_keys", &granlc::python::directEquilibriumKeys);
}
