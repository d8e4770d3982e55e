#include "dem/integrate/StressBarostat.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/Error.hpp"

namespace granlc::dem {

StressBarostat::StressBarostat(double target, double gain, double maxRate)
    : target_(target), gain_(gain), maxRate_(maxRate) {
  if (!(target > 0.0) || !std::isfinite(target)) throw ParameterError("pressure", "> 0", fmt::format("{}", target));
  if (!(gain > 0.0) || !std::isfinite(gain)) throw ParameterError("barostat-gain", "> 0", fmt::format("{}", gain));
  if (!(maxRate > 0.0) || !std::isfinite(maxRate))
    throw ParameterError("barostat-max-rate", "> 0", fmt::format("{}", maxRate));
}

double StressBarostat::rate(double measured) const {
  return std::clamp(gain_ * (measured - target_) / target_, -maxRate_, maxRate_);
}

}  // namespace granlc::dem
