#pragma once
#include <limits>
// Fit of the drive coefficients (c0, c2, s2) of the empirical driving flux (docs/calibration.md, step 1;
// solver/model/DrivingFlux.hpp) to a measured in-plane rotation profile ω̃(ϑ) with standard
// errors (DEM: /profile/omega_tilde, omega_tilde_err; docs/dem.md).
//
// Model: the continuum steady state of Eq. 1 for the given closures (SolveConfig `base`:
// shape, α, φ, kernel, D̃_r, L, ...) with drive = empirical (c0, c2, s2); its profile
// ω̃(ϑ) is computed from the *total* current (solver/observe/Observables.hpp), on
// the same bins as the measurement. GSL nonlinear least squares
// (stats::NonlinearLeastSquares) with weights 1/σ_i² minimises
//   χ² = Σ_i [ω̃_model(ϑ_i; c) − ω̃_i]² / σ_i²;
// errors are the unscaled covariance (σ known; FitResult.hpp). The Jacobian comes from the
// implicit function theorem at the steady state (solver/model/DriveSensitivity.hpp: one sparse
// LU, no further solves); each steady solve is warm-started from the previous solution
// (same L).
//
// Initial guess (docs/calibration.md, step 1: J̃ ≈ measured current + D̃_r ∇(ln f + U)): for a grain in
// the flow–gradient plane at angle ϑ the total rotation rate is
//   ω_z^tot(ϑ) = ⟨1 − u_z²⟩ (c0 + c2 cos 2ϑ + s2 sin 2ϑ) − D̃_r ∂_ϑ (ln f + U).
// With f approximated by a uniaxial Maier–Saupe form f ∝ exp(a P2(u·n)) of the measured S2
// (a from S2 by inversion) and the mean-field potential U = −U2 S2 P2(u·n) (U4 dropped),
//   ∂_ϑ (ln f + U) = −(3/2)(a − U2 S2) sin 2(ϑ − η),
// and ⟨1 − u_z²⟩ = (2 + S2)/3 (uniaxial about an in-plane director). The guess is the
// weighted linear least-squares fit of c0 + c2 cos 2ϑ + s2 sin 2ϑ to
//   [−ω̃_i/2 − D̃_r (3/2)(a − U2 S2) sin 2(ϑ_i − η)] / ⟨1 − u_z²⟩.
//
// Bins with σ ≤ 0 or non-finite ω̃/σ (e.g. empty bins) are left out; at least four bins
// must remain (InputError otherwise). The profile bins must be the uniform bins of
// [−90°, 90°) (centres checked to 1e-6°). A model state that is not steady (tumbling,
// wagging, not converged) is a NumericalError naming (c0, c2, s2).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "solver/model/DrivingFlux.hpp"
#include "solver/SmoluchowskiSolver.hpp"
#include "solver/SolveConfig.hpp"
#include "stats/FitResult.hpp"

namespace granlc::calibration {
using stats::FitResult;

class DriveFit {
 public:
  struct Profile {
    std::vector<double> theta_deg;  // bin centres, uniform bins on [−90°, 90°)
    std::vector<double> omega;      // ω̃(ϑ)
    std::vector<double> sigma;      // standard errors (> 0)
    // Optional director constraints (NaN: not used): the measured S2 and director angle η
    // with their standard errors enter as two further residuals, (model − DEM)/σ. At low
    // friction ω̃(ϑ) is nearly zero and does not fix the drive's anisotropic part, so the
    // profile alone leaves η undetermined (docs/calibration.md "Drive fit").
    double S2 = std::numeric_limits<double>::quiet_NaN(), S2_err = std::numeric_limits<double>::quiet_NaN();
    double eta_deg = std::numeric_limits<double>::quiet_NaN(), eta_err = std::numeric_limits<double>::quiet_NaN();
  };
  // Measured state used only by the initial guess.
  struct State {
    double S2 = 0.0;
    double eta_deg = 0.0;
  };
  struct Options {
    int maxIterations = 100;
    // A fourth parameter `offset` b added to every model profile bin: the fit then matches
    // the shape of ω̃(ϑ), not its mean (docs/calibration.md "Profile offset"). A steady
    // mean-field state this ordered carries almost no net rotation (ω̃ ≈ 1e-5 at S2 = 0.9)
    // while the DEM's grains flip individually (ω̃ = 0.03–0.09): without the offset the fit
    // is pushed to the edge of director tumbling. The S2 and η residuals take no offset.
    // Measured worse than without on data/'s runs (docs/calibration.md): off by default.
    bool profileOffset = false;
  };

  // `base` provides every closure except the drive; base.profile_bins and base.drive are
  // set here. `base` must use a fixed L (L > 0) so that the Jacobian is smooth.
  DriveFit(solver::SolveConfig base, Options options);
  explicit DriveFit(solver::SolveConfig base) : DriveFit(std::move(base), Options{}) {}

  // The model profile for coefficients c (bins of base.profile_bins), warm-started, followed
  // by the model's S2 and η (degrees).
  std::vector<double> modelProfile(const solver::DriveCoefficients& c);
  // ∂(model profile, S2, η)/∂(c0, c2, s2) at the steady state of c (solved first unless it
  // is the last one solved; NumericalError if c has no steady state): one row per entry of
  // modelProfile's vector.
  std::vector<Eigen::Vector3d> modelJacobian(const solver::DriveCoefficients& c);
  // The vector a trial step without a steady state gets (residuals ~1e6 σ, rejected by a
  // trust region): profile bins ω̃_i + 1e6 max(σ_i, 1e-3), then S2 and η at 1e6.
  static std::vector<double> penaltyProfile(const Profile& p);
  // The guess described above (U2 from the kernel at base.alpha, base.phi; D̃_r = base
  // constant value or the tube model at S2).
  solver::DriveCoefficients initialGuess(const Profile& p, const State& s) const;
  // Fit from the guess (or from `start`). Result names: c0, c2, s2 (then offset, with
  // Options::profileOffset; started at the weighted mean of DEM − model at the start).
  FitResult fit(const Profile& p, const State& s);
  FitResult fit(const Profile& p, const solver::DriveCoefficients& start);

  int solves() const { return solves_; }

 private:
  void checkProfile(const Profile& p) const;
  std::vector<double> lastProfile() const;  // modelProfile's vector of the last solve
  solver::SolveConfig base_;
  Options options_;
  std::vector<int> warmDegree_, warmOrder_;
  std::vector<double> warmValues_;
  solver::SolveResult last_;          // the last steady solve, at lastAt_
  solver::DriveCoefficients lastAt_;
  int solves_ = 0;
};

}  // namespace granlc::calibration
