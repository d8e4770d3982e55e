#pragma once
// The granlc command-line front end, as a function (cli/main.cpp calls it; tests call it
// with their own streams and test-only commands).
//
//   granlc [--help] [--version] <command> [--key VALUE ...] [--config FILE.toml]
//          [--out FILE.h5] [--json] [--quiet] [--print-config] [positionals]
//
// For the chosen command: its ParameterSet (Command::describe) holds the defaults; the
// TOML file (--config) overrides them, flags override the file. Then checkAll(), then
// Command::run with an H5Output on --out (default Command::defaultOutput()); on success
// the /config attributes are written, the file is committed (renamed into place) and,
// with --json, the summary is printed to `out` as one line of JSON. A command whose
// writesResultFile() is false gets no H5Output: runWithoutResultFile() is called with
// --out in ctx.outPath (its own image/page path), and nothing else is written here.
// Unknown options: one line "granlc <cmd>: error: unknown option --foo (see granlc <cmd>
// --help)", exit 2; other usage errors likewise end with "(see granlc <cmd> --help)".
// The progress flag of the context is set when `err` is std::cerr, stderr is a terminal
// (isatty) and not --quiet; progress lines go to `err`. The summary always
// contains "command", "output", "granlc_version" and "config" (unless run() set it).
// The human log (RunContext::log) is `out`, or `err` with --json, or discarded with
// --quiet. Strings in summary["warnings"] (if run() adds them) are printed to `err`
// as "granlc <cmd>: warning: ..." even with --quiet.
//
// Exit status (returned, never std::exit):
//   0  success, --help, --version, --print-config
//   2  usage error (CLI11 message) or granlc::InputError / ParameterError:
//      one line "granlc <cmd>: error: <message>" on `err`
//   3  granlc::NumericalError ("granlc <cmd>: numerical error: <message>")
//   4  any other exception ("granlc <cmd>: internal error: <message>")
//   130 granlc::Interrupted: the run stopped on request after writing a checkpoint
//      ("granlc <cmd>: interrupted: <how to resume>"); no output file is written
// After a non-zero status no output file exists (the temporary file is removed).
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/Command.hpp"

namespace granlc::cli {

// The entries every summary gets after the run: "command", "output" (unless run() set
// it), "granlc_version" and "config" (the parameters, unless run() set it); a summary that
// is not an object is wrapped as {"result": ...}. Also used by the Python module's direct
// path (python/DirectEquilibrium.cpp).
void completeSummary(nlohmann::json& summary, const std::string& command, const std::string& output,
                     const ParameterSet& params);

// With the commands registered by GRANLC_REGISTER_COMMAND.
int runGranlc(int argc, char** argv, std::ostream& out, std::ostream& err);

// With an explicit list of commands.
int runGranlc(int argc, char** argv, std::ostream& out, std::ostream& err,
              const std::vector<CommandFactory>& commands);

}  // namespace granlc::cli
