#pragma once
// The two-state switch applied to the drive coefficients (docs/calibration.md, step 2; docs/calibration.md
// step 2): for the runs of one aspect ratio with switch weights S_i = S(μp_i) and drive fits
// c_i = (c0, c2, s2)_i with 3×3 covariances C_i (calibration/DriveFit.hpp),
//   c_i = (1 − S_i) c_low + S_i c_high,
// fitted jointly for the three coefficients by generalised least squares: each run's residual
// is whitened, W_i (c_i − c(S_i)) with W_i C_i W_iᵀ = 1 (W = Λ^(−1/2) Vᵀ from C = V Λ Vᵀ,
// eigenvalues floored at 1e-12 λ_max), and the whitened problem is solved by GSL
// (stats::NonlinearLeastSquares, σ = 1, so the covariance is unscaled).
//
// Why not one fit per coefficient with the standard errors: near zero drive (low friction)
// a drive fit fixes one combination of (c0, c2, s2) — the rotation rate at the director —
// to round-off and leaves the others loose; the diagonal errors are then all large and the
// low state is set by the high-friction runs instead (measured: the α = 3 low state came out
// with c0 > 0 and the model director at −11° against the DEM's 21°).
//
// A covariance that is not finite or not positive (λ_max ≤ 0) falls back to the diagonal of
// standard errors; those runs are listed in Result::diagonalFallback. Errors (InputError):
// lengths differ, fewer than two runs, a fit without c0, c2, s2.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "stats/FitResult.hpp"

namespace granlc::calibration {
using stats::FitResult;

class DriveSwitchFit {
 public:
  struct Result {
    FitResult fit;  // c0_low, c2_low, s2_low, c0_high, c2_high, s2_high
    std::vector<std::size_t> diagonalFallback;
  };
  static Result fit(const std::vector<double>& S, const std::vector<FitResult>& drives, const std::string& context);

  // The (c0, c2, s2) of a drive fit, and its whitening W (W C Wᵀ = 1 with the eigenvalues of
  // C floored at 1e-12 λ_max); none when the covariance is not finite or λ_max ≤ 0.
  // InputError: a fit without c0, c2, s2.
  static Eigen::Vector3d coefficients(const FitResult& drive);
  static std::optional<Eigen::Matrix3d> whitening(const FitResult& drive);
  // Whether a run's own data determine its drive: |c| > ratio · √λ_max(C) (the largest
  // standard error in any direction of coefficient space). Measured on this project's runs
  // (docs/calibration.md): the α = 3 runs at μp ≤ 0.1 have |c| ≈ 0.004–0.03 against
  // √λ_max ≈ 0.1–0.3 — their profiles are zero within errors and their S2, η fix only the
  // direction of c, not its size — every other run |c|/√λ_max > 20. False when the
  // covariance is unusable.
  static bool identified(const FitResult& drive, double ratio);
  // Row k of ∂(W c(S))/∂(c_low, c_high) with c(S) = (1 − S) c_low + S c_high: the whitened
  // residual row of a run in this fit and of an anchor in JointDriveFit (g has size 6).
  static void switchedRow(double S, const Eigen::Matrix3d& W, Eigen::Index k, Eigen::Ref<Eigen::VectorXd> g);
};

}  // namespace granlc::calibration
