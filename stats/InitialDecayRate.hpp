#pragma once
// Initial decay rate of a correlation function C(x) that starts at 1 and decays, measured on
// a window of short lags chosen by a fixed rule (definition, window rule and derivation:
// docs/rotational-diffusion.md; there the rotational diffusivity D̃_r = r/4 of the
// orientational autocorrelation).
//
// Local model on the window's lags x_lo .. x_hi:
//     C(x) ≈ c0 − s E(κ, x),   E(κ, x) = (1 − e^{−κx})/κ   (E → x as κ → 0),
// fitted by unweighted least squares: (c0, s) linear for a given κ, κ by a grid over
// q = κ x_hi in [qMin, qMax] refined by golden section and then by bisection on the root of
// dRSS/dκ (RSS(κ) is one-dimensional and smooth; no starting point, no flat direction; the
// result moves by ~1e-13 relative under round-off changes of the data). Equivalently C ≈ A + (1 − A) e^{−κ(x − δ)}
// with A = c0 − s/κ and the delay δ at which the model reaches 1.
// The rate:  r = −dC/dx of the model at x = max(δ, 0)  =  s − max(c0 − 1, 0) κ
// (c0 > 1: the decay starts late, after a ballistic regime; c0 ≤ 1: r = s, the model's
// slope at 0+, and 1 − c0 is decay faster than the first lag). For
// C = A∞ + (1 − A∞) e^{−x/γ_r} the model is exact (c0 = 1, κ = 1/γ_r, r = (1 − A∞)/γ_r) on
// any window.
//
// Window rule (`estimate`):
//   start  ℓ_lo = the first lag at which the increment δ_ℓ = C(x_{ℓ−1}) − C(x_ℓ) (C(x_0) = 1)
//          stops growing (δ_{ℓ+1} < δ_ℓ), among the first startPoints + minPoints lags: lags before it are in the ballistic regime, where
//          1 − C grows faster than linearly and the model does not apply;
//   end    x_hi = x_lo + windowFactor / κ (the model's rate falls by e^{−windowFactor} over
//          the window), iterated from the first startPoints lags after ℓ_lo until
//          the window repeats (in a cycle: its shortest window); at least minPoints lags,
//          at most the available ones. κ ≤ 0 (no decay curvature seen): every available lag.
// The window depends on the data only through lags up to its own end (or the lags the start
// rule looks at), never on how many lags are available beyond them.
//
// Error (rate_err): the larger of
//   * a delete-one-block jackknife over `jackknifeBlocks` contiguous blocks of time origins,
//     each replicate re-running the whole rule (start, window, fit) without its block, so
//     that the scatter of the window choice is included, and
//   * the blocking error (stats/BlockAverage) of the rate's linear influence per origin,
//     ∇r·(JᵀJ)⁻¹Jᵀ (c_o − c̄), which follows the correlation of neighbouring origins.
// Both are reported (rate_err_jackknife, rate_err_blocking). The window data of every
// (first, last) asked for are computed once per estimate (cached).
//
// Errors (granlc::InputError): lengths that do not match, non-finite values, lags not
// positive and increasing.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace granlc::stats {

class InitialDecayRate {
 public:
  struct LocalFit {
    double c0 = 0.0, s = 0.0, kappa = 0.0, rss = 0.0;
    bool kappaAtBound = false;  // the best κ is at an end of the search range
  };

  struct Options {
    double windowFactor = 0.2;     // x_hi = x_lo + windowFactor / κ
    std::size_t startPoints = 8;   // lags of the first window
    std::size_t minPoints = 6;     // fewest lags of a window (3 parameters)
    int maxIterations = 40;
    std::size_t jackknifeBlocks = 8;
    double qMin = -4.0, qMax = 30.0;  // search range of κ x_hi
  };

  // The points of a window: its lags x (ascending, > 0) and the per-origin values of C,
  // row-major (lag, origin), `origins` per lag (the same origins for every lag of it).
  struct WindowData {
    std::vector<double> x;
    std::vector<double> perOrigin;
    std::size_t origins = 0;
  };
  // The window data for the available lags with index first .. last (inclusive, 0-based
  // into the available lags).
  using DataFn = std::function<WindowData(std::size_t first, std::size_t last)>;

  struct Result {
    bool measured = false;
    std::string message;          // why not measured, or a note
    double rate = 0.0;            // r (above)
    double rate_err = 0.0;        // max(rate_err_blocking, rate_err_jackknife)
    double rate_err_blocking = 0.0, rate_err_jackknife = 0.0;
    bool blockingConverged = false;
    std::size_t blockSize = 0;    // origins per block of the blocking error
    double slope = 0.0;           // s
    double delay = 0.0;           // δ (0 when c0 ≤ 1)
    double c0 = 0.0, kappa = 0.0;
    double rms_residual = 0.0;    // of the mean curve about the local model
    std::size_t first = 0, last = 0;  // window: indices into the available lags
    double x_lo = 0.0, x_hi = 0.0;    // window: first and last lag
    std::size_t points = 0, origins = 0;
    std::size_t jackknifeReplicates = 0;
    int iterations = 0;
    bool truncated = false;       // the rule asked for more lags than available
    std::vector<double> x, c;     // the window's mean curve
  };

  static double basis(double kappa, double x);
  static double rateOf(const LocalFit& f);
  static double delayOf(const LocalFit& f);
  static double model(double x, double c0, double s, double kappa) { return c0 - s * basis(kappa, x); }

  // The local model fitted to all given points (at least 3).
  static LocalFit fitLocal(const std::vector<double>& x, const std::vector<double>& c, const Options& options);
  static LocalFit fitLocal(const std::vector<double>& x, const std::vector<double>& c) {
    return fitLocal(x, c, Options{});
  }

  // The window rule and the estimate. `available` are the lags that may be used (ascending).
  static Result estimate(const std::vector<double>& available, const DataFn& data, const Options& options);
  // Convenience: one per-origin matrix (lag, origin) valid for every available lag.
  static Result estimate(const std::vector<double>& x, const std::vector<double>& perOrigin, std::size_t origins,
                         const Options& options);

  // The window rule and the fit without errors (d, f: the final window's data and fit).
  static Result selectAndFit(const std::vector<double>& available, const DataFn& data, const Options& options,
                             WindowData& d, LocalFit& f);

  // Mean over origins of each lag.
  static std::vector<double> meanCurve(const WindowData& d);
};

}  // namespace granlc::stats
