#include "dem/integrate/TimeStep.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace granlc::dem {

double TimeStep::rayleighTime(double radius, double density, double youngsModulus, double poisson) {
  const double G = youngsModulus / (2.0 * (1.0 + poisson));
  return std::numbers::pi * radius * std::sqrt(density / G) / (0.1631 * poisson + 0.8766);
}

double TimeStep::hertzTime(double radius, double density, double youngsModulus, double poisson,
                           double impactSpeed) {
  const double mass = density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  const double mEff = 0.5 * mass;
  const double rEff = 0.5 * radius;
  const double eEff = youngsModulus / (2.0 * (1.0 - poisson * poisson));
  const double k = 4.0 / 3.0 * eEff * std::sqrt(rEff);
  return 2.9432 * std::pow(5.0 * mEff / (4.0 * k), 0.4) * std::pow(impactSpeed, -0.2);
}

double TimeStep::automatic(double fraction, double radius, double density, double youngsModulus,
                           double poisson, double impactSpeed) {
  return fraction * std::min(rayleighTime(radius, density, youngsModulus, poisson),
                             hertzTime(radius, density, youngsModulus, poisson, impactSpeed));
}

}  // namespace granlc::dem
