#include "dem/Particles.hpp"

namespace granlc::dem {

void Particles::resize(std::size_t n) {
  id.resize(n, 0);
  x.resize(n, Vec3::Zero());
  image.resize(n, Lattice3::Zero());
  v.resize(n, Vec3::Zero());
  omega.resize(n, Vec3::Zero());
  q.resize(n, Quat::Identity());
  semiAxes.resize(n, Vec3::Zero());
  radius.resize(n, 0.0);
  mass.resize(n, 0.0);
  inertia.resize(n, Vec3::Zero());
  force.resize(n, Vec3::Zero());
  torque.resize(n, Vec3::Zero());
  if (!shape.empty()) shape.resize(n, Superellipsoid::sphere(1.0));
}

void Particles::setShapes(double n1, double n2) {
  shape.clear();
  shape.reserve(size());
  for (std::size_t i = 0; i < size(); ++i) {
    shape.emplace_back(semiAxes[i].x(), semiAxes[i].z(), n1, n2);
    radius[i] = shape.back().boundingRadius();
  }
}

}  // namespace granlc::dem
