#pragma once
// Initial distributions for the Smoluchowski solver, as coefficient vectors of a basis.
#include <array>
#include <functional>
#include <vector>

#include "solver/basis/SphericalTransform.hpp"

namespace granlc::solver {

// Project a function of u onto the transform's basis (exact for band-limited functions).
std::vector<double> projectFunction(SphericalTransform& t,
                                    const std::function<double(const std::array<double, 3>&)>& f);

// f = 1/(4π).
std::vector<double> isotropicState(const SphericalHarmonicBasis& b);

// Isotropic plus a small, normalisation-preserving l = 2 perturbation that tilts toward
// the in-plane direction at angle `angle_deg` from x (amplitude relative to f_00).
std::vector<double> perturbedState(const SphericalHarmonicBasis& b, double amplitude, double angle_deg);

// A Maier–Saupe-like nematic f ∝ exp(strength · P2(u·n)), n in the flow–gradient plane at
// angle `angle_deg` from x (or an arbitrary unit vector), normalised; projected on the basis.
std::vector<double> nematicState(SphericalTransform& t, double strength, const std::array<double, 3>& n);
std::vector<double> nematicState(SphericalTransform& t, double strength, double angle_deg);

}  // namespace granlc::solver
