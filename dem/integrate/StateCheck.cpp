// Implementation of dem/integrate/StateCheck.hpp.
#include "dem/integrate/StateCheck.hpp"

#include <cmath>
#include <cstdint>
#include <string>

#include <fmt/format.h>

#include "core/Error.hpp"
#include "dem/LeesEdwardsBox.hpp"
#include "dem/Particles.hpp"

namespace granlc::dem {

namespace {

[[noreturn]] void blownUp(std::size_t i, std::uint64_t id, const std::string& what) {
  throw NumericalError(fmt::format(
      "the state blew up (grain {} of id {}: {}); the time step is too large for the contacts "
      "(lower dt or dt-fraction) or the start was corrupted",
      i, id, what));
}

}  // namespace

void StateCheck::require(const Particles& p, const LeesEdwardsBox& box, double dt, double skin) {
  const double limit = 0.5 * skin / dt;  // peculiar speed that moves a grain half the skin per step
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.x[i].allFinite()) blownUp(i, p.id[i], "position not finite");
    if (!p.v[i].allFinite()) blownUp(i, p.id[i], "velocity not finite");
    if (!p.omega[i].allFinite()) blownUp(i, p.id[i], "angular velocity not finite");
    if (!p.q[i].coeffs().allFinite()) blownUp(i, p.id[i], "orientation not finite");
    Vec3 peculiar = p.v[i];
    peculiar.x() -= box.streamingVelocity(p.x[i].y());
    if (!(peculiar.norm() <= limit))
      blownUp(i, p.id[i],
              fmt::format("moved {:.3g} d in one step, more than half the skin {:.3g} d", peculiar.norm() * dt, skin));
  }
}

}  // namespace granlc::dem
