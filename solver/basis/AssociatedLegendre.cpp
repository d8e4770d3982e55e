#include "solver/basis/AssociatedLegendre.hpp"

#include <cmath>
#include <numbers>

namespace granlc::solver {

void associatedLegendre(int m, int lmax, double x, double* out) {
  if (lmax < m) return;
  const double s = std::sqrt(std::max(0.0, (1.0 - x) * (1.0 + x)));
  // P̄_m^m = sqrt((2m+1)/(4π (2m)!)) (2m−1)!! s^m, built as a product to avoid overflow.
  double pmm = 1.0 / std::sqrt(4.0 * std::numbers::pi);
  for (int k = 1; k <= m; ++k) {
    pmm *= std::sqrt((2.0 * k + 1.0) / (2.0 * k)) * s;
  }
  out[0] = pmm;
  if (lmax == m) return;
  double pm1 = std::sqrt(2.0 * m + 3.0) * x * pmm;
  out[1] = pm1;
  double p2 = pmm, p1 = pm1;
  const double mm = static_cast<double>(m) * m;
  for (int l = m + 2; l <= lmax; ++l) {
    const double ll = static_cast<double>(l) * l;
    const double a = std::sqrt((4.0 * ll - 1.0) / (ll - mm));
    const double lm1 = l - 1.0;
    const double b = std::sqrt((lm1 * lm1 - mm) / (4.0 * lm1 * lm1 - 1.0));
    const double p = a * (x * p1 - b * p2);
    out[l - m] = p;
    p2 = p1;
    p1 = p;
  }
}

void associatedLegendreDTheta(int m, int lmax, double x, double s, const double* p, double* out) {
  // dP̄_l^m/dθ = [ l x P̄_l^m − sqrt((2l+1)(l²−m²)/(2l−1)) P̄_{l−1}^m ] / sin θ
  const double mm = static_cast<double>(m) * m;
  for (int l = m; l <= lmax; ++l) {
    const double ll = static_cast<double>(l) * l;
    double v = l * x * p[l - m];
    if (l > m) v -= std::sqrt((2.0 * l + 1.0) * (ll - mm) / (2.0 * l - 1.0)) * p[l - 1 - m];
    out[l - m] = v / s;
  }
}

}  // namespace granlc::solver
