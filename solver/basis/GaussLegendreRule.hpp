#pragma once
// Gauss–Legendre quadrature nodes and weights to full double precision (a view of the
// cached rule of EquilibriumQuadrature.hpp, mapped to [a, b]), for the small fixed-order quadratures of the
// Jeffery reference, the 2D projection and the polar-histogram bin averages.
#include <vector>

namespace granlc::solver {

struct GaussLegendreRule {
  std::vector<double> x;  // nodes in (a, b), ascending
  std::vector<double> w;  // weights, Σ w = b − a

  // n >= 1 nodes on [a, b]. Exact for polynomials of degree < 2n.
  static GaussLegendreRule on(int n, double a = -1.0, double b = 1.0);
};

}  // namespace granlc::solver
