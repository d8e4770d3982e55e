#include "solver/model/TwoStateSwitch.hpp"

#include <cmath>

namespace granlc::solver {

double TwoStateSwitch::weight(double mu) const {
  if (mu <= 0.0) return 0.0;
  // 1/(1 + (μ/μt)^(−k)): the power tends to +∞ as μ → 0 (S → 0) and to 0 as μ → ∞ (S → 1),
  // so the expression stays finite at both ends.
  return 1.0 / (1.0 + std::pow(mu / mu_t, -k));
}

}  // namespace granlc::solver
