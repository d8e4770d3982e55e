#include "dem/VelocityVerlet.hpp"

#include "dem/LeesEdwardsBox.hpp"
#include "dem/Particles.hpp"
#include "dem/RotationIntegrator.hpp"

namespace granlc::dem {

void VelocityVerlet::firstHalf(Particles& p, LeesEdwardsBox& box, double dt) const {
  const std::size_t n = p.size();
  const double h = 0.5 * dt;
  for (std::size_t i = 0; i < n; ++i) {
    p.v[i] += (h / p.mass[i]) * p.force[i];
    p.x[i] += dt * p.v[i];
  }
  rotation_.halfKick(p, dt);
  rotation_.drift(p, dt);
  box.advance(dt);
  box.wrapAll(p);
}

void VelocityVerlet::secondHalf(Particles& p, double dt) const {
  const std::size_t n = p.size();
  const double h = 0.5 * dt;
  for (std::size_t i = 0; i < n; ++i) p.v[i] += (h / p.mass[i]) * p.force[i];
  rotation_.halfKick(p, dt);
}

}  // namespace granlc::dem
