#include "dem/contact/MaterialParams.hpp"

#include <cmath>

#include <fmt/format.h>

#include "core/Error.hpp"

namespace granlc::dem {

MaterialParams::MaterialParams(double E, double nu) : youngsModulus(E), poissonRatio(nu) {
  if (!(std::isfinite(E) && E > 0.0)) throw ParameterError("youngs_modulus", "finite and > 0", fmt::format("{}", E));
  if (!(nu > -1.0 && nu < 0.5)) throw ParameterError("poisson_ratio", "in (-1, 0.5)", fmt::format("{}", nu));
}

MaterialParams MaterialParams::fromKappa(double kappa, double pressure, double nu) {
  if (!(std::isfinite(kappa) && kappa >= 2000.0)) throw ParameterError("kappa", ">= 2000 and finite", fmt::format("{}", kappa));
  if (!(std::isfinite(pressure) && pressure > 0.0)) throw ParameterError("pressure", "finite and > 0", fmt::format("{}", pressure));
  return MaterialParams(std::pow(kappa, 1.5) * pressure, nu);
}

}  // namespace granlc::dem
