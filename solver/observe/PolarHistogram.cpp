#include "solver/observe/PolarHistogram.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "core/Error.hpp"
#include "solver/basis/GaussLegendreRule.hpp"

namespace granlc::solver {
namespace {

constexpr double kHalfPi = 0.5 * std::numbers::pi;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kSlack = 1e-9;

void checkBins(int bins) {
  if (bins < 1) throw InputError(fmt::format("polar histogram: bins must be >= 1, got {}", bins));
}

}  // namespace

std::vector<double> PolarDistribution::centres() const {
  std::vector<double> c(bins());
  for (std::size_t i = 0; i < bins(); ++i) c[i] = 0.5 * (edges[i] + edges[i + 1]);
  return c;
}

std::vector<double> PolarDistribution::centresDeg() const {
  std::vector<double> c = centres();
  for (double& v : c) v *= kRadToDeg;
  return c;
}

std::vector<double> PolarDistribution::edgesDeg() const {
  std::vector<double> e = edges;
  for (double& v : e) v *= kRadToDeg;
  return e;
}

std::vector<double> PolarDistribution::widths() const {
  std::vector<double> w(bins());
  for (std::size_t i = 0; i < bins(); ++i) w[i] = edges[i + 1] - edges[i];
  return w;
}

std::vector<double> PolarDistribution::masses() const {
  std::vector<double> m(bins());
  for (std::size_t i = 0; i < bins(); ++i) m[i] = f_tilde[i] * (edges[i + 1] - edges[i]);
  return m;
}

double PolarDistribution::totalMass() const {
  double s = 0.0;
  for (const double m : masses()) s += m;
  return s;
}

void PolarDistribution::validate(const std::string& context, bool allowNegative) const {
  if (f_tilde.empty()) throw InputError(context + ": distribution has no bins");
  if (edges.size() != f_tilde.size() + 1) {
    throw InputError(fmt::format("{}: {} bin edges for {} bins (need bins + 1)", context,
                                 edges.size(), f_tilde.size()));
  }
  for (std::size_t i = 0; i < edges.size(); ++i) {
    if (!std::isfinite(edges[i]) || edges[i] < -kSlack || edges[i] > kHalfPi + kSlack) {
      throw InputError(fmt::format("{}: bin edge {} = {} rad is outside [0, pi/2]", context, i,
                                   edges[i]));
    }
    if (i > 0 && !(edges[i] > edges[i - 1])) {
      throw InputError(fmt::format("{}: bin edges are not strictly increasing at edge {}",
                                   context, i));
    }
  }
  for (std::size_t i = 0; i < f_tilde.size(); ++i) {
    if (!std::isfinite(f_tilde[i])) {
      throw InputError(fmt::format("{}: value {} is not finite", context, i));
    }
    if (!allowNegative && f_tilde[i] < 0.0) {
      throw InputError(fmt::format("{}: value {} is negative ({})", context, i, f_tilde[i]));
    }
  }
}

PolarDistribution PolarDistribution::normalised(const std::string& context) const {
  const double m = totalMass();
  if (!(m > 0.0) || !std::isfinite(m)) {
    throw InputError(fmt::format("{}: distribution has no positive mass", context));
  }
  PolarDistribution out = *this;
  for (double& v : out.f_tilde) v /= m;
  return out;
}

std::vector<double> uniformPolarEdges(int bins, double lo, double hi) {
  checkBins(bins);
  if (!(hi > lo)) throw InputError("polar histogram: upper edge must exceed the lower edge");
  std::vector<double> e(static_cast<std::size_t>(bins) + 1);
  for (std::size_t i = 0; i < e.size(); ++i) {
    e[i] = lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(bins);
  }
  e.back() = hi;
  return e;
}

PolarDistribution histogramPolar(const std::vector<double>& theta, const std::vector<double>& weights,
                                 int bins) {
  checkBins(bins);
  if (theta.empty()) throw InputError("polar histogram: no samples");
  if (!weights.empty() && weights.size() != theta.size()) {
    throw InputError(fmt::format("polar histogram: {} weights for {} samples", weights.size(),
                                 theta.size()));
  }
  PolarDistribution d;
  d.edges = uniformPolarEdges(bins);
  d.f_tilde.assign(static_cast<std::size_t>(bins), 0.0);
  const double width = kHalfPi / bins;
  double total = 0.0;
  for (std::size_t k = 0; k < theta.size(); ++k) {
    const double t = theta[k];
    if (!std::isfinite(t) || t < -kSlack || t > kHalfPi + kSlack) {
      throw InputError(fmt::format("polar histogram: sample {} has theta = {} rad, outside "
                                   "[0, pi/2]", k, t));
    }
    const double w = weights.empty() ? 1.0 : weights[k];
    if (!std::isfinite(w) || w < 0.0) {
      throw InputError(fmt::format("polar histogram: weight {} is {}, must be >= 0", k, w));
    }
    const auto i = std::min(static_cast<std::size_t>(std::max(0.0, t) / width),
                            static_cast<std::size_t>(bins - 1));
    d.f_tilde[i] += w;
    total += w;
  }
  if (!(total > 0.0)) throw InputError("polar histogram: weights sum to zero");
  for (double& v : d.f_tilde) v /= total * width;
  return d;
}

PolarDistribution histogramPolar(const std::vector<Eigen::Vector3d>& u, const Eigen::Vector3d& n,
                                 const std::vector<double>& weights, int bins) {
  const double nn = n.norm();
  if (!(nn > 0.0) || !std::isfinite(nn)) throw InputError("polar histogram: axis n is zero");
  std::vector<double> theta;
  theta.reserve(u.size());
  for (std::size_t k = 0; k < u.size(); ++k) {
    const double un = u[k].norm();
    if (!(un > 0.0) || !std::isfinite(un)) {
      throw InputError(fmt::format("polar histogram: orientation {} is zero or not finite", k));
    }
    theta.push_back(std::acos(std::min(1.0, std::abs(u[k].dot(n)) / (un * nn))));
  }
  return histogramPolar(theta, weights, bins);
}

PolarDistribution polarFromFbar(const std::function<double(double)>& fbar,
                                const std::vector<double>& edges, int nodesPerBin) {
  if (edges.size() < 2) throw InputError("polar distribution: need at least one bin");
  if (nodesPerBin < 1) throw InputError("polar distribution: nodesPerBin must be >= 1");
  const GaussLegendreRule gl = GaussLegendreRule::on(nodesPerBin, 0.0, 1.0);
  PolarDistribution d;
  d.edges = edges;
  d.f_tilde.assign(edges.size() - 1, 0.0);
  double total = 0.0;
  for (std::size_t i = 0; i + 1 < edges.size(); ++i) {
    const double a = edges[i];
    const double w = edges[i + 1] - a;
    double s = 0.0;
    for (std::size_t k = 0; k < gl.x.size(); ++k) {
      const double t = a + w * gl.x[k];
      const double f = fbar(t);
      if (!std::isfinite(f)) {
        throw NumericalError(fmt::format("polar distribution: fbar({}) is not finite", t));
      }
      s += gl.w[k] * w * f * std::sin(t);
    }
    d.f_tilde[i] = s / w;
    total += s;
  }
  d.validate("polar distribution", true);
  if (!(total > 0.0)) throw NumericalError("polar distribution: fbar has no positive mass");
  for (double& v : d.f_tilde) v /= total;
  return d;
}

PolarDistribution polarFromFbar(const std::function<double(double)>& fbar, int bins, int nodesPerBin) {
  return polarFromFbar(fbar, uniformPolarEdges(bins), nodesPerBin);
}

PolarDistribution polarFromCentresDeg(const std::vector<double>& c, const std::vector<double>& density,
                                      const std::string& context) {
  if (c.size() != density.size()) {
    throw InputError(fmt::format("{}: {} angles but {} density values", context, c.size(),
                                 density.size()));
  }
  if (c.size() < 2) throw InputError(context + ": need at least two bins");
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (!std::isfinite(c[i]) || c[i] < -kSlack || c[i] > 90.0 + kSlack) {
      throw InputError(fmt::format("{}: angle {} = {} deg is outside [0, 90]", context, i, c[i]));
    }
    if (i > 0 && !(c[i] > c[i - 1])) {
      throw InputError(fmt::format("{}: angles are not strictly increasing at bin {}", context, i));
    }
  }
  const std::size_t n = c.size();
  std::vector<double> e(n + 1);
  for (std::size_t i = 1; i < n; ++i) e[i] = 0.5 * (c[i - 1] + c[i]);
  e[0] = std::max(0.0, c[0] - 0.5 * (c[1] - c[0]));
  e[n] = std::min(90.0, c[n - 1] + 0.5 * (c[n - 1] - c[n - 2]));
  PolarDistribution d;
  d.edges.resize(n + 1);
  for (std::size_t i = 0; i <= n; ++i) d.edges[i] = e[i] / kRadToDeg;
  d.f_tilde = density;
  d.validate(context);
  return d;
}

PolarDistribution rebinPolar(const PolarDistribution& src, const std::vector<double>& edges) {
  src.validate("rebin source", true);
  if (edges.size() < 2) throw InputError("rebin: need at least one target bin");
  for (std::size_t i = 1; i < edges.size(); ++i) {
    if (!(edges[i] > edges[i - 1])) throw InputError("rebin: target edges not strictly increasing");
  }
  // Cumulative mass at the source edges.
  const std::vector<double> m = src.masses();
  std::vector<double> cdf(src.edges.size(), 0.0);
  for (std::size_t i = 0; i < m.size(); ++i) cdf[i + 1] = cdf[i] + m[i];
  auto cumulative = [&](double x) {
    if (x <= src.edges.front()) return 0.0;
    if (x >= src.edges.back()) return cdf.back();
    const auto it = std::upper_bound(src.edges.begin(), src.edges.end(), x);
    const auto i = static_cast<std::size_t>(it - src.edges.begin()) - 1;
    const double frac = (x - src.edges[i]) / (src.edges[i + 1] - src.edges[i]);
    return cdf[i] + frac * m[i];
  };
  PolarDistribution d;
  d.edges = edges;
  d.f_tilde.resize(edges.size() - 1);
  double prev = cumulative(edges[0]);
  for (std::size_t i = 0; i + 1 < edges.size(); ++i) {
    const double next = cumulative(edges[i + 1]);
    d.f_tilde[i] = (next - prev) / (edges[i + 1] - edges[i]);
    prev = next;
  }
  return d;
}

}  // namespace granlc::solver
