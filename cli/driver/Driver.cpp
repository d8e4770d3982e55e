// The granlc command-line front end (see cli/driver/Driver.hpp).
#include "cli/driver/Driver.hpp"

#include <algorithm>
#include <iostream>
#include <cmath>
#include <memory>
#include <ostream>
#include <set>
#include <stdexcept>
#include <sstream>
#include <string>

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli/driver/ConfigBinder.hpp"
#include "cli/driver/NullStream.hpp"
#include "core/Error.hpp"
#include "core/ParameterSet.hpp"
#include "core/Version.hpp"
#include "io/H5Output.hpp"
#include "io/JsonSummary.hpp"
#include "io/OutputPath.hpp"

namespace granlc::cli {

namespace {

// Option names the front end itself uses on every subcommand.
const std::set<std::string> kReservedKeys = {"config", "out",  "json",   "quiet",
                                             "print-config", "help", "version"};

// One subcommand: the Command, its parameters (bound to the Command's fields) and the
// CLI11 options that were created for them.
struct CommandEntry {
  std::unique_ptr<Command> command;
  std::unique_ptr<ParameterSet> params;
  CLI::App* app = nullptr;
  std::vector<std::pair<const Parameter*, CLI::Option*>> flags;
  std::string configFile;
  std::string outFile;
  bool json = false;
  bool quiet = false;
  bool printConfig = false;
};

std::string upper(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return s;
}

std::string joined(const std::vector<std::string>& items, const std::string& sep) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? sep : "") + items[i];
  return out;
}

// "volume fraction [1] (default 0.6, in (0, 1))"
std::string helpText(const Parameter& p) {
  std::string help = p.help;
  if (!p.unit.empty()) help += " [" + p.unit + "]";
  std::string def = p.default_text;
  if (def.empty()) def = p.typeName() == "list" ? "empty" : "\"\"";
  std::vector<std::string> notes{"default " + def};
  const bool bounded = !(std::isinf(p.range.lo) && std::isinf(p.range.hi));
  const std::string type = p.typeName();
  if (type == "int") {
    if (p.even_only) notes.emplace_back("even");
    if (bounded) notes.push_back(p.range.describe());
  } else if (type == "float") {
    if (bounded) notes.push_back(p.range.describe());
  } else if (type == "list") {
    notes.emplace_back("comma-separated");
    if (bounded) notes.push_back("each " + p.range.describe());
  }  // the choices of a string parameter are in its type label: --method {cvode,kinsol}
  return help + " (" + joined(notes, ", ") + ")";
}

std::string typeLabel(const Parameter& p) {
  if (!p.choices.empty()) return "{" + joined(p.choices, ",") + "}";
  return upper(p.typeName());
}

std::vector<std::unique_ptr<CommandEntry>> makeEntries(const std::vector<CommandFactory>& factories) {
  std::vector<std::unique_ptr<CommandEntry>> entries;
  std::set<std::string> names;
  for (const CommandFactory& make : factories) {
    auto e = std::make_unique<CommandEntry>();
    e->command = make();
    if (!e->command) throw std::logic_error("a command factory returned null");
    const std::string name = e->command->name();
    if (!names.insert(name).second)
      throw std::logic_error("command '" + name + "' is registered twice");
    e->params = std::make_unique<ParameterSet>(name);
    e->command->describe(*e->params);
    for (const Parameter& p : e->params->all())
      if (kReservedKeys.count(p.key) != 0)
        throw std::logic_error("command '" + name + "' declares parameter '" + p.key +
                               "', which is a reserved option name");
    entries.push_back(std::move(e));
  }
  std::sort(entries.begin(), entries.end(),
            [](const auto& a, const auto& b) { return a->command->name() < b->command->name(); });
  return entries;
}

void addSubcommand(CLI::App& app, CommandEntry& e) {
  Command& cmd = *e.command;
  e.app = app.add_subcommand(cmd.name(), cmd.description());
  CLI::App& sub = *e.app;
  e.outFile = cmd.defaultOutput();
  sub.add_option("--config", e.configFile,
                 "TOML file of `key = value` lines with the parameter names below; "
                 "flags override it")
      ->type_name("FILE");
  sub.add_option("--out", e.outFile, "output HDF5 file (default " + e.outFile + ")")
      ->type_name("FILE");
  sub.add_flag("--json", e.json, "print a one-line JSON summary on stdout (log on stderr)");
  sub.add_flag("--quiet", e.quiet, "no log output (warnings and errors still go to stderr)");
  sub.add_flag("--print-config", e.printConfig,
               "print the effective configuration as TOML and exit without running");
  for (const Parameter& p : e.params->all()) {
    CLI::Option* opt = sub.add_option("--" + p.key);
    opt->description(helpText(p));
    opt->type_name(typeLabel(p))->group("Parameters")->expected(1);
    opt->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);  // a repeated flag: last wins
    e.flags.emplace_back(&p, opt);
  }
  cmd.positionals(sub);
}

// Defaults < TOML < flags; then the whole set is checked.
void applyConfiguration(const CommandEntry& e) {
  if (!e.configFile.empty()) ConfigBinder(*e.params).applyFile(e.configFile);
  for (const auto& [param, opt] : e.flags) {
    if (opt->count() == 0) continue;
    const std::vector<std::string> given = opt->as<std::vector<std::string>>();
    // The last occurrence wins, as usual for repeated flags.
    param->setFromString(given.empty() ? std::string() : given.back());
  }
  e.params->checkAll();
}

std::string oneLine(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

bool stderrIsTerminal() { return ::isatty(STDERR_FILENO) != 0; }

void printWarnings(const nlohmann::json& summary, const std::string& prefix, std::ostream& err) {
  const auto it = summary.find("warnings");
  if (it == summary.end() || !it->is_array()) return;
  for (const auto& w : *it)
    err << prefix << ": warning: " << (w.is_string() ? w.get<std::string>() : w.dump()) << '\n';
}

// Every output of the run checked (io/OutputPath.hpp) and locked before anything runs.
std::vector<io::OutputLock::Ptr> claimOutputs(const Command& cmd, const std::string& outFile,
                                              const std::string& configFile) {
  std::vector<std::string> inputs = cmd.inputs();
  inputs.push_back(configFile);
  const std::vector<OutputFile> outputs = cmd.outputs(outFile);
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const OutputFile& o = outputs[i];
    io::checkOutput(o.path, o.what, o.mayBeInput ? std::vector<std::string>{} : inputs);
    for (std::size_t j = 0; j < i; ++j)
      if (io::samePath(o.path, outputs[j].path))
        throw InputError(o.what + ": '" + o.path + "' is also the " + outputs[j].what + " file of this run");
  }
  std::vector<io::OutputLock::Ptr> locks;
  for (const OutputFile& o : outputs) locks.push_back(std::make_unique<io::OutputLock>(o.path, o.what));
  return locks;
}

int execute(CommandEntry& e, std::ostream& out, std::ostream& err) {
  applyConfiguration(e);
  if (e.printConfig) {
    out << e.params->toToml();
    out.flush();
    return 0;
  }
  NullStream devnull;
  std::ostream& log = e.quiet ? static_cast<std::ostream&>(devnull) : (e.json ? err : out);
  const std::string name = e.command->name();
  nlohmann::json summary = nlohmann::json::object();
  // Progress lines only on a terminal: `err` must be the process's stderr and a tty.
  const bool progress = !e.quiet && &err == &std::cerr && stderrIsTerminal();
  CommandContext base{summary, log, e.quiet, e.outFile, &err, progress};
  const bool resultFile = e.command->writesResultFile();
  const std::vector<io::OutputLock::Ptr> locks = claimOutputs(*e.command, e.outFile, e.configFile);
  if (resultFile) {
    // Destroyed (temporary file removed) before the caller reports an exception.
    io::H5Output h5(e.outFile);
    RunContext ctx{base, h5};
    e.command->run(ctx);
    h5.writeConfig(*e.params);
    h5.commit();
    e.command->afterCommit();
  } else {
    e.command->runWithoutResultFile(base);
  }
  completeSummary(summary, name, e.outFile, *e.params);
  printWarnings(summary, "granlc " + name, err);
  if (!e.quiet && resultFile) log << "granlc " << name << ": wrote " << e.outFile << '\n';
  if (e.json)
    out << summary.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
  out.flush();
  return 0;
}


// The subcommand named on the command line (the first argument that is one), or null.
const CommandEntry* namedCommand(int argc, char** argv,
                                 const std::vector<std::unique_ptr<CommandEntry>>& entries) {
  for (int i = 1; i < argc; ++i)
    for (const auto& e : entries)
      if (e->command->name() == argv[i]) return e.get();
  return nullptr;
}

// One line for a CLI11 usage error: "granlc <cmd>: error: unknown option --foo (see
// granlc <cmd> --help)". CLI11's own text would add "Run with --help ..." on a second line.
std::string usageError(const CLI::ParseError& pe, int argc, char** argv,
                       const std::vector<std::unique_ptr<CommandEntry>>& entries) {
  const CommandEntry* e = namedCommand(argc, argv, entries);
  const std::string prog = e ? "granlc " + e->command->name() : std::string("granlc");
  std::string message = oneLine(pe.what());
  if (dynamic_cast<const CLI::ExtrasError*>(&pe) != nullptr) {
    // "The following argument(s) was/were not expected: --foo 1"
    // (CLI11 may list them in any order): name the first option among them, else the first.
    const auto colon = message.find(": ");
    std::istringstream rest(colon == std::string::npos ? message : message.substr(colon + 2));
    std::string first, token;
    while (rest >> token) {
      if (first.empty()) first = token;
      if (token.size() > 1 && token[0] == '-') {
        first = token;
        break;
      }
    }
    message = (!first.empty() && first[0] == '-' ? "unknown option " : "unexpected argument ") + first;
  }
  return prog + ": error: " + message + " (see " + prog + " --help)";
}

}  // namespace

void completeSummary(nlohmann::json& summary, const std::string& command, const std::string& output,
                     const ParameterSet& params) {
  if (!summary.is_object()) summary = nlohmann::json{{"result", summary}};
  summary["command"] = command;
  if (!summary.contains("output")) summary["output"] = output;
  summary["granlc_version"] = kVersion;
  if (!summary.contains("config")) summary["config"] = io::configToJson(params);
}

int runGranlc(int argc, char** argv, std::ostream& out, std::ostream& err) {
  return runGranlc(argc, argv, out, err, commandRegistry());
}

int runGranlc(int argc, char** argv, std::ostream& out, std::ostream& err,
              const std::vector<CommandFactory>& commands) {
  std::string prefix = "granlc";
  try {
    auto entries = makeEntries(commands);
    CLI::App app{"granlc: orientation statistics of sheared elongated grains", "granlc"};
    app.set_version_flag("--version", std::string("granlc ") + kVersion);
    app.require_subcommand(1);
    app.footer(
        "Run `granlc <command> --help` for a command's parameters.\n"
        "Exit status: 0 success, 2 input error, 3 numerical failure, 130 stopped by a signal (state saved),\n"
        "4 internal error.");
    for (auto& e : entries) addSubcommand(app, *e);
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& pe) {
      if (pe.get_exit_code() == 0) {  // --help, --version
        app.exit(pe, out, err);
        out.flush();
        return 0;
      }
      err << usageError(pe, argc, argv, entries) << '\n';
      return 2;
    }
    for (auto& e : entries) {
      if (!e->app->parsed()) continue;
      prefix = "granlc " + e->command->name();
      return execute(*e, out, err);
    }
    err << prefix << ": error: no command given\n";
    return 2;
  } catch (const InputError& ex) {
    err << prefix << ": error: " << oneLine(ex.what()) << '\n';
    return 2;
  } catch (const Interrupted& ex) {
    err << prefix << ": interrupted: " << oneLine(ex.what()) << '\n';
    return 130;
  } catch (const NumericalError& ex) {
    err << prefix << ": numerical error: " << oneLine(ex.what()) << '\n';
    return 3;
  } catch (const std::exception& ex) {
    err << prefix << ": internal error: " << oneLine(ex.what()) << '\n';
    return 4;
  } catch (...) {
    err << prefix << ": internal error: unknown exception\n";
    return 4;
  }
}

}  // namespace granlc::cli
