#pragma once
// The state of all grains, structure of arrays (index i = 0 … N−1; the order may change
// when the engine sorts grains spatially, `id` never does).
//
// Conventions (docs/model.md §1):
//   x      lab-frame position, kept inside the primary box [0, L) by LeesEdwardsBox::wrap;
//   image  the periodic image flags of x: the grain's unwrapped (continuous) position is
//          x + (n_x L_x + n_y S, n_y L_y, n_z L_z), S = LeesEdwardsBox::shift() (docs/dem.md
//          "Small boxes"); counted by LeesEdwardsBox::wrap;
//   v      lab-frame (total) velocity, including the streaming part γ̇ y x̂;
//   omega  lab-frame angular velocity;
//   q      body → lab rotation; the body z axis is the grain's symmetry axis u = q·ẑ;
//   semiAxes  (a, b, c) in the body frame (a = b = c = radius for spheres);
//   radius    bounding-sphere radius (= a for spheres), used by the neighbour search;
//   mass, inertia  (principal moments in the body frame), density ρ = 1 by default;
//   force, torque  lab frame, accumulated by the force loop, zeroed by it each step;
//   shape  per-grain Superellipsoid (semi-axes a = semiAxes.x = semiAxes.y, c = semiAxes.z,
//          exponents n1, n2; docs/shapes.md) — EMPTY for spheres (the sphere fast path);
//          filled by setShapes() for spheroids and rods (docs/dem-shapes.md).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem/shape/Superellipsoid.hpp"
#include "dem/Vec3.hpp"

namespace granlc::dem {

struct Particles {
  std::vector<std::uint64_t> id;
  std::vector<Vec3> x, v, omega;
  std::vector<Lattice3> image;
  std::vector<Quat> q;
  std::vector<Vec3> semiAxes;
  std::vector<double> radius, mass;
  std::vector<Vec3> inertia;
  std::vector<Vec3> force, torque;
  std::vector<Superellipsoid> shape;  // empty: spheres

  std::size_t size() const { return x.size(); }
  bool shaped() const { return !shape.empty(); }
  // Build shape[i] from semiAxes[i] (a = x, c = z) and the exponents (ParameterError from
  // Superellipsoid for invalid values); radius[i] becomes the bounding radius.
  void setShapes(double n1, double n2);
  void resize(std::size_t n);  // every array to n (new entries zero / identity)
  Vec3 axis(std::size_t i) const { return q[i] * Vec3::UnitZ(); }
};

}  // namespace granlc::dem
