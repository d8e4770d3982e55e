#include "dem/integrate/VelocityVerlet.hpp"

#include "dem/LeesEdwardsBox.hpp"
#include "dem/Particles.hpp"
#include "dem/integrate/RotationIntegrator.hpp"

namespace granlc::dem {

namespace {
// Element-wise loops run on the OpenMP threads above this size (the result does not
// depend on the thread count).
constexpr long kParallelMin = 512;
}  // namespace

void VelocityVerlet::firstHalf(Particles& p, LeesEdwardsBox& box, double dt) const {
  const long n = static_cast<long>(p.size());
  const double h = 0.5 * dt;
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (long ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    p.v[i] += (h / p.mass[i]) * p.force[i];
    p.x[i] += dt * p.v[i];
  }
  rotation_.halfKick(p, dt);
  rotation_.drift(p, dt);
  box.advance(dt);
  box.wrapAll(p);
}

void VelocityVerlet::secondHalf(Particles& p, double dt) const {
  const long n = static_cast<long>(p.size());
  const double h = 0.5 * dt;
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (long ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    p.v[i] += (h / p.mass[i]) * p.force[i];
  }
  rotation_.halfKick(p, dt);
}

}  // namespace granlc::dem
