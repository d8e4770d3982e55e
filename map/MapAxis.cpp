#include "map/MapAxis.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "core/Error.hpp"

namespace granlc::map {

namespace {
double number(const std::string& s, const std::string& parameter, const std::string& text) {
  const char* b = s.c_str();
  char* end = nullptr;
  const double v = std::strtod(b, &end);
  if (s.empty() || end == b || *end != '\0' || !std::isfinite(v)) {
    throw ParameterError(parameter, "\"lo:hi:n\" or a list \"v1,v2,...\" of finite numbers", "\"" + text + "\"");
  }
  return v;
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(text);
  while (std::getline(in, item, sep)) out.push_back(item);
  if (!text.empty() && text.back() == sep) out.emplace_back();
  return out;
}
}  // namespace

std::vector<double> parseAxis(const std::string& text, Spacing spacing, const std::string& parameter) {
  if (text.find_first_not_of(" \t") == std::string::npos) {
    throw ParameterError(parameter, "\"lo:hi:n\" or a list \"v1,v2,...\"", "an empty text");
  }
  std::vector<double> v;
  if (text.find(':') != std::string::npos) {
    const auto parts = split(text, ':');
    if (parts.size() != 3) throw ParameterError(parameter, "\"lo:hi:n\" (three fields)", "\"" + text + "\"");
    const double lo = number(parts[0], parameter, text), hi = number(parts[1], parameter, text);
    const double nd = number(parts[2], parameter, text);
    if (!(nd >= 1.0) || nd != std::floor(nd) || nd > kMaxAxisPoints) {
      throw ParameterError(parameter, "a point count n in [1, " + std::to_string(kMaxAxisPoints) + "]", parts[2]);
    }
    const int n = static_cast<int>(nd);
    if (hi < lo) throw ParameterError(parameter, "lo <= hi (an increasing range)", "\"" + text + "\" (reversed)");
    if (n == 1 && hi != lo) throw ParameterError(parameter, "lo = hi when n = 1", "\"" + text + "\"");
    if (n > 1 && hi == lo) throw ParameterError(parameter, "lo < hi when n > 1", "\"" + text + "\" (an empty range)");
    if (spacing == Spacing::Logarithmic && !(lo > 0.0)) {
      throw ParameterError(parameter, "lo > 0 (the axis is logarithmic)", "\"" + text + "\"");
    }
    for (int i = 0; i < n; ++i) {
      const double t = n == 1 ? 0.0 : static_cast<double>(i) / (n - 1);
      v.push_back(spacing == Spacing::Logarithmic ? std::exp(std::log(lo) + t * (std::log(hi) - std::log(lo)))
                                                  : lo + t * (hi - lo));
    }
    v.front() = lo;
    v.back() = hi;
    return v;
  }
  const auto items = split(text, ',');
  if (items.size() > static_cast<std::size_t>(kMaxAxisPoints)) {
    throw ParameterError(parameter, "at most " + std::to_string(kMaxAxisPoints) + " values", std::to_string(items.size()));
  }
  for (const auto& item : items) v.push_back(number(item, parameter, text));
  for (std::size_t i = 1; i < v.size(); ++i) {
    if (!(v[i] > v[i - 1])) throw ParameterError(parameter, "a strictly increasing list", "\"" + text + "\"");
  }
  return v;
}

}  // namespace granlc::map
