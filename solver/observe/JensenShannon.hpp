#pragma once
// Jensen–Shannon divergence between two polar-angle pdfs (paper SI "Quantifying the
// deviation"; docs/model.md §1):
//   JSD(p‖q) = ½ [D_KL(p‖m) + D_KL(q‖m)],  m = (p + q)/2,  D_KL(p‖q) = Σ p log₂(p/q),
// on bin masses p_i, q_i (each normalised to Σ = 1 first). Base-2 logarithms make
// 0 ≤ JSD ≤ 1; √JSD (a metric) is what granlc reports. Zero bins are handled exactly
// (0 log 0 = 0): disjoint supports give √JSD = 1, identical inputs 0.
//
// Errors (granlc::InputError): different lengths, empty input, negative or non-finite
// values, all-zero input.
#include <string>
#include <vector>

#include "solver/observe/PolarHistogram.hpp"

namespace granlc::solver {

// JSD in bits of two mass vectors on the same bins (normalised here).
double jensenShannonDivergence(const std::vector<double>& p, const std::vector<double>& q);
// √JSD of the same.
double sqrtJensenShannon(const std::vector<double>& p, const std::vector<double>& q);

struct JsdComparison {
  double jsd = 0.0;       // bits, in [0, 1]
  double sqrt_jsd = 0.0;  // in [0, 1]
  bool rebinned = false;  // the inputs were put on a common grid first
  PolarDistribution a;    // the two inputs on the grid compared, normalised
  PolarDistribution b;
};

// Two polar distributions. Same edges (to 1e-9 rad): compared bin by bin (masses
// f̃_i Δθ_i). Different grids: both are re-binned (rebinPolar, cumulative interpolation)
// onto `commonBins` uniform bins on [0, π/2]; commonBins = 0 means the smaller of the
// two bin counts. The names appear in error messages.
JsdComparison compareDistributions(const PolarDistribution& a, const PolarDistribution& b,
                                   int commonBins = 0, const std::string& nameA = "first input",
                                   const std::string& nameB = "second input");

}  // namespace granlc::solver
