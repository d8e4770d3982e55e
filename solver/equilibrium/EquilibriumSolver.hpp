#pragma once
// EquilibriumSolver: every self-consistent uniaxial solution of the extended
// Maier–Saupe / Parsons–Lee mean field (docs/model.md §2.1, paper Eq. 2):
//
//   f(u) ∝ exp(Σ_l U_l S_l P_l(u·n)),   S_l = ⟨P_l(u·n)⟩_f,   l even ≥ 2,
//
// for given steric strengths U_l = −F(φ) B_l (U[l], l = 0..L; U[0] is ignored, odd
// entries must be 0). The paper kernels give U2, U4; the Gaussian-overlap kernel all l.
//
// Free energy (per particle, units kT, relative to the isotropic state). The mean-field
// functional is  F[f] = ∫ f ln f dΩ + (1/2) F(φ) ∫∫ f V̄ f dΩ dΩ′ ; with V̄ = Σ B_l P_l,
// the addition theorem and U_l = −F(φ) B_l its anisotropic part is
//   F[f] = ∫ f ln f dΩ − (1/2) Σ_l U_l S_l² + const.
// At a self-consistent f = exp(h)/(4πZ), h = Σ U_l S_l P_l, Z = ∫_0^1 e^h dx:
//   ∫ f ln f = Σ U_l S_l² − ln(4πZ), so F = (1/2) Σ U_l S_l² − ln Z − ln 4π.
// The isotropic state (S = 0, Z = 1) has F = −ln 4π, hence
//   freeEnergy = F − F_iso = (1/2) Σ_l U_l S_l² − ln Z.
// (Stationary points of F[f] are exactly the self-consistent solutions; the global
// minimum is the branch with the lowest freeEnergy; a nematic branch that is stable has
// freeEnergy < 0 above the transition.)
//
// Stability: the Landau free energy Φ(s) = g(s) − (1/2) Σ U_l |s_l|² over the moments
// s_lm = ⟨√(4π/(2l+1)) Y_lm⟩ (g = the Legendre transform of ln Z, Hessian C⁻¹ with C the
// covariance of those harmonics under f) has Hessian C⁻¹ − diag(U_l). For uniaxial f, C is
// block-diagonal in m; each block is tested through I − Lᵀ U L (C = L Lᵀ, same inertia).
// The m = 1 block has one zero mode (rotation of the director, v_l ∝ S_l √(l(l+1))),
// excluded. Isotropic: stable iff U_l < 2l + 1 for every l (docs/model.md §4.4: perturbations
// decay at rate l(l+1) D̃_r (1 − U_l/(2l+1))).
//
// Method (every branch, not only the stable one). Let p be the lowest l with U_l != 0
// (p = 2 in practice). The primary order parameter s = S_p is scanned on a grid of
// `gridPoints` values on (min P_p, 1) (cosine-clustered toward both ends, so S up to
// 1 − 1e-6 is resolved); at each s the other S_l (U_l != 0) are solved self-consistently at
// fixed field U_p s by Newton, by continuation outward from s = 0. The residual
// R(s) = ⟨P_p⟩ − s vanishes at the isotropic point s = 0 identically, so the scanned
// function is G(s) = R(s)/s, smooth through 0 with G(0) = U_p/(2p+1) − 1; its sign
// changes are bracketed and polished with gsl_root_fsolver_brent, then every root is
// polished by Newton on the full system in long double (residual ~1e-17). The isotropic
// branch is added exactly. The scan is adaptive: G is first evaluated on every
// coarseStride-th grid point, then on every grid point of the coarse cells beside a coarse
// local minimum of |G| (where two roots of equal-sign ends can hide) or a failed
// evaluation. Limitation: two roots closer than one grid cell (within ~1e-6 in U of a
// fold) are not resolved.
//
// Conventions of f, its Legendre coefficients a_l and f̄, f̃: MaierSaupeDistribution.hpp.
#include <cstddef>
#include <vector>

#include "solver/equilibrium/EquilibriumBranch.hpp"

namespace granlc::solver {

class EquilibriumSolver {
 public:
  struct Options {
    int gridPoints = 1500;  // scan points for the primary order parameter
    int coarseStride = 10;  // first pass on every coarseStride-th scan point (1: all)
  };

  // All branches: isotropic first, then the others by decreasing S2. Exactly one has
  // globalMinimum = true. Throws granlc::InputError for non-finite U or nonzero odd U_l,
  // granlc::NumericalError if the polishing fails.
  static std::vector<EquilibriumBranch> solve(const std::vector<double>& U);
  static std::vector<EquilibriumBranch> solve(const std::vector<double>& U, const Options& options);

  // Index of the branch with globalMinimum (0 if none is flagged).
  static std::size_t globalMinimum(const std::vector<EquilibriumBranch>& branches);

  // 1 − max_l U_l/(2l+1) (> 0: the isotropic state is linearly stable).
  static double isotropicMargin(const std::vector<double>& U);

  struct Transition {
    double scale = 0.0;          // U_transition = scale · shape
    std::vector<double> U;       // scale · shape
    EquilibriumBranch ordered;   // the ordered branch with freeEnergy = 0 there
  };
  // The isotropic–ordered transition along U = λ·shape (equal free energies of the
  // isotropic and the lowest ordered branch), by bisection on "is the global minimum
  // ordered" and gsl_root_fsolver_brent on the free energy of the ordered branch.
  // For pure P2 (shape = {0, 0, 1}) it is U = 4.5415, S2 = 0.4290 (docs/model.md §4.2).
  // Throws NumericalError if no ordered state becomes the global minimum.
  static Transition transitionPoint(const std::vector<double>& shape);
  static Transition transitionPoint(const std::vector<double>& shape, const Options& options);
};

}  // namespace granlc::solver
