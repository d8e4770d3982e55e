#include "dem/SphereRotation.hpp"

#include <cmath>

#include "dem/Particles.hpp"

namespace granlc::dem {

void SphereRotation::halfKick(Particles& p, double dt) const {
  const std::size_t n = p.size();
  const double h = 0.5 * dt;
  for (std::size_t i = 0; i < n; ++i) p.omega[i] += (h / p.inertia[i].x()) * p.torque[i];
}

void SphereRotation::drift(Particles& p, double dt) const {
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& w = p.omega[i];
    const double rate = w.norm();
    const double angle = rate * dt;
    if (angle == 0.0) continue;
    const double half = 0.5 * angle;
    const double s = std::sin(half) / rate;
    const Quat r(std::cos(half), s * w.x(), s * w.y(), s * w.z());
    p.q[i] = (r * p.q[i]).normalized();
  }
}

}  // namespace granlc::dem
