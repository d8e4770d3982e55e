#include "cli/histogram/AngleSamples.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "cli/histogram/CsvFields.hpp"
#include "core/Error.hpp"

namespace granlc::cli::histogram {

double foldAxialDeg(double theta_deg) {
  const double t = theta_deg - 180.0 * std::floor((theta_deg + 90.0) / 180.0);
  return t >= 90.0 ? t - 180.0 : t;  // rounding can land on 90
}

std::vector<double> readAngleSamples(const std::string& path) {
  std::vector<double> angles;
  bool first = true;
  for (const CsvLine& l : readCsvLines(path, "angles")) {
    if (l.fields.size() != 1)
      throw InputError(fmt::format("{}:{}: expected 1 column (theta_deg), got {}", path, l.number, l.fields.size()));
    double a = 0.0;
    const bool number = parseNumber(l.fields[0], a);
    const bool header = first && !number;
    first = false;
    if (header) continue;
    if (!number || !std::isfinite(a))
      throw InputError(fmt::format("{}:{}: '{}' is not a finite angle in degrees", path, l.number, l.fields[0]));
    angles.push_back(foldAxialDeg(a));
  }
  if (angles.size() < kMinAngleSamples)
    throw InputError(fmt::format("{}: needs at least {} angles, got {}", path, kMinAngleSamples, angles.size()));
  return angles;
}

AngleHistogram binAngles(const std::vector<double>& theta_deg, int bins) {
  const auto n = static_cast<std::size_t>(bins);
  const double width = 180.0 / bins;
  AngleHistogram h;
  h.density.assign(n, 0.0);
  for (std::size_t k = 0; k <= n; ++k) h.edges_deg.push_back(-90.0 + static_cast<double>(k) * width);
  for (std::size_t k = 0; k < n; ++k) h.centres_deg.push_back(-90.0 + (static_cast<double>(k) + 0.5) * width);
  h.edges_deg[n] = 90.0;
  const double perAngle = 1.0 / (static_cast<double>(theta_deg.size()) * width);
  for (double t : theta_deg) {
    const double k = std::floor((foldAxialDeg(t) + 90.0) / width);
    h.density[std::min(n - 1, static_cast<std::size_t>(std::max(0.0, k)))] += perAngle;
  }
  return h;
}

}  // namespace granlc::cli::histogram
