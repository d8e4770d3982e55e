#pragma once
// Orientational autocorrelation of the grains over a window of snapshot frames, the
// rotational diffusivity from its initial decay rate, and the exponential fit kept for
// comparison (docs/model.md §3 "Measurements", docs/rotational-diffusion.md):
//   C(Δγ) = ⟨(u_i(γ0 + Δγ)·u_i(γ0))²⟩ over grains i and time origins γ0,
//   dr      D̃_r = s/4, s = −dC/dΔγ at short lags from the local model and window rule of
//           stats/InitialDecayRate.hpp (each window with its own time origins: every frame
//           from which the window's longest lag stays in the window, strided to maxOrigins);
//           error: delete-one-block jackknife over jackknifeBlocks blocks of those origins;
//   dr_exp  the fit A∞ + (1 − A∞) e^{−Δγ/γ_r}, D̃_r = (1 − A∞)/(4 γ_r) (the paper's; valid
//           only where C is a single exponential; not converged at high friction).
// (Free rotational diffusion: C = 1/3 + (2/3) e^{−6 D̃ Δγ}.) Grains are in id order in every
// frame (dem/measure/SnapshotSeries.hpp), so grain i of one frame is grain i of another.
//
// Sampling scheme (cost, documented): lags are frame-index differences ℓ = 1..L with
// L = floor(maxLagFraction·(frames − 1)); if L > maxLags, maxLags lags uniformly spaced in
// [1, L] are used. Every lag uses the SAME time origins: frames 0 .. frames − 1 − L,
// strided so that at most maxOrigins are used. Cost = lags × origins × grains dot products
// (64 × 256 × 2000 ≈ 3·10⁷ by default, a few tens of ms), independent of the window length.
// Δγ of a lag is the mean strain difference over its origins (uniform snapshots: ℓ·Δγ_frame).
// C at lag 0 (= 1) is written as the first point but not fitted.
//
// Errors:
//   C_err(ℓ)  block-averaged standard error of the per-origin values over the origins
//             (stats/BlockAverage); used as the fit's σ_i (all points are fitted, lag 0 excepted).
//   The points of C(ℓ) are strongly correlated (the same origins), so the fit's own errors
//   are optimistic; the errors reported for A∞, γ_r and D̃_r (A_inf_err, gamma_r_err, dr_err)
//   are therefore from a delete-one-block jackknife over `jackknifeBlocks` contiguous blocks
//   of the time origins (each replicate refitted), which blocks the autocorrelation by
//   splitting the window. The fit's own errors are kept as *_fit_err.
//   Fit quality: converged flag, χ²/dof with the C_err σ's (≈ 1 for a good model with
//   independent points; larger values with correlated points are expected, values ≫ 1 flag
//   a bad model), and the rms residual.
// If the window is too short for a fit (fewer than 4 lags) or the fit fails, the fitted
// values are NaN, fitted = false and `message` says why (the measurement continues); the
// initial rate is independent of the fit (initialRate.measured, initialRate.message).
#include <cstddef>
#include <string>
#include <vector>

#include "dem/measure/SnapshotSeries.hpp"

namespace granlc::dem {

struct AutocorrelationOptions {
  double maxLagFraction = 0.25;   // largest lag as a fraction of the window, in (0, 1)
  std::size_t maxLags = 64;       // ≥ 4
  std::size_t maxOrigins = 256;   // ≥ 1
  std::size_t jackknifeBlocks = 8;  // ≥ 2 (0 or 1: no jackknife, fit errors are reported)
  double initialRateWindowFactor = 0.2;  // window end = factor / κ (docs/rotational-diffusion.md)
};

// The initial-rate estimate of D̃_r and its window (docs/rotational-diffusion.md).
struct InitialRateResult {
  bool measured = false;
  std::string message;
  double rate = 0.0, rate_err = 0.0;   // r = 4 D̃_r and its jackknife error
  double slope = 0.0, delay = 0.0;      // s and δ of the local model
  double intercept = 0.0, kappa = 0.0;  // c0 and κ of the local model
  double rms_residual = 0.0;
  double window_start = 0.0, window_end = 0.0;  // strain lags of the window
  std::size_t lag_first = 0, lag_last = 0;      // the same in frames
  std::size_t points = 0, origins = 0, jackknifeReplicates = 0;
  int iterations = 0;
  double windowFactor = 0.2;
  bool truncated = false;  // the window rule wanted lags beyond the largest lag
  std::vector<double> dgamma, C, C_local;  // the window's mean curve and the local model
};

struct AutocorrelationResult {
  std::vector<double> dgamma, C, C_err, C_fit;  // lag 0 first
  std::vector<std::size_t> lagFrames;           // ℓ of each point (0 first)
  std::size_t origins = 0;
  bool fitted = false;
  std::string message;
  double dr = 0.0, dr_err = 0.0;  // D̃_r from the initial rate (initialRate)
  InitialRateResult initialRate;
  // The exponential fit (fitted/converged/message/reduced_chi2/rms_residual are its).
  double A_inf = 0.0, gamma_r = 0.0, dr_exp = 0.0;
  double A_inf_err = 0.0, gamma_r_err = 0.0, dr_exp_err = 0.0;  // jackknife (see above)
  double A_inf_fit_err = 0.0, gamma_r_fit_err = 0.0, dr_exp_fit_err = 0.0;
  double reduced_chi2 = 0.0, rms_residual = 0.0;
  bool converged = false;
  std::size_t jackknifeReplicates = 0;  // successful jackknife fits
};

class OrientationalAutocorrelation {
 public:
  static AutocorrelationResult compute(const SnapshotSeries& s, std::size_t first, std::size_t last,
                                       const AutocorrelationOptions& options);
  static AutocorrelationResult compute(const SnapshotSeries& s, const AutocorrelationOptions& options) {
    return compute(s, 0, s.frames(), options);
  }
  // Throws ParameterError naming the option for values outside the ranges above.
  static void validate(const AutocorrelationOptions& options);
};

}  // namespace granlc::dem
