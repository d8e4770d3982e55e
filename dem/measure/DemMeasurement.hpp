#pragma once
// The steady-state measurement of a DEM run (docs/model.md §3 "Measurements"): from the
// snapshots (dem/measure/SnapshotSeries.hpp) and the scalar time series, over the statistics
// window (dem/measure/SteadyWindow.hpp), everything `granlc dem` and `granlc analyze` report.
//
//   DemMeasurement m = measure(snapshots, timeSeriesColumns, options);
//   writeMeasurement(out, m);              // /observables, /distribution, /profile,
//                                          // /autocorrelation, /transients (docs/dem.md)
//   addToSummary(ctx.summary, m);          // the scalars (and warnings) for --json
//
// Where each number comes from:
//   S2, S4, eta_deg, r, f̃, f̄          dem/measure/OrientationStatistics.hpp (pooled over the window)
//   omega_tilde, omega_tilde_axis, ω̃(ϑ)  dem/measure/RotationStatistics.hpp
//   C(Δγ), dr, dr_exp, A_inf, gamma_r  dem/measure/OrientationalAutocorrelation.hpp: dr from the
//                                      initial decay rate (docs/rotational-diffusion.md), dr_exp,
//                                      A_inf, gamma_r from the exponential fit (errors: jackknife
//                                      over blocks of time origins, i.e. the window split)
//   phi, mu_eff, Pyy, coordination     means of the time-series columns of the same names over
//                                      the window (shear-stage samples, "stage" == 2 if present)
//   inertial_number                    I = γ̇ d √(ρ/⟨P_yy⟩) from the window mean of P_yy (ρ = 1;
//                                      docs/model.md §1), error δI = I δ⟨P_yy⟩/(2⟨P_yy⟩), with γ̇ =
//                                      options shearRate, or the slope of strain against "time"
//                                      over the window, and d = options.diameter (1: volume-
//                                      equivalent); the column "inertial_number" only when P_yy
//                                      or γ̇ is unavailable
//   window                             the requested range (or detected plateau) clipped to the
//                                      strains of the snapshots it contains: time-series averages
//                                      and snapshot statistics cover the same strain range
//   every X_err                        block-averaged standard error (stats/BlockAverage) of the
//                                      per-frame / per-sample series over the window
// A quantity whose input is missing (a time-series column absent, a window too short for
// the autocorrelation fit) is NaN, and a warning says so; the datasets are always written.
//
// Extra datasets beyond docs/dem.md: /observables/{Q, eigenvalues, director} (as `granlc
// solve`), /distribution/theta_edges_deg and /profile/theta_edges_deg (bin edges, read by
// `granlc jsd`), /autocorrelation/{C_err, lag_frames}; the window and the fit quality are
// attributes of /observables and /autocorrelation.
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dem/measure/OrientationStatistics.hpp"
#include "dem/measure/OrientationalAutocorrelation.hpp"
#include "dem/measure/RotationStatistics.hpp"
#include "dem/measure/SnapshotSeries.hpp"
#include "dem/measure/SteadyWindow.hpp"

namespace granlc {
class ParameterSet;
}
namespace granlc::io {
class H5Output;
}

namespace granlc::dem {

struct MeasurementOptions {
  SteadyWindowOptions window;      // default: Range from strain 0 to the end
  int thetaBins = 90;              // f̃(θ) bins on [0°, 90°]
  int profileBins = 15;            // ω̃(ϑ) bins on [−90°, 90°)
  AutocorrelationOptions autocorrelation;
  double shearRate = std::numeric_limits<double>::quiet_NaN();  // γ̇ (NaN: from strain/time)
  double diameter = 1.0;           // d of the inertial number (docs/model.md §1 convention)
};

// The measurement options as configuration keys (core/ParameterSet.hpp), for `granlc
// analyze` and `granlc dem`:
//   window (range|detect), window-start, window-end (strain; range mode; window-end 0 = to
//   the end), window-tolerance, theta-bins, profile-bins, acf-max-lag-fraction,
//   acf-max-lags, acf-max-origins, acf-jackknife-blocks.
// describe(ps, false) leaves out window-start/window-end (a command that sets the range
// itself, e.g. `granlc dem` from strain-stats, then sets options().window.start).
struct MeasurementConfig {
  std::string window = "range";
  double window_start = 0.0;
  double window_end = 0.0;
  double window_tolerance = 3.0;
  int theta_bins = 90;
  int profile_bins = 15;
  double acf_max_lag_fraction = 0.25;
  int acf_max_lags = 64;
  int acf_max_origins = 256;
  int acf_jackknife_blocks = 8;

  void describe(ParameterSet& ps, bool withRange = true);
  // ParameterError when window-end is set but not above window-start.
  void validate() const;
  MeasurementOptions options() const;
};

struct ScalarEstimate {
  double value = std::numeric_limits<double>::quiet_NaN();
  double error = std::numeric_limits<double>::quiet_NaN();
};

struct DemMeasurement {
  SteadyWindowResult window;
  std::size_t firstFrame = 0, lastFrame = 0, grains = 0;  // snapshot frames [first, last)
  OrientationStatisticsResult orientation;
  RotationStatisticsResult rotation;
  AutocorrelationResult autocorrelation;
  ScalarEstimate phi, mu_eff, Pyy, inertial_number, coordination;
  std::size_t timeSeriesSamples = 0;  // samples of the time series inside the window
  // /transients: the time series' S2, eta_deg, r (shear stage; NaN where a column is absent).
  std::vector<double> transientStrain, transientS2, transientEta, transientR;
  std::vector<std::string> warnings;

  std::size_t frames() const { return lastFrame - firstFrame; }
};

// InputError for unusable input (no snapshots, no frame in the window, inconsistent
// columns) and ParameterError for options out of range.
DemMeasurement measure(const SnapshotSeries& snapshots, const TimeSeriesColumns& series,
                       const MeasurementOptions& options);

void writeMeasurement(io::H5Output& out, const DemMeasurement& m);

// Adds the /observables scalars (non-finite → null), the window and the fit quality to
// `summary`, and appends the measurement's warnings to summary["warnings"].
void addToSummary(nlohmann::json& summary, const DemMeasurement& m);

}  // namespace granlc::dem
