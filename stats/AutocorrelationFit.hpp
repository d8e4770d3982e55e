#pragma once
// Fit of the orientational autocorrelation function (docs/model.md §3.7, SI "Rotational
// diffusion", Eq. rot_diffusion_nematic):
//   C(Δγ) = ⟨(u(γ0 + Δγ)·u(γ0))²⟩ = A∞ + (1 − A∞) e^(−Δγ/γ_r),
// giving the rotational diffusivity D̃_r = (1 − A∞)/(4 γ_r).
//
// Internally fitted parameters are (A∞, log γ_r) (γ_r stays positive); analytic Jacobian.
// The result reports (A_inf, gamma_r, D_r); γ_r and D_r carry delta-method errors and the
// 3×3 covariance (rank 2) includes their correlations. dof = points − 2.
//
// Note: the points of a measured C(Δγ) are correlated (overlapping time origins), so the
// reported errors assume independent σ_i and are optimistic for real DEM data.
//
// Errors (granlc::InputError): lengths differ, fewer than four points or three distinct
// lags, Δγ < 0, non-finite values, σ ≤ 0, non-positive initial γ_r.
#include <optional>
#include <vector>

#include "stats/FitResult.hpp"

namespace granlc::stats {

class AutocorrelationFit {
 public:
  struct Guess {
    double aInf, gammaR;
  };

  static double model(double dgamma, double aInf, double gammaR);
  // D̃_r = (1 − A∞)/(4 γ_r).
  static double diffusivity(double aInf, double gammaR) { return (1.0 - aInf) / (4.0 * gammaR); }

  // Without a guess: A∞ from the mean of the last quarter of the lags, γ_r from the first
  // lag where (C − A∞)/(1 − A∞) falls below 1/e.
  static FitResult fit(const std::vector<double>& dgamma, const std::vector<double>& c,
                       const std::vector<double>& sigma = {}, std::optional<Guess> guess = std::nullopt);

  static Guess initialGuess(const std::vector<double>& dgamma, const std::vector<double>& c);
};

}  // namespace granlc::stats
