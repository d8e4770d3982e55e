#pragma once
// StabilityCheck: is a stationary state of Eq. 1 linearly stable?
//
// A Newton solve finds stationary states whatever their stability — e.g. the mirror state
// of a flow-aligned nematic, or a stationary state inside the tumbling regime — so a KINSOL
// answer is only accepted once this check passes (SteadyStateSolver).
//
// Method: power iteration on the Cayley transform C = (A − σI)⁻¹ (A + σI) of the exact
// Jacobian A (LinearizedOperator, assembled sparse; SparseLU of A − σI). C maps the left
// half plane into the unit disc, so |μ| = |λ + σ|/|λ − σ| > 1 exactly for eigenvalues with
// Re λ > 0. The normalisation direction (f_00, λ = 0) is projected out at every iteration;
// the growth per iteration of ‖Cᵏ v‖ over the last iterations estimates max |μ|.
#include <vector>

#include "solver/model/SmoluchowskiProblem.hpp"

namespace granlc::solver {

struct StabilityReport {
  bool stable = true;
  double growth = 0.0;      // estimated max |μ| (> 1: unstable)
  double rate = 0.0;        // the corresponding Re λ estimate, σ (g − 1)/(g + 1) for real λ
  int iterations = 0;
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

}  // namespace granlc::solver
