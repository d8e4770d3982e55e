#pragma once
// Helpers shared by the tests that run the granlc binary: run a shell command with its
// stdout/stderr captured to files, read files back, split lines, temporary directories.
// Header-only; test code only.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace granlc::testsupport {

namespace fs = std::filesystem;

struct CliRun {
  int code = -1;  // exit status (-1: killed by a signal)
  std::string out, err;
};

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream ss(s);
  for (std::string l; std::getline(ss, l);) v.push_back(l);
  return v;
}

inline bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

inline fs::path makeTempDir(const std::string& stem) {
  std::string tmpl = (fs::temp_directory_path() / (stem + "-XXXXXX")).string();
  if (::mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp");
  return tmpl;
}

inline std::string quoted(const fs::path& p) {
  std::string s(1, '\'');  // appended, not operator+ (GCC 12 -Wrestrict false positive)
  s += p.string();
  s += '\'';
  return s;
}

// Run `cmd` through the shell with stdout and stderr captured in cap/stdout, cap/stderr.
inline CliRun shell(const std::string& cmd, const fs::path& cap) {
  std::string full = cmd;
  full += " >";
  full += quoted(cap / "stdout");
  full += " 2>";
  full += quoted(cap / "stderr");
  const int status = std::system(full.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(cap / "stdout");
  r.err = slurp(cap / "stderr");
  return r;
}

}  // namespace granlc::testsupport
