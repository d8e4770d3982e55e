// A synthetic DEM run file for the calibration tests: the layout of docs/dem.md, filled by
// the continuum model at known drive coefficients (kernel none, constant D_r), with stated
// standard errors. `fakeSeries` writes one file per friction value, with coefficients and
// D_r interpolated between two limits by a two-state switch (mu* 0.1, sharpness 1.75).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "io/H5Output.hpp"
#include "solver/SmoluchowskiSolver.hpp"
#include "solver/model/TwoStateSwitch.hpp"

namespace granlc::testsupport {

struct FakeRun {
  std::string shape = "sphere";
  double alpha = 1.0, mu = 0.0;
  granlc::solver::DriveCoefficients c{-0.3, 0.4, 0.05};
  double dr = 0.05;
  std::string command = "dem";
  // "" : no /autocorrelation; "exponential-fit": /autocorrelation as written before the
  // initial-rate D_r (no initial_rate group); "initial-rate": with /autocorrelation/initial_rate.
  std::string drEstimator;
};

inline void writeFakeRun(const std::filesystem::path& path, const FakeRun& f) {
  granlc::solver::SolveConfig cfg;
  cfg.kernel = "none";
  cfg.alpha = f.alpha;
  cfg.phi = 0.6;
  cfg.diffusivity = "constant";
  cfg.dr = f.dr;
  cfg.drive = "empirical";
  cfg.c0 = f.c.c0;
  cfg.c2 = f.c.c2;
  cfg.s2 = f.c.s2;
  cfg.L = 24;
  cfg.tail_tol = 1e-3;
  cfg.profile_bins = 15;
  const auto r = granlc::solver::SmoluchowskiSolver(cfg).solve();
  const auto& o = r.observables;
  granlc::io::H5Output out(path.string());
  out.attribute("/config", "command", f.command);
  out.attribute("/config", "shape", f.shape);
  out.attribute("/config", "mu", f.mu);
  if (f.shape != "sphere") out.attribute("/config", "alpha", f.alpha);
  out.attribute("/config", "config_toml", "mu = " + std::to_string(f.mu) + "\n");
  out.write("/observables/S2", o.order.S2);
  out.write("/observables/S2_err", 0.005);
  out.write("/observables/S4", o.S4);
  out.write("/observables/eta_deg", o.order.eta_deg);
  out.write("/observables/r", o.order.r);
  out.write("/observables/phi", 0.6 - 0.01 * f.mu / (1 + f.mu));
  out.write("/observables/phi_err", 0.001);
  out.write("/observables/omega_tilde", o.omega_tilde);
  out.write("/observables/omega_tilde_err", 0.005);
  out.write("/observables/dr", f.dr);
  out.write("/observables/dr_err", 0.001);
  out.write("/profile/theta_deg", o.profile_deg);
  out.write("/profile/omega_tilde", o.profile_omega);
  out.write("/profile/omega_tilde_err", std::vector<double>(o.profile_omega.size(), 0.01));
  out.write("/distribution/theta_deg", o.theta_deg);
  out.write("/distribution/f_tilde", o.f_tilde);
  if (!f.drEstimator.empty()) {
    out.write("/autocorrelation/dgamma", std::vector<double>{0.0, 1.0, 2.0});
    out.write("/autocorrelation/C", std::vector<double>{1.0, 0.9, 0.8});
  }
  if (f.drEstimator == "initial-rate") {
    out.write("/autocorrelation/initial_rate/dgamma", std::vector<double>{1.0, 2.0});
    out.attribute("/autocorrelation/initial_rate", "estimator", std::string("initial-rate"));
  }
  out.commit();
}

inline std::vector<std::string> fakeSeries(const std::filesystem::path& dir, const std::vector<double>& mus,
                                           const std::string& prefix = "run", const std::string& shape = "sphere") {
  const granlc::solver::TwoStateSwitch sw{0.1, 1.75};
  std::vector<std::string> names;
  for (std::size_t i = 0; i < mus.size(); ++i) {
    FakeRun f;
    f.shape = shape;
    f.mu = mus[i];
    f.c = {sw.interpolate(-0.30, -0.20, mus[i]), sw.interpolate(0.40, 0.30, mus[i]), 0.05};
    f.dr = sw.interpolate(0.05, 0.03, mus[i]);
    names.push_back(prefix + std::to_string(i) + ".h5");
    writeFakeRun(dir / names.back(), f);
  }
  return names;
}

}  // namespace granlc::testsupport
