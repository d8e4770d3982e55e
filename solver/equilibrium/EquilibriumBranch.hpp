#pragma once
// One self-consistent solution ("branch") of the uniaxial extended Maier–Saupe /
// Parsons–Lee equilibrium (docs/model.md §2.1), as found by EquilibriumSolver.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "solver/equilibrium/MaierSaupeDistribution.hpp"

namespace granlc::solver {

struct EquilibriumBranch {
  // S_l = ⟨P_l(u·n)⟩ for l = 0..max(L, 4), L = U.size() − 1 (S[0] = 1, odd l = 0).
  // Higher l: distribution.orderParameters(l).
  std::vector<double> S;
  // Free energy per particle relative to the isotropic state, in units of kT:
  // F = (1/2) Σ_l U_l S_l² − ln Z, Z = ∫_0^1 exp(Σ_l U_l S_l P_l(x)) dx (see EquilibriumSolver.hpp).
  double freeEnergy = 0.0;
  // Local minimum of the mean-field free energy against ALL perturbations of f
  // (uniaxial and biaxial, every (l, m) with U_l != 0), director rotations excepted.
  bool stable = false;
  // "isotropic" (S = 0), "prolate" (S2 > 0) or "oblate" (S2 < 0).
  std::string kind;
  // The branch of lowest free energy among those found (exactly one per solve()).
  bool globalMinimum = false;
  // Smallest eigenvalue of I − C^{1/2} U C^{1/2} over all m-blocks, C the covariance of
  // the harmonics of degree l (U_l != 0) under f, the Goldstone (director-rotation) mode
  // excluded: > 0 for a local minimum; 1 − max_l U_l/(2l+1) for the isotropic branch.
  double stabilityMargin = 0.0;
  // The same restricted to uniaxial perturbations (m = 0 block).
  double uniaxialMargin = 0.0;
  // Eigenvalue of the director-rotation mode (m = 1 block); zero up to rounding for a
  // self-consistent anisotropic solution (a check of the solution). NaN for isotropic.
  double goldstone = std::numeric_limits<double>::quiet_NaN();
  // max_l |S_l − ⟨P_l⟩_f| over the l with U_l != 0 after polishing.
  double residual = 0.0;
  // f_eq of this branch: value(cos θ), legendreCoefficients(lmax), fBar/fTilde, ...
  MaierSaupeDistribution distribution;

  double S2() const { return S.size() > 2 ? S[2] : 0.0; }
  double S4() const { return S.size() > 4 ? S[4] : 0.0; }
};

}  // namespace granlc::solver
