// Comparing two HDF5 output files with the HDF5 command-line tools (h5ls, h5diff, h5dump of
// the hdf5-tools package), an implementation independent of granlc's own reader.
//   * h5Differences: h5diff -r of every top-level group except /config, exact (no
//     tolerance: two files are equal only bit for bit), with datasets whose path contains
//     one of `volatileDatasets` (wall times) left out;
//   * configDifferences: the attributes of /config as h5dump prints them, except the ones
//     named in `volatileAttributes` (creation time, version, output paths).
// Both return "" when the files agree, else the first lines of every difference.
#pragma once

#include <algorithm>
#include <filesystem>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/Subprocess.hpp"

namespace granlc::testsupport {

inline RunOptions toolOptions(double timeout = 120) {
  RunOptions o;
  o.timeoutSeconds = timeout;
  return o;
}

// The entries of one type ("Group", "Dataset") that h5ls lists, in h5ls order: the top
// level, or (recursive) every path.
inline std::vector<std::string> h5lsEntries(const subprocess_fs::path& file, bool recursive, const std::string& type) {
  std::vector<std::string> argv{"/usr/bin/h5ls"};
  if (recursive) argv.push_back("-r");
  argv.push_back(file.string());
  const ProcessResult r = runProcess(argv, toolOptions(30));
  std::vector<std::string> entries;
  std::stringstream ss(r.out);
  for (std::string line; std::getline(ss, line);) {
    std::stringstream ls(line);
    std::string name, kind;
    ls >> name >> kind;
    if (kind == type) entries.push_back(name);
  }
  return entries;
}

inline std::vector<std::string> topGroups(const subprocess_fs::path& file) { return h5lsEntries(file, false, "Group"); }
inline std::vector<std::string> datasetPaths(const subprocess_fs::path& file) {
  return h5lsEntries(file, true, "Dataset");
}

inline std::string firstLines(const std::string& text, int maxLines) {
  std::string head;
  std::stringstream ss(text);
  int n = 0;
  for (std::string line; std::getline(ss, line) && n < maxLines;)
    if (line.find("0 differences found") == std::string::npos) {
      head += "    " + line + "\n";
      ++n;
    }
  return head;
}

inline std::string h5Differences(const subprocess_fs::path& ref, const subprocess_fs::path& out,
                                 std::vector<std::string>& compared,
                                 const std::vector<std::string>& volatileDatasets = {}) {
  std::string diffs;
  const auto groups = topGroups(ref), outGroups = topGroups(out);
  if (groups != outGroups) {
    diffs += "different top-level groups:";
    for (const auto& g : groups) diffs += " " + g;
    diffs += " vs";
    for (const auto& g : outGroups) diffs += " " + g;
    diffs += "\n";
  }
  const auto datasets = datasetPaths(ref);
  for (const auto& g : groups) {
    if (g == "config") continue;
    compared.push_back("/" + g);
    std::vector<std::string> argv{"/usr/bin/h5diff", "-r"};
    const std::string prefix = "/" + g + "/";
    for (const auto& d : datasets)  // h5diff takes excluded paths relative to the compared group
      for (const auto& v : volatileDatasets)
        if (d.rfind(prefix, 0) == 0 && d.find(v) != std::string::npos) {
          argv.push_back("--exclude-path");
          argv.push_back(d.substr(prefix.size() - 1));
        }
    argv.insert(argv.end(), {ref.string(), out.string(), "/" + g, "/" + g});
    const ProcessResult r = runProcess(argv, toolOptions());
    if (r.exitCode != 0)
      diffs += "/" + g + ": h5diff exit " + std::to_string(r.exitCode) + "\n" + firstLines(r.out + r.err, 40);
  }
  return diffs;
}

// The attributes of one object as h5dump prints them: name -> the text of its block.
inline std::map<std::string, std::string> attributeBlocks(const subprocess_fs::path& file,
                                                          const std::string& object) {
  const ProcessResult r = runProcess({"/usr/bin/h5dump", "-A", "-m", "%.17g", "-g", object, file.string()},
                                     toolOptions(30));
  std::map<std::string, std::string> blocks;
  static const std::regex header(R"re(^\s*ATTRIBUTE "([^"]*)" \{)re");
  std::string current;
  std::stringstream ss(r.out);
  for (std::string line; std::getline(ss, line);) {
    std::smatch m;
    if (std::regex_search(line, m, header)) current = m[1];
    if (!current.empty()) blocks[current] += line + "\n";
  }
  return blocks;
}

inline std::string configDifferences(const subprocess_fs::path& ref, const subprocess_fs::path& out,
                                     const std::vector<std::string>& volatileAttributes) {
  auto a = attributeBlocks(ref, "/config"), b = attributeBlocks(out, "/config");
  for (const auto& v : volatileAttributes) {
    a.erase(v);
    b.erase(v);
  }
  std::string diffs;
  for (const auto& [name, text] : a) {
    const auto it = b.find(name);
    if (it == b.end())
      diffs += "/config attribute " + name + " missing\n";
    else if (it->second != text)
      diffs += "/config attribute " + name + " differs:\n" + text + "  vs\n" + it->second;
  }
  for (const auto& [name, text] : b)
    if (!a.count(name)) diffs += "/config attribute " + name + " is new\n";
  return diffs;
}

}  // namespace granlc::testsupport
