#pragma once
// Polydisperse spherical grains (DESIGN.md §4): diameters drawn uniformly in
// [1 − δ, 1 + δ] × nominal, then rescaled so that the number mean of the volume-equivalent
// diameters (for spheres: the diameters) is exactly 1 (DESIGN.md §2 units). Density ρ;
// mass ρ π d³/6; moment of inertia (2/5) m r² about every axis; ids 1 … N (stable for the
// whole run); orientations uniformly random (q from normalised Gaussian 4-vectors);
// positions and velocities zero (Insertion places them).
#include <cstddef>
#include <random>

#include "dem/Particles.hpp"

namespace granlc::dem {

class GrainGenerator {
 public:
  GrainGenerator(std::size_t count, double polydispersity, double density = 1.0);
  Particles generate(std::mt19937_64& rng) const;
  // Total grain volume of p (spheres).
  static double solidVolume(const Particles& p);
  // Fill mass and inertia of spheres of the given radius and density.
  static void setSphere(Particles& p, std::size_t i, double radius, double density);

 private:
  std::size_t count_;
  double delta_, density_;
};

}  // namespace granlc::dem
