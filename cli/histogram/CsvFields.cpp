#include "cli/histogram/CsvFields.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/Error.hpp"

namespace granlc::cli::histogram {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> splitWhitespace(const std::string& line) {
  std::vector<std::string> f;
  std::istringstream ss(line);
  for (std::string w; ss >> w;) f.push_back(w);
  return f;
}

std::vector<std::string> split(const std::string& line) {
  const bool comma = line.find(',') != std::string::npos;
  if (!comma && line.find(';') == std::string::npos) return splitWhitespace(line);
  const char sep = comma ? ',' : ';';
  std::vector<std::string> f;
  std::string cur;
  for (char c : line) {
    if (c == sep) {
      f.push_back(trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  f.push_back(trim(cur));
  return f;
}

}  // namespace

std::vector<CsvLine> readCsvLines(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the " + what + " file");
  std::vector<CsvLine> lines;
  std::string raw;
  int number = 0;
  while (std::getline(in, raw)) {
    ++number;
    if (const auto p = raw.find('#'); p != std::string::npos) raw.resize(p);
    const std::string line = trim(raw);
    if (!line.empty()) lines.push_back({number, split(line)});
  }
  return lines;
}

bool parseNumber(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end != nullptr && *end == '\0';
}

}  // namespace granlc::cli::histogram
