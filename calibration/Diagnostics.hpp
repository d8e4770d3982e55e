#pragma once
// The paper's diagnostics of one steady state (docs/calibration.md, step 4; paper Figs. 3–4, SI
// "Jensen–Shannon divergence"), for a DEM run or any measured (α, φ, ω̃, D̃_r, S2, f̃(θ)):
//
//   S2eq  the Maier–Saupe / Parsons–Lee S2 of the global free-energy minimum at the
//         measured φ (kernel of the shape, solver/model/ExcludedVolumeKernel.hpp, U = −F(φ) B);
//   Π  = |ω̃| / (2 D̃_r U2 S2eq)   — undefined (std::nullopt, written as null) where
//         S2eq = 0 (isotropic theory) or U2 ≤ 0; never infinity;
//   Pe = |ω̃| / (2 D̃_r)  (= Π U2 S2eq where Π is defined);
//   |S2 − S2eq| / S2                (undefined where S2 = 0);
//   √JSD of the measured f̃(θ) against the equilibrium f̃eq(θ) (exact bin averages of
//   the Maier–Saupe distribution on the same bins) and, when given, against the
//   calibrated continuum solution's f̃(θ) (solver/observe/JensenShannon.hpp: same bins compared
//   bin by bin, other grids re-binned).
//
// Errors (granlc::InputError naming the quantity): α < 1, φ outside (0, 1), D̃_r ≤ 0,
// non-finite ω̃ or S2, an f̃ that is not a valid polar distribution.
#include <optional>
#include <string>
#include <vector>

#include "solver/model/ExcludedVolumeKernel.hpp"
#include "solver/observe/PolarHistogram.hpp"

namespace granlc::calibration {

struct DiagnosticsInput {
  solver::KernelKind kernel = solver::KernelKind::SpheroidBernePechukas;
  double alpha = 1.0;
  double phi = 0.6;
  double omega_tilde = 0.0;  // ω̃ = −2⟨ω_z⟩/γ̇
  double dr = 0.0;           // D̃_r
  double S2 = 0.0;           // measured S2
  std::optional<solver::PolarDistribution> f_tilde;        // measured f̃(θ)
  std::optional<solver::PolarDistribution> f_tilde_model;  // calibrated continuum f̃(θ)
};

struct DiagnosticsResult {
  double U2 = 0.0, U4 = 0.0;
  double S2eq = 0.0, S4eq = 0.0;  // order of the equilibrium (global minimum) branch
  std::optional<double> Pi;
  double Pe = 0.0;
  std::optional<double> relative_deviation;  // |S2 − S2eq| / S2
  std::optional<double> sqrt_jsd_equilibrium;
  std::optional<double> sqrt_jsd_model;
  solver::PolarDistribution f_tilde_equilibrium;  // on the measured bins (90 uniform bins if none)
};

class Diagnostics {
 public:
  static DiagnosticsResult compute(const DiagnosticsInput& in);
  // The pieces, for hand checks: Π (nullopt where S2eq ≤ 1e-8 or U2 ≤ 0) and Pe.
  static std::optional<double> ericksen(double omegaTilde, double dr, double U2, double S2eq);
  static double peclet(double omegaTilde, double dr) ;
};

}  // namespace granlc::calibration
