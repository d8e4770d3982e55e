#pragma once
// DriveSensitivity: derivatives of a steady state's fit observables — the rotation profile
// ω̃(ϑ) (rotationProfile, solver/observe/Observables.hpp), S2 and the director angle η — with respect
// to the empirical drive coefficients (c0, c2, s2) (solver/model/DrivingFlux.hpp, docs/model.md §2.3),
// by the implicit function theorem instead of steady solves at perturbed coefficients.
//
// At a steady state F(f*; c) = 0 (F = SteadyResidual: rhs with the f_00 row replaced by the
// normalisation) the tangent is
//   t_j = ∂f*/∂c_j = −A⁻¹ ∂F/∂c_j,   A = ∂F/∂f at f*,
// with A the assembled sparse Jacobian (LinearizedOperator, factorised by
// SparsePreconditioner::setupSteady), refined iteratively against the exact action of A
// (central differences of rhs along t with step 1e-2 ‖f‖∞/‖t‖∞: exact for the quadratic rhs
// up to round-off, O(step²) where D̃_r depends on the order) so that
// the result does not rely on the assembled matrix being exact (it is not for potentials
// above its degree cap). The drift is linear in c, so ∂F/∂c_j is the difference of rhs at
// c + e_j and c (exact to round-off; row 0 is zero). An observable O(f; c) — the profile depends
// on c also through the current — then has
//   dO/dc_j = [O(f* + ε t_j; c + ε e_j) − O(f* − ε t_j; c − ε e_j)] / 2ε
// (central differences of a smooth function, no solves), ε‖t_j‖∞ = 1e-5 f_00.
//
// Why: near zero drive the director becomes a soft mode (every rotation of the equilibrium
// nematic is steady), ∂η/∂c is large, and re-solving at perturbed c means rotating the
// state — slow for Newton (the rotation is curved in coefficient space) and for time
// integration (the soft mode relaxes at a rate ∝ the drive). Here that costs one sparse LU.
#include <array>
#include <vector>

#include "solver/SmoluchowskiSolver.hpp"
#include "solver/SolveConfig.hpp"

namespace granlc::solver {

struct DriveDerivatives {
  // Index j = 0, 1, 2 for c0, c2, s2.
  std::array<std::vector<double>, 3> profile;  // ∂ω̃(ϑ_i)/∂c_j, bins of config.profile_bins
  std::array<double, 3> S2{}, eta_deg{};       // ∂S2/∂c_j, ∂η/∂c_j (degrees)
  std::array<std::vector<double>, 3> tangent;  // t_j in the solution's basis order
  int refinements = 0;                         // iterative-refinement steps taken (all j)
};

class DriveSensitivity {
 public:
  // config: the solve's configuration (drive = empirical, fixed L = steady.L); steady: its
  // result (status steady). Throws InputError for a mismatch, NumericalError if the
  // refinement does not converge (a singular Jacobian: not a steady state).
  DriveSensitivity(const SolveConfig& config, const SolveResult& steady);
  DriveDerivatives derivatives() const;

 private:
  SolveConfig config_;
  const SolveResult& steady_;
};

}  // namespace granlc::solver
