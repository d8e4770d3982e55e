// Implementation of solver/steady/SteadyStatus.hpp.
#include "solver/steady/SteadyStatus.hpp"

#include <array>
#include <ostream>

#include "core/Error.hpp"

namespace granlc::solver {

namespace {
constexpr std::array kAll{SteadyStatus::Steady,   SteadyStatus::StrainReached, SteadyStatus::Tumbling,
                          SteadyStatus::Wagging,  SteadyStatus::NotConverged,  SteadyStatus::UnderResolved};
}  // namespace

std::string toString(SteadyStatus status) {
  switch (status) {
    case SteadyStatus::Steady: return "steady";
    case SteadyStatus::StrainReached: return "strain-reached";
    case SteadyStatus::Tumbling: return "tumbling";
    case SteadyStatus::Wagging: return "wagging";
    case SteadyStatus::NotConverged: return "not-converged";
    case SteadyStatus::UnderResolved: return "under-resolved";
  }
  return "unknown";
}

SteadyStatus steadyStatusFromString(const std::string& name) {
  for (const SteadyStatus s : kAll)
    if (toString(s) == name) return s;
  throw InputError("unknown steady-state status \"" + name + "\"");
}

std::ostream& operator<<(std::ostream& os, SteadyStatus status) { return os << toString(status); }

}  // namespace granlc::solver
