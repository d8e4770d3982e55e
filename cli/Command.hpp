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
// the /config attributes, and printing the one-line JSON summary. A command that writes no
// HDF5 result (plot, report, compare-experiment: they write an image or a page at --out)
// returns false from writesResultFile() and implements runWithoutResultFile() instead.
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

// What every run gets from the front end.
struct CommandContext {
  nlohmann::json& summary;   // the JSON summary; printed on one line with --json
  std::ostream& log;         // human-readable progress and summary (stderr when --json)
  bool quiet = false;
  std::string outPath;       // the --out path (default Command::defaultOutput())
  // Where a live progress line goes (the front end's error stream) and whether to draw
  // one: true only when stderr is a terminal and not --quiet (cli/driver/ProgressLine.hpp).
  std::ostream* progressStream = nullptr;
  bool progress = false;
};

// The context of a command that writes the front end's HDF5 result file.
struct RunContext : CommandContext {
  io::H5Output& out;         // the result file at outPath (temporary until the run succeeds)
};

// A file a run writes, with the parameter that names it in messages ("out", "checkpoint").
struct OutputFile {
  std::string what;
  std::string path;
  bool mayBeInput = false;  // it may replace an input (a checkpoint the run resumed from)
};

class Command {
 public:
  virtual ~Command() = default;
  virtual std::string name() const = 0;            // "solve"
  virtual std::string description() const = 0;    // one line for `granlc --help`
  virtual std::string defaultOutput() const = 0;   // "granlc-solve.h5"
  virtual void describe(ParameterSet& params) = 0;
  virtual void positionals(CLI::App& /*sub*/) {}
  // Whether the front end writes its HDF5 result file at --out (asked after the options
  // are parsed, before the run). When false, no H5Output is created or committed, --out
  // is the command's own output path (ctx.outPath: an image, a page, or nothing), and the
  // front end calls runWithoutResultFile() instead of run().
  virtual bool writesResultFile() const { return true; }
  // Every file the run writes (asked after the options are parsed, before the run). The
  // front end checks each against the output-path policy (io/OutputPath.hpp: no special
  // files or links, a writable directory, never one of inputs()) and holds an exclusive
  // lock on each for the whole run, so a second run writing the same file is refused.
  virtual std::vector<OutputFile> outputs(const std::string& outPath) const { return {{"out", outPath}}; }
  // Every file the run reads: no output may be one of them (same device and inode).
  virtual std::vector<std::string> inputs() const { return {}; }
  virtual void run(RunContext& ctx) = 0;
  // Called by the front end once the result file is in place (after the commit): what may
  // only be removed when the result is safe (a dem run's checkpoints) is removed here.
  virtual void afterCommit() {}
  virtual void runWithoutResultFile(CommandContext& /*ctx*/) {
    throw std::logic_error("command '" + name() + "' writes no result file but has no runWithoutResultFile()");
  }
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
