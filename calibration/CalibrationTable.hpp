#pragma once
// CalibrationTable: the calibration file written by `granlc calibrate` and read by
// `granlc solve --calibration FILE` (docs/calibration.md). Contents:
//
//   * per aspect ratio α (sorted, distinct): the two-state fit of ω̃(μp) (omega_0,
//     omega_inf, mu_t, k; docs/calibration.md, step 2) and, through that switch, the μp → 0 ("low")
//     and μp → ∞ ("high") values of every closure coefficient c0, c2, s2, cd, nu;
//   * the tube-model fits of D̃_r across aspect ratios at low and at high friction
//     (C_D, ν; docs/calibration.md, step 3) — the per-α cd/nu low/high values are these;
//   * the φ(α, μp) table (one entry per run);
//   * the runs it came from: path, their /config (TOML text) and per-run results
//     (drive coefficients, measured observables and diagnostics).
// Every fitted quantity is stored as value, standard error and 95 % interval [lo, hi].
//
// Interpolation (closuresAt):
//   * in α: linear in α between the two neighbouring tabulated aspect ratios, for every
//     per-α quantity (the low/high coefficients, μt, k); exact at a tabulated α; refused
//     outside [α_min, α_max] with a ParameterError naming alpha and the table's range;
//   * in μp: the two-state switch S = [1 + (μp/μt)^−k]^−1 with the interpolated μt, k,
//     q = (1 − S) q_low + S q_high (solver/model/TwoStateSwitch.hpp);
//   * φ: per tabulated α, piecewise linear in S(μp) between the runs' (S, φ) points
//     (clamped at the smallest/largest S), then linear in α.
//
// HDF5 layout (group /calibration; every array has one entry per tabulated α):
//   attributes shape, format ("granlc-calibration-1"), interpolation (text)
//   alpha
//   two_state/{omega_0,omega_inf,mu_t,k}{,_err,_lo,_hi}
//   closures/{c0,c2,s2,cd,nu}_{low,high}{,_err,_lo,_hi}
//   closures/drive_covariance  [n_α × 6 × 6] (AspectRatioCalibration::driveCovariance;
//       optional on reading)
//   tube/{low,high}/{cd,nu}{,_err,_lo,_hi}, tube/{low,high}/points
//   phi_table/{alpha,mu,phi,phi_err}
//   runs/<NNN>/path, config_toml (strings), and scalars alpha, mu, phi, S2, eta_deg, r,
//       omega_tilde, dr, c0, c2, s2 (+ _err each), S2eq, Pi (NaN where undefined, with
//       attribute Pi_defined), Pe, relative_deviation, sqrt_jsd_equilibrium
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "solver/steady/SteadyStatus.hpp"

namespace granlc::io {
class H5Output;
}
namespace granlc::solver {
struct SolveConfig;
}

namespace granlc::calibration {

struct Estimate {
  double value = 0.0, error = 0.0, lo = 0.0, hi = 0.0;  // lo, hi: 95 % interval
};

struct AspectRatioCalibration {
  double alpha = 1.0;
  Estimate omega0, omegaInf, muT, k;     // two-state fit of ω̃(μp)
  std::map<std::string, Estimate> low;   // c0, c2, s2, cd, nu at μp → 0
  std::map<std::string, Estimate> high;  // ... at μp → ∞
  // Joint covariance of the drive switch fit (calibration/DriveSwitchFit.hpp), 6 × 6
  // row-major in the order c0_low, c2_low, s2_low, c0_high, c2_high, s2_high (the
  // combinations the low-friction runs fix sharply are only visible here, not in the
  // standard errors); empty when not known (tables written before it was stored).
  std::vector<double> driveCovariance;
};

struct TubeCalibration {
  Estimate cd, nu;
  int points = 0;
};

struct RunRecord {
  std::string path;
  std::string config_toml;
  std::optional<solver::SteadyStatus> model_status;  // of the calibrated model's solve (compare-model; none if not solved)
  std::map<std::string, double> values;  // alpha, mu, phi, S2, ..., NaN where undefined
};

struct PhiEntry {
  double alpha = 1.0, mu = 0.0, phi = 0.0, phi_err = 0.0;
};

struct Closures {
  double c0 = 0.0, c2 = 0.0, s2 = 0.0, cd = 1.0, nu = 2.0;
  double mu_t = 0.1, k = 1.75;
  double c0_low = 0, c0_high = 0, c2_low = 0, c2_high = 0, s2_low = 0, s2_high = 0;
  double cd_low = 1, cd_high = 1, nu_low = 2, nu_high = 2;
  double phi = 0.0;
};

class CalibrationTable {
 public:
  static constexpr const char* kFormat = "granlc-calibration-1";
  static const std::vector<std::string>& coefficientNames();  // c0, c2, s2, cd, nu

  std::string shape;                            // grain shape of every run
  std::vector<AspectRatioCalibration> entries;  // sorted by α
  TubeCalibration tubeLow, tubeHigh;
  std::vector<PhiEntry> phiTable;
  std::vector<RunRecord> runs;

  void write(io::H5Output& out) const;
  // InputError naming the file when it is not a calibration file.
  static CalibrationTable read(const std::string& path);

  // The solver's shape name for the table's runs (spheres are α = 1 spheroids).
  std::string solverShape() const { return shape == "rod" ? "rod" : "spheroid"; }

  double alphaMin() const;
  double alphaMax() const;
  // Closures at (α, μp) as documented above.
  Closures closuresAt(double alpha, double mu) const;
  double phiAt(double alpha, double mu) const;
  // The grains' rotation ω̃ = −2⟨ω_z⟩/γ̇ at (α, μp) from the two-state fit: ω̃0 and ω̃∞
  // linear in α, then (1 − S) ω̃0 + S ω̃∞ with the interpolated switch (the paper's ω̃ of Π;
  // the continuum's own axis rotation is another quantity, docs/model.md §1).
  double grainRotationAt(double alpha, double mu) const;
  // The DEM director angle η [deg] at (α, μp): the runs' eta_deg interpolated as φ is
  // (NaN when no run records one) — the start of a calibrated solve.
  double directorAt(double alpha, double mu) const;
  // Sets the SolveConfig closure fields (friction switch on, empirical drive, tube model)
  // for cfg.alpha and cfg.mu; φ from the table unless phiGiven; the initial director angle
  // (initial = nematic) from directorAt unless angleGiven.
  void apply(solver::SolveConfig& cfg, bool phiGiven, bool angleGiven = false) const;
};

}  // namespace granlc::calibration
