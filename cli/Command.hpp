#pragma once
// A granlc subcommand, as seen by the command-line front end (cli/main.cpp).
//
// Each subcommand is one class in cli/<Name>Command.cpp that adapts a library
// configuration struct (e.g. solver::SolveConfig, with its describe()) to the CLI:
//   describe()   binds the config's fields into the ParameterSet (flags, TOML keys, HDF5 attrs);
//   positionals() optionally adds positional arguments (e.g. input files);
//   run()        validates, computes, writes datasets into ctx.out, fills ctx.summary and
//                prints a short human summary to ctx.log.
// The front end handles: --config FILE.toml, flags overriding TOML, --out, --json, --quiet,
// error reporting (InputError -> one line, exit 2, no output file), the atomic HDF5 file,
// the /config attributes, and printing the one-line JSON summary.
//
// Register with GRANLC_REGISTER_COMMAND(ClassName) at namespace scope in the .cpp file.
#include <functional>
#include <iosfwd>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace CLI {
class App;
}
namespace granlc {
class ParameterSet;
}
namespace granlc::io {
class H5Output;
}

namespace granlc::cli {

// Thrown by run() when the run stopped on request (SIGINT/SIGTERM, a step limit) after
// saving its state: the front end prints "granlc <cmd>: interrupted: <message>" (say how
// to resume), writes no output file and returns status 130.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RunContext {
  io::H5Output& out;         // the result file (temporary until the run succeeds)
  nlohmann::json& summary;   // the JSON summary; printed on one line with --json
  std::ostream& log;         // human-readable progress and summary (stderr when --json)
  bool quiet = false;
};

class Command {
 public:
  virtual ~Command() = default;
  virtual std::string name() const = 0;            // "solve"
  virtual std::string description() const = 0;    // one line for `granlc --help`
  virtual std::string defaultOutput() const = 0;   // "granlc-solve.h5"
  virtual void describe(ParameterSet& params) = 0;
  virtual void positionals(CLI::App& /*sub*/) {}
  virtual void run(RunContext& ctx) = 0;
};

using CommandFactory = std::function<std::unique_ptr<Command>()>;
std::vector<CommandFactory>& commandRegistry();

struct CommandRegistrar {
  explicit CommandRegistrar(CommandFactory f) { commandRegistry().push_back(std::move(f)); }
};

}  // namespace granlc::cli

#define GRANLC_REGISTER_COMMAND(Class)                                            \
  static const ::granlc::cli::CommandRegistrar granlc_registrar_##Class{          \
      [] { return std::unique_ptr<::granlc::cli::Command>(new Class()); }}
