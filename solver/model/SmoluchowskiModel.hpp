#pragma once
// The physical content of Eq. 1 (docs/model.md §2):
//   ∂f/∂γ = −∇·(J̃ f) + D̃_r(f) ∇·(∇f + f ∇U),   U_lm = −(4π/(2l+1)) U_l f_lm (Funk–Hecke),
// with steric strengths U_l = −F(φ) B_l, the driving flux J̃ and the diffusivity D̃_r.
#include <vector>

#include "solver/model/DrivingFlux.hpp"
#include "solver/model/RotationalDiffusivity.hpp"

namespace granlc::solver {

struct SmoluchowskiModel {
  std::vector<double> U;  // U[l], l = 0..; entries beyond the problem's L are ignored
  DrivingFlux drive = DrivingFlux::none();
  RotationalDiffusivity diffusivity = RotationalDiffusivity::constant(1.0);

  // Highest l <= lmax with U_l != 0 (0 if none).
  int potentialDegree(int lmax) const {
    int d = 0;
    for (int l = 2; l <= lmax && l < static_cast<int>(U.size()); l += 2)
      if (U[static_cast<std::size_t>(l)] != 0.0) d = l;
    return d;
  }
};

}  // namespace granlc::solver
