#include "cli/plot/AngleHistogramCsv.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include <fmt/format.h>

#include "core/Error.hpp"

namespace granlc::cli::plot {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> f;
  const char sep = line.find(',') != std::string::npos ? ',' : (line.find(';') != std::string::npos ? ';' : ' ');
  if (sep == ' ') {
    std::istringstream ss(line);
    for (std::string w; ss >> w;) f.push_back(w);
    return f;
  }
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

bool parseNumber(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end != nullptr && *end == '\0';
}

}  // namespace

std::vector<double> AngleHistogram::masses() const {
  std::vector<double> m(density.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < m.size(); ++i) {
    m[i] = density[i] * (edges_deg[i + 1] - edges_deg[i]);
    sum += m[i];
  }
  for (double& x : m) x /= sum;
  return m;
}

double AngleHistogram::meanAngleDeg() const {
  const auto m = masses();
  double s = 0.0, c = 0.0;
  for (std::size_t i = 0; i < m.size(); ++i) {
    const double t = 2.0 * centres_deg[i] * std::numbers::pi / 180.0;
    s += m[i] * std::sin(t);
    c += m[i] * std::cos(t);
  }
  return 0.5 * std::atan2(s, c) * 180.0 / std::numbers::pi;
}

AngleHistogram readAngleHistogramCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the histogram file");
  AngleHistogram h;
  std::string raw;
  int lineNo = 0;
  bool first = true;
  while (std::getline(in, raw)) {
    ++lineNo;
    std::string line = raw;
    if (const auto p = line.find('#'); p != std::string::npos) line = line.substr(0, p);
    line = trim(line);
    if (line.empty()) continue;
    const auto f = split(line);
    if (f.size() != 2)
      throw InputError(fmt::format("{}:{}: expected 2 columns (angle_deg, density), got {}", path, lineNo, f.size()));
    double a = 0.0, d = 0.0;
    const bool na = parseNumber(f[0], a), nd = parseNumber(f[1], d);
    if (first && !na && !nd) {  // header
      first = false;
      continue;
    }
    first = false;
    if (!na) throw InputError(fmt::format("{}:{}: '{}' is not a number (angle in degrees)", path, lineNo, f[0]));
    if (!nd) throw InputError(fmt::format("{}:{}: '{}' is not a number (density)", path, lineNo, f[1]));
    if (!std::isfinite(a) || a < -90.0 || a > 90.0)
      throw InputError(fmt::format("{}:{}: angle {} deg outside [-90, 90]", path, lineNo, f[0]));
    if (!std::isfinite(d) || d < 0.0)
      throw InputError(fmt::format("{}:{}: density {} must be finite and >= 0", path, lineNo, f[1]));
    if (!h.centres_deg.empty() && a <= h.centres_deg.back())
      throw InputError(fmt::format("{}:{}: angles must be strictly increasing ({} after {})", path, lineNo, a,
                                   h.centres_deg.back()));
    h.centres_deg.push_back(a);
    h.density.push_back(d);
  }
  if (h.centres_deg.size() < 2) throw InputError(path + ": needs at least 2 data rows (angle_deg, density)");
  if (*std::max_element(h.density.begin(), h.density.end()) <= 0.0)
    throw InputError(path + ": every density is zero");
  const std::size_t n = h.centres_deg.size();
  h.edges_deg.resize(n + 1);
  for (std::size_t i = 1; i < n; ++i) h.edges_deg[i] = 0.5 * (h.centres_deg[i - 1] + h.centres_deg[i]);
  h.edges_deg[0] = std::max(-90.0, h.centres_deg[0] - (h.edges_deg[1] - h.centres_deg[0]));
  h.edges_deg[n] = std::min(90.0, h.centres_deg[n - 1] + (h.centres_deg[n - 1] - h.edges_deg[n - 1]));
  return h;
}

}  // namespace granlc::cli::plot
