#include "dem/contact/HertzNormal.hpp"

#include <fmt/format.h>

#include "core/Error.hpp"

namespace granlc::dem {

HertzNormal::HertzNormal(const Params& p)
    : Estar_(p.effectiveYoungs), k43Estar_(4.0 / 3.0 * p.effectiveYoungs), twoEstar_(2.0 * p.effectiveYoungs) {
  if (!(std::isfinite(p.effectiveYoungs) && p.effectiveYoungs > 0.0))
    throw ParameterError("effective_youngs_modulus", "finite and > 0", fmt::format("{}", p.effectiveYoungs));
}

}  // namespace granlc::dem
