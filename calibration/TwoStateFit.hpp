#pragma once
// Fit of the paper's two-state friction model (docs/model.md §2.4, SI "Phenomenological model
// parameters") to ω̃(μp) measured at several friction coefficients of one aspect ratio:
//   ω̃(μp) = (1 − S) ω̃0 + S ω̃∞,  S(μ) = [1 + (μ/μt)^(−k)]^(−1),  S(0) = 0
// (the switch of solver/model/TwoStateSwitch.hpp).
//
// Internally fitted parameters are (ω̃0, ω̃∞, log μt, log k), so that μt and k stay
// positive; the result reports (omega_0, omega_inf, mu_t, k) with delta-method errors.
// Analytic Jacobian. μp = 0 is allowed (S = 0 there).
//
// Errors (granlc::InputError): lengths differ, fewer than five distinct μp values, fewer
// than two positive μp values, μp < 0, non-finite μp, ω̃ or σ, σ ≤ 0, non-positive or
// non-finite initial μt or k.
#include <optional>
#include <vector>

#include "stats/FitResult.hpp"

namespace granlc::calibration {
using stats::FitResult;

class TwoStateFit {
 public:
  struct Guess {
    double omega0, omegaInf, muT, k;
  };

  // The model ω̃(μ) and its switch S(μ) (stable for μ → 0 and μ → ∞).
  static double model(double mu, double omega0, double omegaInf, double muT, double k);
  static double weight(double mu, double muT, double k);

  // Fit ω̃(μp) with optional standard errors σ (empty: none; errors then from the
  // residuals). Without a guess one is made from the data: ω̃0, ω̃∞ from the smallest and
  // largest μp, μt where the data cross the midpoint, k = 1.75.
  static FitResult fit(const std::vector<double>& mu, const std::vector<double>& omega,
                       const std::vector<double>& sigma = {}, std::optional<Guess> guess = std::nullopt);

  // Initial guess used when none is given.
  static Guess initialGuess(const std::vector<double>& mu, const std::vector<double>& omega);

  static constexpr int kMinimumFrictionValues = 5;
};

}  // namespace granlc::calibration
