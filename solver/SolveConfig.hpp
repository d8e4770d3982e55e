#pragma once
// SolveConfig: every parameter of `granlc solve` (the steady state, or the evolution over a
// given strain, of Eq. 1; docs/model.md §2). One field per parameter, with its default; the
// keys, units and ranges are listed once, in describe(). The whole struct is written into
// every output file (/config).
//
// Closures (docs/model.md §2.2–2.4). Default: the documented pre-calibration "screened Jeffery"
// drive (η0 = 12°) with the tube model C_D = 1, ν = 2 — reported as "uncalibrated closures".
// With friction-switch = true, c0, c2, s2, C_D and ν are each interpolated between their
// μp → 0 (`*-low`) and μp → ∞ (`*-high`) values by the two-state switch at friction `mu`.
#include <string>
#include <vector>

#include "solver/model/ExcludedVolumeKernel.hpp"
#include "solver/model/ModelNames.hpp"
#include "solver/model/SmoluchowskiModel.hpp"
#include "solver/basis/SphericalHarmonicBasis.hpp"

namespace granlc {
class ParameterSet;
}

namespace granlc::solver {

struct SolveConfig {
  // Grains and packing.
  std::string shape{names::kSpheroid};  // one of shapeNames() (solver/model/ModelNames.hpp)
  double alpha = 5.0;                  // aspect ratio >= 1
  double phi = 0.6;                    // packing fraction in (0, 1)
  std::string kernel{names::kAuto};    // one of kernelNames()
  // Rotational diffusivity.
  std::string diffusivity{names::kTube};  // one of diffusivityNames()
  double dr = 1e-3;                    // constant D̃_r (diffusivity = constant)
  double cd = 1.0;                     // tube prefactor C_D
  double nu = 2.0;                     // tube exponent ν
  // Driving flux.
  std::string drive{names::kScreenedJeffery};  // one of driveNames()
  double eta0 = 12.0;                  // screened Jeffery: angle of zero rotation [deg]
  double c0 = 0.0, c2 = 0.0, s2 = 0.0; // empirical: ω_z/γ̇ = c0 + c2 cos 2ϑ + s2 sin 2ϑ
  // Two-state friction switch.
  bool friction_switch = false;
  double mu = 0.0;                     // interparticle friction μp
  double mu_t = 0.1, k = 1.75;         // switch: S = 1/(1 + (μ/μt)^−k)
  double c0_low = 0.0, c0_high = 0.0, c2_low = 0.0, c2_high = 0.0, s2_low = 0.0, s2_high = 0.0;
  double cd_low = 1.0, cd_high = 1.0, nu_low = 2.0, nu_high = 2.0;
  // Calibrated closures: a `granlc calibrate` file (calibration/CalibrationTable.hpp). The
  // command sets the switch fields above from it for (alpha, mu) before solving.
  std::string calibration;
  // Resolution.
  int L = 0;                           // truncation degree; 0 = chosen from tail-tol
  double tail_tol = 1e-8;              // max |f_LM| / f_00 accepted at l = L
  int l_start = 24;                    // first L of the automatic search
  int l_max = 256;                     // largest L of the automatic search
  std::string symmetry = "auto";       // auto | reflection | full
  // Initial state.
  std::string initial = "nematic";     // nematic | perturbed | isotropic | file
  double initial_angle = 0.0;          // director angle in the flow–gradient plane [deg]
  double initial_strength = 5.0;       // nematic start f ∝ exp(strength P2(u·n))
  double initial_amplitude = 0.05;     // perturbed start: relative l = 2 amplitude
  std::string initial_file;            // initial = file: a granlc solve output
  // Time integration / steady solve.
  std::string mode = "steady";         // steady | strain
  double strain = 30.0;                // mode = strain: strain to integrate
  double max_strain = 2e4;             // mode = steady: give up beyond this strain
  std::string method = "kinsol";       // kinsol (falls back to cvode) | cvode
  double steady_tol = 1e-8;            // ‖∂f/∂γ‖₂ ≤ steady-tol · D̃_r · ‖f‖₂
  double rtol = 1e-9, atol = 1e-14;    // CVODE tolerances (tight enough for steady-tol 1e-8)
  std::string linear_solver = "auto";  // auto | dense | gmres
  std::string preconditioner = "sparse";  // sparse (exact Jacobian, LU) | diagonal (diffusion)
  // Output.
  int bins = 90;                       // polar bins on [0°, 90°]
  int profile_bins = 15;               // ω̃(ϑ) bins on [−90°, 90°)

  void describe(ParameterSet& ps);
  void validate() const;

  KernelKind resolvedKernel() const;
  // The model at truncation L (the Gaussian-overlap kernel is projected up to L).
  SmoluchowskiModel model(int L) const;
  Symmetry resolvedSymmetry() const;
  bool uncalibrated() const;
};

}  // namespace granlc::solver
