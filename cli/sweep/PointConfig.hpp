#pragma once
// PointConfig: the `granlc dem` configuration of one grid point of `granlc sweep`, and how a
// sweep restart decides what an existing file in --dir is worth (docs/contract.md).
//
//   * The point's arguments are the sweep's grid keys (shape, alpha, mu, grains, strain-end,
//     strain-stats, snapshots, seed = 1 + point index) followed by --dem-args. dem-args
//     are parsed and checked here, before any run: `--key value` pairs of granlc dem
//     parameters only; a grid key or a key the sweep sets itself (out, resume, checkpoint,
//     config, ...) is refused, so the grid table always says what ran.
//   * config(): the effective DemConfig of the point as key -> text (the values a run file's
//     /config and a checkpoint record).
//   * differencesFromRun(file): the keys whose recorded value in a finished run file
//     differs from the point's, ignoring the session keys (DemConfig::isSessionKey). A
//     finished run counts only when there are none.
//   * differencesFromCheckpoint(file): the same for a checkpoint, ignoring the keys a resume
//     may change (DemConfig::isRunControlKey). An unfinished point resumes from its
//     checkpoint only when there are none.
#include <map>
#include <string>
#include <vector>

namespace granlc::cli::sweep {

class PointConfig {
 public:
  // gridArgs: "--key", "value", ... set by the sweep; demArgs: the user's --dem-args text.
  // InputError (naming dem-args) for anything that is not a valid dem configuration.
  PointConfig(std::vector<std::string> gridArgs, const std::string& demArgs);

  // Every argument of the point's `granlc dem` run (without --out/--resume/--quiet).
  const std::vector<std::string>& args() const { return args_; }
  const std::map<std::string, std::string>& config() const { return config_; }

  // "key: recorded X, this sweep Y" for every differing key (empty: the same run).
  std::vector<std::string> differencesFromRun(const std::string& runFile) const;
  std::vector<std::string> differencesFromCheckpoint(const std::string& checkpointFile) const;

  // The keys the sweep sets for every point, which dem-args may not set.
  static const std::vector<std::string>& gridKeys();

 private:
  std::vector<std::string> args_;
  std::map<std::string, std::string> config_;
};

// "a, b and 2 more" style join of the first few differences, for one-line messages.
std::string summarize(const std::vector<std::string>& items, std::size_t shown = 3);

}  // namespace granlc::cli::sweep
