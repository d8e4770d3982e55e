// Implementation of cli/sweep/PointConfig.hpp.
#include "cli/sweep/PointConfig.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "cli/driver/ConfigBinder.hpp"
#include "core/Error.hpp"
#include "core/ParameterSet.hpp"
#include "dem/io/Checkpoint.hpp"
#include "dem/DemConfig.hpp"
#include "dem/DemSimulation.hpp"
#include "io/H5Input.hpp"

namespace granlc::cli::sweep {

namespace {

// Keys of the front end and of the sweep's own bookkeeping: never in dem-args.
// stop-after-steps would stop every point, dump would make every point write one file.
const std::vector<std::string> kManagedKeys = {"out",     "config", "json",       "quiet",      "print-config",
                                               "help",    "version", "resume",    "checkpoint", "stop-after-steps",
                                               "dump"};

std::vector<std::string> splitWords(const std::string& s) {
  std::vector<std::string> v;
  std::string cur;
  for (const char c : s) {
    if (c == ' ' || c == '\t' || c == '\n') {
      if (!cur.empty()) v.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) v.push_back(cur);
  return v;
}

bool contains(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

// dem-args as (key, value) pairs: "--key value" or "--key=value".
std::vector<std::pair<std::string, std::string>> demArgPairs(const std::string& text) {
  const std::vector<std::string> words = splitWords(text);
  std::vector<std::pair<std::string, std::string>> pairs;
  for (std::size_t i = 0; i < words.size(); ++i) {
    const std::string& w = words[i];
    if (w.size() < 3 || w.compare(0, 2, "--") != 0)
      throw InputError("dem-args: expected --key value pairs of granlc dem parameters, got '" + w + "'");
    const auto eq = w.find('=');
    if (eq != std::string::npos) {
      pairs.emplace_back(w.substr(2, eq - 2), w.substr(eq + 1));
      continue;
    }
    if (i + 1 >= words.size()) throw InputError("dem-args: " + w + " has no value");
    pairs.emplace_back(w.substr(2), words[++i]);
  }
  for (const auto& [key, value] : pairs) {
    if (contains(PointConfig::gridKeys(), key)) {
      const std::string own = key == "alpha" ? "--alphas" : key == "mu" ? "--mus" : "--" + key;
      throw InputError("dem-args: --" + key + " is a grid key of the sweep, not a dem-args option (" +
                       (key == "seed" ? std::string("point i of the grid runs with seed 1 + i")
                                      : "set it with the sweep's " + own) +
                       ")");
    }
    if (contains(kManagedKeys, key))
      throw InputError("dem-args: --" + key + " is not allowed in dem-args (the sweep manages it for every point)");
  }
  return pairs;
}

std::map<std::string, std::string> configOf(const std::vector<std::pair<std::string, std::string>>& pairs,
                                            const std::string& where) {
  dem::DemConfig c;
  ParameterSet ps("dem");
  c.describe(ps);
  try {
    for (const auto& [key, value] : pairs) ps.set(key, value);
    ps.checkAll();
    c.validate();
  } catch (const InputError& e) {
    throw InputError(where + e.what());
  }
  return dem::DemSimulation::configMap(c);
}

std::vector<std::string> compare(const std::map<std::string, std::string>& mine,
                                 const std::map<std::string, std::string>& recorded, bool (*ignored)(const std::string&)) {
  std::vector<std::string> diffs;
  for (const auto& [key, value] : mine) {
    if (ignored(key)) continue;
    const auto it = recorded.find(key);
    if (it == recorded.end())
      diffs.push_back(fmt::format("{}: not recorded, this sweep {}", key, value));
    else if (it->second != value)
      diffs.push_back(fmt::format("{}: recorded {}, this sweep {}", key, it->second, value));
  }
  return diffs;
}

}  // namespace

const std::vector<std::string>& PointConfig::gridKeys() {
  static const std::vector<std::string> keys = {"shape", "alpha",     "mu",        "grains",
                                                "strain-end", "strain-stats", "snapshots", "seed"};
  return keys;
}

PointConfig::PointConfig(std::vector<std::string> gridArgs, const std::string& demArgs) : args_(std::move(gridArgs)) {
  std::vector<std::pair<std::string, std::string>> pairs;
  for (std::size_t i = 0; i + 1 < args_.size(); i += 2) pairs.emplace_back(args_[i].substr(2), args_[i + 1]);
  configOf(pairs, "sweep: ");  // the grid alone is valid
  const auto extra = demArgPairs(demArgs);
  for (const auto& [key, value] : extra) {
    args_.push_back("--" + key);
    args_.push_back(value);
  }
  pairs.insert(pairs.end(), extra.begin(), extra.end());
  config_ = configOf(pairs, "dem-args: ");
}

std::vector<std::string> PointConfig::differencesFromRun(const std::string& runFile) const {
  std::string toml;
  try {
    const io::H5Input in(runFile);
    toml = in.attributeString("/config", "config_toml");
  } catch (const InputError& e) {
    return {std::string("its configuration cannot be read: ") + e.what()};
  }
  dem::DemConfig recorded;
  ParameterSet ps("dem");
  recorded.describe(ps);
  try {
    ConfigBinder(ps).applyText(toml, runFile + ":/config/config_toml");
  } catch (const InputError& e) {
    return {std::string("its configuration is not one of this granlc: ") + e.what()};
  }
  return compare(config_, dem::DemSimulation::configMap(recorded), &dem::DemConfig::isSessionKey);
}

// Only the recorded configuration is read here (a cheap look, on every rank and array task);
// the resumed run itself verifies the checkpoint's checksum.
std::vector<std::string> PointConfig::differencesFromCheckpoint(const std::string& checkpointFile) const {
  const io::H5Input in(checkpointFile);  // InputError if it is not HDF5 (damaged)
  if (!in.hasAttribute("/checkpoint", "format") ||
      in.attributeString("/checkpoint", "format") != dem::Checkpoint::kFormat)
    throw InputError(checkpointFile + ": not a granlc dem checkpoint");
  const std::int64_t version = in.attributeInt("/checkpoint", "format_version");
  if (version != dem::Checkpoint::kFormatVersion)
    return {fmt::format("format_version: recorded {}, this granlc reads {}", version, dem::Checkpoint::kFormatVersion)};
  std::map<std::string, std::string> recorded;
  for (const std::string& k : in.attributeNames("/checkpoint/config"))
    recorded[k] = in.attributeString("/checkpoint/config", k);
  return compare(config_, recorded, &dem::DemConfig::isRunControlKey);
}

std::string summarize(const std::vector<std::string>& items, std::size_t shown) {
  std::string s;
  for (std::size_t i = 0; i < items.size() && i < shown; ++i) s += (i ? "; " : "") + items[i];
  if (items.size() > shown) s += fmt::format(" and {} more", items.size() - shown);
  return s;
}

}  // namespace granlc::cli::sweep
