// Implementation of solver/equilibrium/MaierSaupeDistribution.hpp.
#include "solver/equilibrium/MaierSaupeDistribution.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include "core/Error.hpp"
#include "solver/equilibrium/EquilibriumQuadrature.hpp"

namespace granlc::solver {

namespace {

constexpr long double kFourPi = 4.0L * std::numbers::pi_v<long double>;

std::vector<double> cleanField(std::vector<double> h) {
  if (h.empty()) h.assign(1, 0.0);
  h[0] = 0.0;
  for (std::size_t l = 1; l < h.size(); l += 2) h[l] = 0.0;
  for (const double v : h)
    if (!std::isfinite(v)) throw std::invalid_argument("MaierSaupeDistribution: non-finite field coefficient");
  // Drop trailing zeros so that L is the true degree of h.
  while (h.size() > 1 && h.back() == 0.0) h.pop_back();
  return h;
}

}  // namespace

MaierSaupeDistribution::MaierSaupeDistribution() : h_(1, 0.0) {}

MaierSaupeDistribution::MaierSaupeDistribution(const std::vector<double>& U, const std::vector<double>& S) {
  const std::size_t n = std::min(U.size(), S.size());
  std::vector<double> h(std::max<std::size_t>(n, 1), 0.0);
  for (std::size_t l = 2; l < n; l += 2) h[l] = U[l] * S[l];
  h_ = cleanField(std::move(h));
  normalise();
}

MaierSaupeDistribution MaierSaupeDistribution::fromField(const std::vector<double>& h) {
  MaierSaupeDistribution d;
  d.h_ = cleanField(h);
  d.normalise();
  return d;
}

int MaierSaupeDistribution::quadratureNodes(int lmax) const {
  // exp(h) near its maximum varies on the scale 1/|h'|; at x = 1, h'(1) = Σ h_l l(l+1)/2,
  // and Gauss–Legendre needs ~ c·√|h'| nodes (Chebyshev decay of exp of a linear function).
  // The margins are generous; convergence is checked in tests (n against 2n).
  const int L = static_cast<int>(h_.size()) - 1;
  double sharp = 0.0;
  for (int l = 2; l <= L; l += 2) sharp += std::fabs(h_[static_cast<std::size_t>(l)]) * l * (l + 1) / 2.0;
  const double n = 96.0 + 2.0 * L + 0.5 * std::max(lmax, 0) + 5.0 * std::sqrt(sharp);
  const int rounded = 32 * static_cast<int>(std::ceil(std::max(n, 192.0) / 32.0));
  return std::min(rounded, 1 << 15);
}

long double MaierSaupeDistribution::exponentLong(long double x, std::vector<long double>& p) const {
  const int L = static_cast<int>(h_.size()) - 1;
  if (L < 2) return 0.0L;
  p.resize(static_cast<std::size_t>(L) + 1);
  eqdetail::legendreP(L, x, p.data());
  long double e = 0.0L;
  for (int l = 2; l <= L; l += 2) e += static_cast<long double>(h_[static_cast<std::size_t>(l)]) * p[static_cast<std::size_t>(l)];
  return e;
}

double MaierSaupeDistribution::exponent(double cosTheta) const {
  std::vector<long double> p;
  return static_cast<double>(exponentLong(std::fabs(static_cast<long double>(cosTheta)), p));
}

void MaierSaupeDistribution::normalise() {
  const auto rule = eqdetail::GaussLegendre01::get(quadratureNodes(0));
  std::vector<long double> p;
  std::vector<long double> e(static_cast<std::size_t>(rule->size()));
  long double hmax = std::max(exponentLong(0.0L, p), exponentLong(1.0L, p));
  for (int i = 0; i < rule->size(); ++i) {
    e[static_cast<std::size_t>(i)] = exponentLong(rule->nodes()[static_cast<std::size_t>(i)], p);
    hmax = std::max(hmax, e[static_cast<std::size_t>(i)]);
  }
  long double z = 0.0L;
  for (int i = 0; i < rule->size(); ++i)
    z += rule->weights()[static_cast<std::size_t>(i)] * std::exp(e[static_cast<std::size_t>(i)] - hmax);
  hmax_ = static_cast<double>(hmax);
  logZ_ = static_cast<double>(hmax + std::log(z));
}

double MaierSaupeDistribution::value(double cosTheta) const {
  if (!(std::fabs(cosTheta) <= 1.0)) throw std::invalid_argument("MaierSaupeDistribution::value: |cos θ| > 1");
  std::vector<long double> p;
  const long double e = exponentLong(std::fabs(static_cast<long double>(cosTheta)), p);
  return static_cast<double>(std::exp(e - static_cast<long double>(logZ_)) / kFourPi);
}

std::vector<double> MaierSaupeDistribution::orderParameters(int lmax) const {
  if (lmax < 0) throw std::invalid_argument("MaierSaupeDistribution::orderParameters: lmax < 0");
  const auto rule = eqdetail::GaussLegendre01::get(quadratureNodes(lmax));
  std::vector<long double> sum(static_cast<std::size_t>(lmax) + 1, 0.0L);
  std::vector<long double> pl(static_cast<std::size_t>(lmax) + 1);
  std::vector<long double> ph;
  long double z = 0.0L;
  const long double hmax = hmax_;
  for (int i = 0; i < rule->size(); ++i) {
    const long double x = rule->nodes()[static_cast<std::size_t>(i)];
    const long double w = rule->weights()[static_cast<std::size_t>(i)] * std::exp(exponentLong(x, ph) - hmax);
    eqdetail::legendreP(lmax, x, pl.data());
    z += w;
    for (int l = 0; l <= lmax; l += 2) sum[static_cast<std::size_t>(l)] += w * pl[static_cast<std::size_t>(l)];
  }
  std::vector<double> s(static_cast<std::size_t>(lmax) + 1, 0.0);
  for (int l = 0; l <= lmax; l += 2) s[static_cast<std::size_t>(l)] = static_cast<double>(sum[static_cast<std::size_t>(l)] / z);
  s[0] = 1.0;
  return s;
}

double MaierSaupeDistribution::orderParameter(int l) const {
  if (l < 0) throw std::invalid_argument("MaierSaupeDistribution::orderParameter: l < 0");
  return orderParameters(l)[static_cast<std::size_t>(l)];
}

std::vector<double> MaierSaupeDistribution::legendreCoefficients(int lmax) const {
  std::vector<double> a = orderParameters(lmax);
  for (int l = 0; l <= lmax; ++l)
    a[static_cast<std::size_t>(l)] = static_cast<double>((2.0L * l + 1.0L) / kFourPi * static_cast<long double>(a[static_cast<std::size_t>(l)]));
  return a;
}

std::vector<double> MaierSaupeDistribution::fBar(const std::vector<double>& thetaRad) const {
  std::vector<double> out;
  out.reserve(thetaRad.size());
  for (const double t : thetaRad) out.push_back(value(std::clamp(std::fabs(std::cos(t)), 0.0, 1.0)));
  return out;
}

std::vector<double> MaierSaupeDistribution::fTilde(const std::vector<double>& thetaRad) const {
  std::vector<double> out = fBar(thetaRad);
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] *= static_cast<double>(kFourPi) * std::fabs(std::sin(thetaRad[i]));
  return out;
}

std::vector<double> MaierSaupeDistribution::binProbabilities(int bins) const {
  if (bins < 1) throw std::invalid_argument("MaierSaupeDistribution: bins must be >= 1");
  gsl_set_error_handler_off();
  constexpr int kNodes = 32;
  gsl_integration_glfixed_table* table = gsl_integration_glfixed_table_alloc(kNodes);
  if (table == nullptr) throw NumericalError("gsl_integration_glfixed_table_alloc failed");
  const double dtheta = std::numbers::pi / 2.0 / bins;
  std::vector<double> prob(static_cast<std::size_t>(bins));
  std::vector<long double> p;
  const long double logZ = logZ_;
  for (int b = 0; b < bins; ++b) {
    long double sum = 0.0L;
    for (int i = 0; i < kNodes; ++i) {
      double t = 0.0;
      double w = 0.0;
      const int status = gsl_integration_glfixed_point(b * dtheta, (b + 1) * dtheta, static_cast<size_t>(i), &t, &w, table);
      if (status != GSL_SUCCESS) {
        gsl_integration_glfixed_table_free(table);
        throw NumericalError(std::string("gsl_integration_glfixed_point: ") + gsl_strerror(status));
      }
      const long double x = std::cos(static_cast<long double>(t));
      sum += static_cast<long double>(w) * std::exp(exponentLong(x, p) - logZ) * std::sin(static_cast<long double>(t));
    }
    prob[static_cast<std::size_t>(b)] = static_cast<double>(sum);  // (1/Z) ∫ e^h sinθ dθ
  }
  gsl_integration_glfixed_table_free(table);
  return prob;
}

std::vector<double> MaierSaupeDistribution::binnedFTilde(int bins) const {
  std::vector<double> p = binProbabilities(bins);
  const double dtheta = std::numbers::pi / 2.0 / bins;
  for (double& v : p) v /= dtheta;
  return p;
}

std::vector<double> MaierSaupeDistribution::binnedFBar(int bins) const {
  std::vector<double> p = binProbabilities(bins);
  const double dtheta = std::numbers::pi / 2.0 / bins;
  for (int b = 0; b < bins; ++b) {
    // cos a − cos b = 2 sin((a+b)/2) sin((b−a)/2), without cancellation.
    const double mid = (b + 0.5) * dtheta;
    const double omega = 4.0 * std::numbers::pi * 2.0 * std::sin(mid) * std::sin(0.5 * dtheta);
    p[static_cast<std::size_t>(b)] /= omega;
  }
  return p;
}

std::vector<double> MaierSaupeDistribution::binCentresDeg(int bins) {
  if (bins < 1) throw std::invalid_argument("MaierSaupeDistribution: bins must be >= 1");
  std::vector<double> c(static_cast<std::size_t>(bins));
  for (int b = 0; b < bins; ++b) c[static_cast<std::size_t>(b)] = 90.0 * (b + 0.5) / bins;
  return c;
}

}  // namespace granlc::solver
