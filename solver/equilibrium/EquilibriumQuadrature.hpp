#pragma once
// Gauss–Legendre rules on x ∈ [0, 1] in extended (long double) precision: the project's one
// Gauss–Legendre rule (also behind SphericalGrid and GaussLegendreRule). For the
// equilibrium (Maier–Saupe) code: f_eq(x) is even in x = cos θ, so every integral over
// the sphere reduces to 4π ∫_0^1 (...) dx.
//
// Nodes come from GSL (gsl_integration_glfixed) and are polished by one Newton step on
// P_n in long double, so that weights and nodes are accurate to ~1e-19: the Legendre
// coefficients of f_eq are then limited by the double-precision inputs only.
// Rules are cached (thread-safe) and shared; a rule is immutable once built.
#include <memory>
#include <vector>

namespace granlc::solver::eqdetail {

class GaussLegendre01 {
 public:
  // The n-point rule on [0, 1] (n >= 1). Weights sum to 1.
  static std::shared_ptr<const GaussLegendre01> get(int n);

  explicit GaussLegendre01(int n);
  int size() const { return static_cast<int>(x_.size()); }
  const std::vector<long double>& nodes() const { return x_; }
  const std::vector<long double>& weights() const { return w_; }

 private:
  std::vector<long double> x_;
  std::vector<long double> w_;
};

// Legendre polynomials P_0..P_lmax at x (three-term recurrence), into out[0..lmax].
void legendreP(int lmax, long double x, long double* out);

}  // namespace granlc::solver::eqdetail
