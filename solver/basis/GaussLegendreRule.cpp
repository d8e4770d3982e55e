#include "solver/basis/GaussLegendreRule.hpp"

#include <stdexcept>

#include "solver/equilibrium/EquilibriumQuadrature.hpp"

namespace granlc::solver {

GaussLegendreRule GaussLegendreRule::on(int n, double a, double b) {
  if (n < 1) throw std::invalid_argument("GaussLegendreRule: n must be >= 1");
  // The project's one Gauss–Legendre rule (GSL nodes polished in long double, cached),
  // mapped from [0, 1] to [a, b].
  const auto rule = eqdetail::GaussLegendre01::get(n);
  GaussLegendreRule r;
  r.x.resize(static_cast<std::size_t>(n));
  r.w.resize(static_cast<std::size_t>(n));
  const long double len = static_cast<long double>(b) - static_cast<long double>(a);
  for (std::size_t i = 0; i < r.x.size(); ++i) {
    r.x[i] = static_cast<double>(static_cast<long double>(a) + len * rule->nodes()[i]);
    r.w[i] = static_cast<double>(len * rule->weights()[i]);
  }
  return r;
}

}  // namespace granlc::solver
