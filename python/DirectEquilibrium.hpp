#pragma once
// The Python module's direct path for `equilibrium` (docs/python.md "Design"): the
// command's own computation and layout (cli/EquilibriumResult.hpp) without a process, a
// command line or an HDF5 file, for loops of many calls. The parameters go through the
// config's own ParameterSet (EquilibriumConfig::describe: ranges, choices, messages) and
// validate(), in the order the front end applies them, so errors are the CLI's.
#include <string>
#include <utility>
#include <vector>

#include <pybind11/pybind11.h>

namespace granlc::python {

struct DirectResult {
  std::string summary;     // the command's JSON summary (as `granlc equilibrium --json` prints it)
  pybind11::dict data;     // the result file's datasets and attributes (python/DictSink.hpp)
};

// `given`: (kebab-case key, value as command-line text). Throws granlc::InputError.
DirectResult directEquilibrium(const std::vector<std::pair<std::string, std::string>>& given);

// The keys EquilibriumConfig::describe binds (tests compare them with the command's).
std::vector<std::string> directEquilibriumKeys();

}  // namespace granlc::python
