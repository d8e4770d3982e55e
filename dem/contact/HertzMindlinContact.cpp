#include "dem/contact/HertzMindlinContact.hpp"

#include <fmt/format.h>

#include "core/Error.hpp"

namespace granlc::dem {

HertzMindlinContact::Params HertzMindlinContact::Params::fromMaterial(const MaterialParams& m, double restitution,
                                                                      double friction, TensileMode tensile,
                                                                      double tangentialDamping) {
  return {HertzNormal::Params::fromMaterial(m), NormalDamping::Params{restitution, tensile},
          MindlinTangential::Params::fromMaterial(m, friction, tangentialDamping)};
}

HertzMindlinContact::HertzMindlinContact(const Params& p)
    : normal_(p.normal),
      damping_(p.damping),
      tangential_(p.tangential),
      k43Estar_(4.0 / 3.0 * p.normal.effectiveYoungs),
      twoEstar_(2.0 * p.normal.effectiveYoungs),
      eightGstar_(8.0 * p.tangential.effectiveShear),
      C_(damping_.prefactor()),
      clamp_(damping_.clampsTensile()) {
  if (!(std::isfinite(p.normal.effectiveYoungs) && p.normal.effectiveYoungs > 0.0))
    throw ParameterError("effective_youngs_modulus", "finite and > 0", fmt::format("{}", p.normal.effectiveYoungs));
}

}  // namespace granlc::dem
