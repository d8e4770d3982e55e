#pragma once
// RunTheory: what the figures need to know about one granlc result file beyond its datasets —
// its configuration (/config attributes command, shape, alpha, mu, phi) and the theory at its
// parameters, computed with the solver's own code:
//   * the Maier–Saupe / Parsons–Lee equilibrium (solver/equilibrium/EquilibriumSolver, global minimum)
//     at the run's shape, α and φ (the measured /observables/phi of a DEM run, else the
//     configured phi): U2, U4, S2eq, S4eq and f̄_eq(θ) on 0°, 0.5°, …, 90° (docs/model.md §2.1);
//   * √JSD between the run's /distribution/f_tilde and f̃_eq on the run's bins
//     (solver/observe/JensenShannon; docs/model.md §1), when the run has a distribution.
// A theory that cannot be computed (no alpha in /config, an unknown shape) is reported in
// "theory.error" and only becomes an error for a figure that needs it.
// Also the Jeffery reference curve S2(α), r(α) (solver/reference/JefferyReference, long-strain
// average of the ensemble started isotropic; paper Fig. 1b grey line) for α in [1, alphaMax].
#include <map>
#include <string>
#include <tuple>

#include <nlohmann/json.hpp>

#include "solver/equilibrium/MaierSaupeDistribution.hpp"

namespace granlc::cli::plot {

class RunTheory {
 public:
  // The job entry of one file: {path, command, shape, alpha, mu, phi, theory{...}}.
  // InputError if the file cannot be opened as HDF5 or has no /config.
  nlohmann::json describe(const std::string& path);
  // {alpha: [...], S2: [...], r: [...]}, `points` values from 1 to alphaMax.
  static nlohmann::json jefferyCurve(double alphaMax, int points = 25);

 private:
  nlohmann::json equilibrium(const std::string& shape, double alpha, double phi);
  using Key = std::tuple<std::string, double, double>;  // shape, alpha, phi
  std::map<Key, nlohmann::json> cache_;
  std::map<Key, solver::MaierSaupeDistribution> distributions_;
};

}  // namespace granlc::cli::plot
