#pragma once
// StabilityCheck: is a stationary state of Eq. 1 linearly stable?
//
// A Newton solve finds stationary states whatever their stability — e.g. the mirror state
// of a flow-aligned nematic, or a stationary state inside the tumbling regime — so a KINSOL
// answer is only accepted once this check passes (SteadyStateSolver).
//
// Method (checkStability): shift-invert Arnoldi on the exact Jacobian (arnoldiStability
// below, with its own sparse LU), which resolves the slow modes where a stationary state
// loses stability; where Arnoldi gives no verdict (its dominant Ritz pair not converged),
// the Cayley power iteration (cayleyPowerIteration): power iteration on
// C = (A − σI)⁻¹ (A + σI) of the exact Jacobian A (LinearizedOperator, assembled sparse;
// SparseLU of A − σI). C maps the left half plane into the unit disc, so
// |μ| = |λ + σ|/|λ − σ| > 1 exactly for eigenvalues with Re λ > 0. The normalisation
// direction (f_00, λ = 0) is projected out at every iteration; the growth per iteration of
// ‖Cᵏ v‖ over the last iterations estimates max |μ|. The power iteration converges slowly
// where the growth is weak (|μ| near 1, beside the diffusive modes whose μ approach −1): at
// the isotropic state with U2 = 5.1 (rate 0.012 per strain) 30 iterations miss it, Arnoldi
// does not (tests/solver/test_stability_check.cpp).
#include <functional>
#include <vector>

#include "solver/model/SmoluchowskiProblem.hpp"

namespace granlc::solver {

struct StabilityReport {
  bool stable = true;
  double growth = 0.0;      // estimated max |μ| (> 1: unstable)
  double rate = 0.0;        // the corresponding Re λ estimate, σ (g − 1)/(g + 1) for real λ
  int iterations = 0;
  int converged = 0;        // arnoldiStability: Ritz pairs within ritz_tolerance (0: no verdict)
  // The last power iterate, unit norm, f_00 component zero: when !stable it lies in the
  // unstable subspace, the direction in which to leave the stationary state.
  std::vector<double> direction;
};

struct StabilityOptions {
  double sigma = 0.5;       // Cayley shift (≈ the drift rates of Eq. 1, O(0.1–1) per strain)
  int iterations = 30;
  double tolerance = 1e-4;  // unstable if the growth per iteration exceeds 1 + tolerance
  unsigned seed = 12345;
};

StabilityReport checkStability(SmoluchowskiProblem& problem, const std::vector<double>& state,
                               const StabilityOptions& options = {});
StabilityReport cayleyPowerIteration(SmoluchowskiProblem& problem, const std::vector<double>& state,
                                     const StabilityOptions& options = {});

// The same question from a factorisation already held: shift-invert Arnoldi on the
// steady Jacobian P (the exact Jacobian A at the state with row 0, the normalisation,
// replaced by e_0ᵀ — SparsePreconditioner::setupSteady; no pinned rows). On {x : x_0 = 0}
// P equals A and that subspace is invariant, so Krylov vectors kept there see exactly A's
// spectrum without the normalisation mode. m steps of Arnoldi on P⁻¹ give Ritz values
// θ ≈ 1/λ for the eigenvalues λ of A nearest 0 — the slow modes, where a stationary state of
// Eq. 1 loses stability (its fast modes are diffusive, Re λ ≈ −D̃_r l(l+1)). The state is
// unstable if a Ritz pair with relative residual ≤ ritz_tolerance has Re λ > rate_tolerance.
// Reported as checkStability does: growth = max |λ + σ|/|λ − σ| over the converged Ritz
// values (σ = StabilityOptions::sigma; > 1 unstable), rate = the largest Re λ, direction =
// the real part of its Ritz vector. `solve(r, z)` applies P⁻¹ (z may not alias r). When the
// dominant Ritz value (the eigenvalue nearest 0) has not converged, `converged` is 0 and the
// report gives no verdict: use checkStability. Likewise when an unconverged Ritz value points
// to Re λ > 0 (a growing mode not resolved); a converged one with Re λ > 0 is a verdict
// ("unstable") by itself. Assumption: the modes far from 0 are stable (diffusive); a fast
// growing mode that leaves no trace among the Ritz values is not seen.
struct ArnoldiOptions {
  int steps = 24;                 // Krylov dimension m (capped at n − 1)
  double ritz_tolerance = 1e-6;   // relative residual for a Ritz pair to count
  double rate_tolerance = 1e-7;   // Re λ above this is growth (per unit strain)
  double sigma = 0.5;             // only for the reported growth
  unsigned seed = 12345;
};
StabilityReport arnoldiStability(const std::function<void(const double*, double*)>& solve, std::size_t n,
                                 const ArnoldiOptions& options = {});

}  // namespace granlc::solver
