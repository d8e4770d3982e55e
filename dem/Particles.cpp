#include "dem/Particles.hpp"

namespace granlc::dem {

void Particles::resize(std::size_t n) {
  id.resize(n, 0);
  x.resize(n, Vec3::Zero());
  v.resize(n, Vec3::Zero());
  omega.resize(n, Vec3::Zero());
  q.resize(n, Quat::Identity());
  semiAxes.resize(n, Vec3::Zero());
  radius.resize(n, 0.0);
  mass.resize(n, 0.0);
  inertia.resize(n, Vec3::Zero());
  force.resize(n, Vec3::Zero());
  torque.resize(n, Vec3::Zero());
}

}  // namespace granlc::dem
