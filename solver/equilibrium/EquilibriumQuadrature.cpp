// Implementation of solver/equilibrium/EquilibriumQuadrature.hpp.
#include "solver/equilibrium/EquilibriumQuadrature.hpp"

#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include "core/Error.hpp"

namespace granlc::solver::eqdetail {

void legendreP(int lmax, long double x, long double* out) {
  out[0] = 1.0L;
  if (lmax >= 1) out[1] = x;
  for (int l = 1; l < lmax; ++l) {
    const long double ll = static_cast<long double>(l);
    out[l + 1] = ((2.0L * ll + 1.0L) * x * out[l] - ll * out[l - 1]) / (ll + 1.0L);
  }
}

namespace {

// P_n(t) and P_n'(t) on [-1, 1].
void legendreAndDerivative(int n, long double t, long double& p, long double& dp) {
  long double p0 = 1.0L;
  long double p1 = t;
  if (n == 0) {
    p = 1.0L;
    dp = 0.0L;
    return;
  }
  for (int l = 1; l < n; ++l) {
    const long double ll = static_cast<long double>(l);
    const long double p2 = ((2.0L * ll + 1.0L) * t * p1 - ll * p0) / (ll + 1.0L);
    p0 = p1;
    p1 = p2;
  }
  p = p1;
  const long double nn = static_cast<long double>(n);
  // Not used at t = ±1 (never a Gauss node).
  dp = nn * (t * p1 - p0) / (t * t - 1.0L);
}

}  // namespace

GaussLegendre01::GaussLegendre01(int n) {
  if (n < 1) throw std::invalid_argument("GaussLegendre01: n must be >= 1");
  gsl_set_error_handler_off();
  gsl_integration_glfixed_table* table = gsl_integration_glfixed_table_alloc(static_cast<size_t>(n));
  if (table == nullptr)
    throw NumericalError("gsl_integration_glfixed_table_alloc failed for n = " + std::to_string(n));
  x_.resize(static_cast<std::size_t>(n));
  w_.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    double xi = 0.0;
    double wi = 0.0;
    const int status = gsl_integration_glfixed_point(-1.0, 1.0, static_cast<size_t>(i), &xi, &wi, table);
    if (status != GSL_SUCCESS) {
      gsl_integration_glfixed_table_free(table);
      throw NumericalError(std::string("gsl_integration_glfixed_point: ") + gsl_strerror(status));
    }
    // One (or two) Newton steps in long double: the GSL node is accurate to ~1e-16.
    long double t = xi;
    long double p = 0.0L;
    long double dp = 0.0L;
    for (int it = 0; it < 2; ++it) {
      legendreAndDerivative(n, t, p, dp);
      t -= p / dp;
    }
    legendreAndDerivative(n, t, p, dp);
    const long double w = 2.0L / ((1.0L - t * t) * dp * dp);
    x_[static_cast<std::size_t>(i)] = 0.5L * (1.0L + t);
    w_[static_cast<std::size_t>(i)] = 0.5L * w;
  }
  gsl_integration_glfixed_table_free(table);
}

std::shared_ptr<const GaussLegendre01> GaussLegendre01::get(int n) {
  static std::mutex mutex;
  static std::map<int, std::shared_ptr<const GaussLegendre01>> cache;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    const auto it = cache.find(n);
    if (it != cache.end()) return it->second;
  }
  auto rule = std::make_shared<const GaussLegendre01>(n);
  const std::lock_guard<std::mutex> lock(mutex);
  return cache.emplace(n, std::move(rule)).first->second;
}

}  // namespace granlc::solver::eqdetail
