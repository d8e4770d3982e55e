#include "dem/contact/MindlinTangential.hpp"

#include <fmt/format.h>

#include "core/Error.hpp"

namespace granlc::dem {

MindlinTangential::Params MindlinTangential::Params::fromMaterial(const MaterialParams& m, double friction,
                                                                  double dampingRatio) {
  Params p{m.effectiveShear(), friction, dampingRatio, CoulombNormal::Positive};
  if (!(friction >= 0.0 && friction <= 100.0)) throw ParameterError("friction", "in [0, 100]", fmt::format("{}", friction));
  if (!(std::isfinite(dampingRatio) && dampingRatio >= 0.0))
    throw ParameterError("tangential_damping", "finite and >= 0", fmt::format("{}", dampingRatio));
  return p;
}

MindlinTangential::MindlinTangential(const Params& p) : p_(p), eightGstar_(8.0 * p.effectiveShear) {
  if (!(p.effectiveShear > 0.0)) throw ParameterError("effective_shear_modulus", "> 0", fmt::format("{}", p.effectiveShear));
  (void)Params::fromMaterial(MaterialParams(1.0), p.friction, p.dampingRatio);  // range checks
}

}  // namespace granlc::dem
