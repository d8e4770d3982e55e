#include "dem/contact/NormalDamping.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>
#include <utility>

#include <fmt/format.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <gsl/gsl_roots.h>

#include "core/Error.hpp"

namespace granlc::dem {

namespace {

struct OdeParams {
  double b;
  bool clamp;
};

// y = (x, x'); the force vanishes for x ≤ 0 (separated grains fly freely).
int impactRhs(double /*t*/, const double y[], double f[], void* params) {
  const auto* p = static_cast<const OdeParams*>(params);
  const double x = std::max(y[0], 0.0);
  double g = x * std::sqrt(x) + p->b * std::sqrt(std::sqrt(x)) * y[1];
  if (p->clamp) g = std::max(g, 0.0);
  f[0] = y[1];
  f[1] = -g;
  return GSL_SUCCESS;
}

struct RootParams {
  double target;
  TensileMode mode;
};

double restitutionResidual(double C, void* params) {
  const auto* p = static_cast<const RootParams*>(params);
  return NormalDamping::dimensionlessImpact(C, p->mode).restitution - p->target;
}

}  // namespace

NormalDamping::Impact NormalDamping::dimensionlessImpact(double prefactor, TensileMode mode) {
  OdeParams op{std::sqrt(1.5) * prefactor, mode == TensileMode::Clamp};
  gsl_odeiv2_system sys{impactRhs, nullptr, 2, &op};
  const gsl_odeiv2_step_type* type = gsl_odeiv2_step_rk8pd;
  gsl_odeiv2_step* step = gsl_odeiv2_step_alloc(type, 2);
  gsl_odeiv2_control* control = gsl_odeiv2_control_y_new(1e-13, 1e-13);
  gsl_odeiv2_evolve* evolve = gsl_odeiv2_evolve_alloc(2);
  double y[2] = {0.0, 1.0};
  double t = 0.0, h = 1e-3, xmax = 0.0;
  const double tEnd = 1e4;  // far beyond any contact for e ≥ 1e-3
  bool separated = false;
  while (t < tEnd) {
    const int status = gsl_odeiv2_evolve_apply(evolve, control, step, &sys, &t, tEnd, &h, y);
    if (status != GSL_SUCCESS) break;
    xmax = std::max(xmax, y[0]);
    if (y[0] < 0.0 && t > 0.0) {
      separated = true;
      break;
    }
  }
  gsl_odeiv2_evolve_free(evolve);
  gsl_odeiv2_control_free(control);
  gsl_odeiv2_step_free(step);
  if (!separated || !(y[1] < 0.0)) return {0.0, INFINITY, xmax};
  // After separation the motion is free: x = x'(τ − τ_c).
  return {-y[1], t - y[0] / y[1], xmax};
}

double NormalDamping::calibrate(double e, TensileMode mode) {
  if (e >= 1.0) return 0.0;
  RootParams rp{e, mode};
  // Bracket: e(C) decreases from e(0) = 1; expand from the Tsuji value.
  double lo = 0.0, hi = std::max(tsujiPrefactor(e), 0.05);
  while (dimensionlessImpact(hi, mode).restitution > e) {
    lo = hi;
    hi *= 2.0;
    if (hi > 64.0) throw ParameterError("restitution", "achievable by the damping model (e too small)", fmt::format("{}", e));
  }
  gsl_function F{restitutionResidual, &rp};
  gsl_root_fsolver* s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  gsl_root_fsolver_set(s, &F, lo, hi);
  double C = 0.5 * (lo + hi);
  for (int it = 0; it < 200; ++it) {
    if (gsl_root_fsolver_iterate(s) != GSL_SUCCESS) break;
    C = gsl_root_fsolver_root(s);
    const double a = gsl_root_fsolver_x_lower(s), c = gsl_root_fsolver_x_upper(s);
    if (gsl_root_test_interval(a, c, 1e-14, 1e-12) == GSL_SUCCESS) break;
  }
  gsl_root_fsolver_free(s);
  return C;
}

double NormalDamping::tsujiPrefactor(double e) {
  if (e >= 1.0) return 0.0;
  const double le = std::log(e);
  return -2.0 * std::sqrt(5.0 / 6.0) * le / std::sqrt(le * le + std::numbers::pi * std::numbers::pi);
}

NormalDamping::NormalDamping(const Params& p) : p_(p) {
  if (!(p.restitution > 0.0 && p.restitution <= 1.0))
    throw ParameterError("restitution", "in (0, 1]", fmt::format("{}", p.restitution));
  static std::mutex mutex;
  static std::map<std::pair<double, int>, double> cache;
  const auto key = std::make_pair(p.restitution, static_cast<int>(p.tensile));
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, calibrate(p.restitution, p.tensile)).first;
  C_ = it->second;
}

}  // namespace granlc::dem
