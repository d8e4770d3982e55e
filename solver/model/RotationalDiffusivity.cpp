#include "solver/model/RotationalDiffusivity.hpp"

#include <cmath>
#include <numbers>

namespace granlc::solver {

RotationalDiffusivity RotationalDiffusivity::constant(double dr) {
  RotationalDiffusivity d;
  d.dr_ = dr;
  return d;
}

RotationalDiffusivity RotationalDiffusivity::tube(double cD, double nu, double alpha, double phi) {
  RotationalDiffusivity d;
  d.tube_ = true;
  d.cD_ = cD;
  d.nu_ = nu;
  d.alpha_ = alpha;
  d.phi_ = phi;
  return d;
}

double RotationalDiffusivity::value(double S2) const {
  if (!tube_) return dr_;
  const double pi = std::numbers::pi;
  const double g = (1.0 + pi / alpha_) + (2.0 * pi / alpha_ - 1.0) * S2 * S2;
  return cD_ * std::pow(6.0 * phi_ * alpha_ * alpha_ / pi * g, -nu_);
}

double RotationalDiffusivity::derivative(double S2) const {
  if (!tube_) return 0.0;
  const double pi = std::numbers::pi;
  const double g = (1.0 + pi / alpha_) + (2.0 * pi / alpha_ - 1.0) * S2 * S2;
  const double dg = 2.0 * (2.0 * pi / alpha_ - 1.0) * S2;
  return -nu_ * value(S2) / g * dg;
}

}  // namespace granlc::solver
