#include "cli/histogram/AngleHistogram.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace granlc::cli::histogram {

std::vector<double> AngleHistogram::widths_deg() const {
  std::vector<double> w(centres_deg.size());
  for (std::size_t i = 0; i < w.size(); ++i) w[i] = edges_deg[i + 1] - edges_deg[i];
  return w;
}

std::vector<double> AngleHistogram::masses() const {
  std::vector<double> m = widths_deg();
  double sum = 0.0;
  for (std::size_t i = 0; i < m.size(); ++i) {
    m[i] *= density[i];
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

std::vector<double> edgesFromCentres(const std::vector<double>& c) {
  const std::size_t n = c.size();
  std::vector<double> e(n + 1);
  for (std::size_t i = 1; i < n; ++i) e[i] = 0.5 * (c[i - 1] + c[i]);
  e[0] = std::max(-90.0, c[0] - (e[1] - c[0]));
  e[n] = std::min(90.0, c[n - 1] + (c[n - 1] - e[n - 1]));
  return e;
}

}  // namespace granlc::cli::histogram
