#pragma once
// Standard error of the mean of a correlated series by blocking (Flyvbjerg & Petersen,
// J. Chem. Phys. 91, 461 (1989)), with the automatic choice of the blocking level of
// Jonsson, Phys. Rev. E 98, 043304 (2018).
//
// Blocking: level 0 is the series x_1..x_n; level k+1 averages consecutive pairs of level k
// (an odd last element is dropped), so level k has n_k ≈ n/2^k block means of 2^k values.
// At each level the naive standard error of the mean is
//     e_k = sqrt( Σ_i (x_i − x̄_k)² / (n_k (n_k − 1)) ),
// which grows with k while the blocks are shorter than the correlation time and then
// stays flat (the plateau) up to its own statistical scatter e_k / sqrt(2 (n_k − 1)).
//
// Plateau rule (Jonsson's M test): with s_k² = Σ(x_i − x̄)²/n_k and γ_k the lag-1
// autocovariance of level k (both about the level's mean),
//     M_k = Σ_{j ≥ k} n_j (γ_j / s_j²)²,
// which is χ² with (levels − k) degrees of freedom if the block means of level k and above
// are uncorrelated. The chosen level is the smallest k with M_k below the (1 − α) quantile
// of that χ² (α = `significance`, default 0.01); the error is e_k of that level. Levels with
// fewer than `minBlocks` blocks (default 4) are not used. If no level passes, the error of
// the last usable level is returned with converged = false (the series is too short for
// its correlation time: the error is then a lower bound). A series much shorter than its
// correlation time can also pass the test (a slow drift looks like noise on few blocks):
// blocking cannot detect correlations longer than the series, so the error is again only
// a lower bound. Callers should keep the window ≫ the correlation time.
//
// Accuracy (tests/stats/test_block_average.cpp): white noise gives σ/√n (level 0 in ≈ 99 % of
// cases); an AR(1) series of 2^17 values gives the exact error to −3 % (ρ = 0.5), −4 %
// (ρ = 0.9), −7 % (ρ = 0.98) on average, each replicate within 15 %.
//
// Special cases: a constant series has error 0 (level 0, converged); a single value has
// error NaN (converged = false). Empty or non-finite input throws granlc::InputError.
#include <cstddef>
#include <vector>

namespace granlc::stats {

class BlockAverage {
 public:
  struct Options {
    double significance = 0.01;   // α of the M test, in (0, 1)
    std::size_t minBlocks = 4;    // smallest number of blocks a usable level may have (≥ 2)
  };

  struct Result {
    double mean = 0.0;
    double error = 0.0;              // standard error of the mean at the chosen level
    std::size_t level = 0;           // chosen blocking level k
    std::size_t blockSize = 1;       // 2^k
    std::size_t blocks = 0;          // n_k
    bool converged = false;          // the M test passed at some level
    std::vector<double> levelError;  // e_k of every usable level
    std::vector<double> levelErrorError;  // e_k / sqrt(2 (n_k − 1))
  };

  static Result compute(const std::vector<double>& x, const Options& options);
  static Result compute(const std::vector<double>& x) { return compute(x, Options{}); }

  // Convenience: only the standard error.
  static double error(const std::vector<double>& x) { return compute(x).error; }
};

}  // namespace granlc::stats
