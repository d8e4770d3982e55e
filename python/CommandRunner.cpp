// The general path of the Python module (python/CommandRunner.hpp).
#include "python/CommandRunner.hpp"

#include <memory>
#include <sstream>
#include <stdexcept>

#include "cli/Command.hpp"
#include "cli/driver/Driver.hpp"
#include "core/ParameterSet.hpp"

namespace granlc::python {

CommandOutput runCommand(const std::vector<std::string>& args) {
  std::vector<std::string> words{"granlc"};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  std::ostringstream out, err;
  CommandOutput r;
  r.status = cli::runGranlc(static_cast<int>(words.size()), argv.data(), out, err);
  r.out = out.str();
  r.err = err.str();
  return r;
}

std::vector<ParameterInfo> commandParameters(const std::string& name) {
  for (const cli::CommandFactory& make : cli::commandRegistry()) {
    const std::unique_ptr<cli::Command> command = make();
    if (command->name() != name) continue;
    ParameterSet params(name);
    command->describe(params);
    std::vector<ParameterInfo> infos;
    for (const Parameter& p : params.all())
      infos.push_back({p.key, p.typeName(), p.default_text, p.unit, p.help, p.choices});
    return infos;
  }
  throw std::invalid_argument("no granlc command '" + name + "'");
}

std::vector<std::string> commandNames() {
  std::vector<std::string> names;
  for (const cli::CommandFactory& make : cli::commandRegistry()) names.push_back(make()->name());
  return names;
}

}  // namespace granlc::python
