#include "solver/observe/PolarCsvReader.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <vector>

#include <fmt/format.h>

#include "core/Error.hpp"

namespace granlc::solver {
namespace {

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

std::vector<std::string> splitFields(const std::string& line) {
  std::vector<std::string> out;
  const bool comma = line.find(',') != std::string::npos;
  const bool semicolon = !comma && line.find(';') != std::string::npos;
  if (comma || semicolon) {
    const char sep = comma ? ',' : ';';
    std::size_t start = 0;
    while (true) {
      const auto pos = line.find(sep, start);
      out.push_back(trim(line.substr(start, pos == std::string::npos ? std::string::npos : pos - start)));
      if (pos == std::string::npos) break;
      start = pos + 1;
    }
    return out;
  }
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    if (i >= line.size()) break;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
    out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

bool parseNumber(const std::string& text, double& v) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const double d = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE) return false;
  v = d;
  return true;
}

}  // namespace

PolarDistribution readPolarCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open file", path));
  std::vector<double> angle;
  std::vector<double> density;
  std::string raw;
  std::size_t lineNo = 0;
  bool seenContent = false;
  while (std::getline(in, raw)) {
    ++lineNo;
    const auto hash = raw.find('#');
    const std::string line = trim(hash == std::string::npos ? raw : raw.substr(0, hash));
    if (line.empty()) continue;
    const std::vector<std::string> f = splitFields(line);
    double a = 0.0;
    double d = 0.0;
    const bool numeric = f.size() == 2 && parseNumber(f[0], a) && parseNumber(f[1], d);
    if (!seenContent) {
      seenContent = true;
      // The first content line may be a header: non-numeric in its first field.
      double tmp = 0.0;
      if (!f.empty() && !parseNumber(f[0], tmp)) continue;
    }
    if (f.size() != 2) {
      throw InputError(fmt::format("{}:{}: expected 2 columns (angle in degrees, density), got {}",
                                   path, lineNo, f.size()));
    }
    if (!numeric) {
      const std::string& bad = parseNumber(f[0], a) ? f[1] : f[0];
      throw InputError(fmt::format("{}:{}: '{}' is not a number", path, lineNo, bad));
    }
    if (!std::isfinite(a) || !std::isfinite(d)) {
      throw InputError(fmt::format("{}:{}: values must be finite", path, lineNo));
    }
    if (a < 0.0 || a > 90.0) {
      throw InputError(fmt::format("{}:{}: angle {} deg is outside [0, 90] (angles are polar "
                                   "angles about the director, in degrees)", path, lineNo, a));
    }
    if (!angle.empty() && !(a > angle.back())) {
      throw InputError(fmt::format("{}:{}: angles must be strictly increasing ({} after {})",
                                   path, lineNo, a, angle.back()));
    }
    if (d < 0.0) {
      throw InputError(fmt::format("{}:{}: density {} is negative", path, lineNo, d));
    }
    angle.push_back(a);
    density.push_back(d);
  }
  if (in.bad()) throw InputError(fmt::format("{}: read error", path));
  if (angle.empty()) throw InputError(fmt::format("{}: no data rows", path));
  if (angle.size() < 2) throw InputError(fmt::format("{}: need at least two data rows", path));
  return polarFromCentresDeg(angle, density, path);
}

}  // namespace granlc::solver
