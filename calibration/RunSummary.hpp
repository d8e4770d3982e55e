#pragma once
// RunSummary: the steady-state measurement of one DEM run, read from a `granlc dem` run
// file (docs/dem.md "Output layout") or a `granlc analyze` output (which records the run's
// configuration in /source), as the calibration needs it.
//
// Read: /config attributes command (must be "dem", or "analyze" or "import" with a /source
// group holding the run's description), shape, alpha (1 when absent: spheres), mu (refused
// when < 0: an imported run without --mu), diameter-convention, config_toml; /observables/{S2, S4, eta_deg,
// r, phi, omega_tilde, dr} with their _err; /profile/{theta_deg, omega_tilde,
// omega_tilde_err}; /distribution/{theta_deg, f_tilde} (theta_edges_deg when present).
//
// Errors: granlc::InputError naming the file: not HDF5, not a DEM run, a missing dataset
// or attribute, omega_tilde not measured.
#include <string>
#include <vector>

#include "solver/observe/PolarHistogram.hpp"

namespace granlc::calibration {

struct RunSummary {
  std::string path;
  std::string config_toml;
  std::string shape;       // DEM shape: sphere | spheroid | rod
  std::string diameter_convention = "volume";  // of the run's inertial number: volume | authors
  // How its dr was measured: /autocorrelation/initial_rate's "estimator" ("initial-rate",
  // docs/rotational-diffusion.md); "exponential-fit" for a run file with /autocorrelation
  // written before that estimator (its dr is the fit's); empty for files without either.
  std::string dr_estimator;
  double alpha = 1.0, mu = 0.0;
  double S2 = 0, S2_err = 0, S4 = 0, eta_deg = 0, eta_err = 0, r = 0;
  double phi = 0, phi_err = 0, omega_tilde = 0, omega_tilde_err = 0, dr = 0, dr_err = 0;
  std::vector<double> profile_theta_deg, profile_omega, profile_err;
  solver::PolarDistribution f_tilde;

  static RunSummary read(const std::string& path);
  // The solver's shape for this DEM shape (sphere and spheroid -> spheroid).
  std::string solverShape() const { return shape == "rod" ? "rod" : "spheroid"; }
};

}  // namespace granlc::calibration
