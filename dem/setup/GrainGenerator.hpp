#pragma once
// Polydisperse spherical grains (docs/model.md §3): diameters drawn uniformly in
// [1 − δ, 1 + δ] × nominal, then rescaled so that the number mean of the volume-equivalent
// diameters (for spheres: the diameters) is exactly 1 (docs/model.md §1 units). Density ρ;
// mass ρ π d³/6; moment of inertia (2/5) m r² about every axis; ids 1 … N (stable for the
// whole run); orientations uniformly random (q from normalised Gaussian 4-vectors);
// positions and velocities zero (Insertion places them).
//
// Shapes (docs/dem-shapes.md): withShape(alpha, n1, n2) makes every grain the
// Superellipsoid (a, c = α a, n1, n2) scaled to its volume-equivalent diameter (the drawn
// diameter), with mass ρV and the principal moments of dem/shape/Superellipsoid; Particles::shape
// is filled (radius = bounding radius). The random numbers drawn are the same as for spheres.
#include <cstddef>
#include <random>

#include "dem/Particles.hpp"

namespace granlc::dem {

class GrainGenerator {
 public:
  GrainGenerator(std::size_t count, double polydispersity, double density = 1.0);
  // Non-spherical grains (n1 = n2 = 2: spheroids, α = 1 gives spheres through the shape path).
  GrainGenerator& withShape(double alpha, double n1, double n2);
  Particles generate(std::mt19937_64& rng) const;
  // Total grain volume of p (shape volumes when p.shaped(), else spheres).
  static double solidVolume(const Particles& p);
  // Fill mass and inertia of spheres of the given radius and density.
  static void setSphere(Particles& p, std::size_t i, double radius, double density);

 private:
  std::size_t count_;
  double delta_, density_;
  bool shaped_ = false;
  double alpha_ = 1.0, n1_ = 2.0, n2_ = 2.0;
};

}  // namespace granlc::dem
