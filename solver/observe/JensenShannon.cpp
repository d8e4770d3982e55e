#include "solver/observe/JensenShannon.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/Error.hpp"

namespace granlc::solver {
namespace {

std::vector<double> normalisedMasses(const std::vector<double>& p, const char* which) {
  double s = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!std::isfinite(p[i])) {
      throw InputError(fmt::format("JSD: {} distribution: value {} is not finite", which, i));
    }
    if (p[i] < 0.0) {
      throw InputError(fmt::format("JSD: {} distribution: value {} is negative ({})", which, i, p[i]));
    }
    s += p[i];
  }
  if (!(s > 0.0)) throw InputError(fmt::format("JSD: {} distribution is all zero", which));
  std::vector<double> out(p);
  for (double& v : out) v /= s;
  return out;
}

// Σ p log₂(p/m) over p > 0 (m ≥ p/2 > 0 there).
double klToMixture(const std::vector<double>& p, const std::vector<double>& m) {
  double s = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p[i] > 0.0) s += p[i] * std::log2(p[i] / m[i]);
  }
  return s;
}

bool sameEdges(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::abs(a[i] - b[i]) > 1e-9) return false;
  }
  return true;
}

}  // namespace

double jensenShannonDivergence(const std::vector<double>& p, const std::vector<double>& q) {
  if (p.size() != q.size()) {
    throw InputError(fmt::format("JSD: distributions have different lengths ({} and {} bins)",
                                 p.size(), q.size()));
  }
  if (p.empty()) throw InputError("JSD: empty distributions");
  const std::vector<double> pn = normalisedMasses(p, "first");
  const std::vector<double> qn = normalisedMasses(q, "second");
  std::vector<double> m(pn.size());
  for (std::size_t i = 0; i < m.size(); ++i) m[i] = 0.5 * (pn[i] + qn[i]);
  const double jsd = 0.5 * (klToMixture(pn, m) + klToMixture(qn, m));
  return std::clamp(jsd, 0.0, 1.0);  // round-off only
}

double sqrtJensenShannon(const std::vector<double>& p, const std::vector<double>& q) {
  return std::sqrt(jensenShannonDivergence(p, q));
}

JsdComparison compareDistributions(const PolarDistribution& a, const PolarDistribution& b,
                                   int commonBins, const std::string& nameA,
                                   const std::string& nameB) {
  a.validate(nameA);
  b.validate(nameB);
  JsdComparison c;
  if (sameEdges(a.edges, b.edges)) {
    c.a = a.normalised(nameA);
    c.b = b.normalised(nameB);
  } else {
    if (commonBins < 0) throw InputError(fmt::format("JSD: common bins must be >= 0, got {}", commonBins));
    const int n = commonBins > 0 ? commonBins
                                 : static_cast<int>(std::min(a.bins(), b.bins()));
    const std::vector<double> edges = uniformPolarEdges(n);
    c.a = rebinPolar(a, edges).normalised(nameA);
    c.b = rebinPolar(b, edges).normalised(nameB);
    c.rebinned = true;
  }
  c.jsd = jensenShannonDivergence(c.a.masses(), c.b.masses());
  c.sqrt_jsd = std::sqrt(c.jsd);
  return c;
}

}  // namespace granlc::solver
