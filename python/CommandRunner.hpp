#pragma once
// The Python module's general path (docs/python.md "Design"): a registered granlc command
// run in this process through the command-line front end itself (cli/driver/Driver.hpp,
// runGranlc), so that defaults, validation, messages, the TOML --config file and the
// result file are those of the CLI by construction.
#include <string>
#include <vector>

namespace granlc::python {

struct CommandOutput {
  int status = 0;      // the CLI's exit status (cli/driver/Driver.hpp)
  std::string out;     // what the CLI prints on stdout (the --json summary line)
  std::string err;     // what it prints on stderr (warnings, the error line)
};

// runGranlc with argv = {"granlc", args...}.
CommandOutput runCommand(const std::vector<std::string>& args);

// One parameter of a command as its ParameterSet describes it (core/ParameterSet.hpp).
struct ParameterInfo {
  std::string key;      // kebab-case, as on the command line
  std::string type;     // "bool", "int", "float", "string", "list"
  std::string defaultText;
  std::string unit;
  std::string help;
  std::vector<std::string> choices;
};

// The parameters of the registered command `name` (a std::invalid_argument if unknown).
std::vector<ParameterInfo> commandParameters(const std::string& name);

// The names of the registered commands.
std::vector<std::string> commandNames();

}  // namespace granlc::python
