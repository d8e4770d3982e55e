#include "dem/measure/DemMeasurement.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/Error.hpp"
#include "core/ParameterSet.hpp"
#include "io/H5Output.hpp"
#include "io/JsonSummary.hpp"
#include "stats/BlockAverage.hpp"

namespace granlc::dem {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The /observables scalars in documented order.
std::vector<std::pair<std::string, ScalarEstimate>> observables(const DemMeasurement& m) {
  const auto& o = m.orientation;
  const auto& w = m.rotation;
  const auto& a = m.autocorrelation;
  return {
      {"S2", {o.order.S2, o.S2_err}},
      {"S4", {o.S4, o.S4_err}},
      {"eta_deg", {o.order.eta_deg, o.eta_deg_err}},
      {"r", {o.order.r, o.r_err}},
      {"phi", m.phi},
      {"mu_eff", m.mu_eff},
      {"Pyy", m.Pyy},
      {"inertial_number", m.inertial_number},
      {"coordination", m.coordination},
      {"omega_tilde", {w.omega_tilde, w.omega_tilde_err}},
      {"omega_tilde_axis", {w.omega_tilde_axis, w.omega_tilde_axis_err}},
      {"dr", {a.dr, a.dr_err}},
      {"dr_exp", {a.dr_exp, a.dr_exp_err}},
      {"A_inf", {a.A_inf, a.A_inf_err}},
      {"gamma_r", {a.gamma_r, a.gamma_r_err}},
  };
}

ScalarEstimate blocked(const std::vector<double>& x) {
  ScalarEstimate e;
  if (x.empty()) return e;
  const auto r = stats::BlockAverage::compute(x);
  e.value = r.mean;
  e.error = r.error;
  return e;
}

std::vector<double> column(const TimeSeriesColumns& series, const std::string& name,
                           const std::vector<std::size_t>& idx) {
  std::vector<double> out;
  const auto it = series.find(name);
  if (it == series.end()) return out;
  for (std::size_t i : idx)
    if (std::isfinite(it->second[i])) out.push_back(it->second[i]);
  return out;
}

void validate(const MeasurementOptions& o) {
  if (o.thetaBins < 1 || o.thetaBins > 100000)
    throw ParameterError("theta-bins", "in [1, 100000]", std::to_string(o.thetaBins));
  if (o.profileBins < 1 || o.profileBins > 100000)
    throw ParameterError("profile-bins", "in [1, 100000]", std::to_string(o.profileBins));
  if (!(o.diameter > 0.0) || !std::isfinite(o.diameter))
    throw ParameterError("diameter", "finite and > 0", fmt::format("{}", o.diameter));
  if (!std::isnan(o.shearRate) && !(o.shearRate > 0.0 && std::isfinite(o.shearRate)))
    throw ParameterError("shear rate", "finite and > 0 (or NaN: from the time series)", fmt::format("{}", o.shearRate));
  OrientationalAutocorrelation::validate(o.autocorrelation);
}

}  // namespace

void MeasurementConfig::describe(ParameterSet& ps, bool withRange) {
  ps.add("window", window,
         std::string("statistics window: range (") +
             (withRange ? "window-start .. window-end" : "strain-stats to the end") +
             ") or detect (plateau of S2, eta, phi in the time series, dem/measure/SteadyWindow.hpp)",
         {"range", "detect"});
  if (withRange) {
    ps.add("window-start", window_start, "strain", "window range: first strain", Range::nonnegative());
    ps.add("window-end", window_end, "strain", "window range: last strain (0: to the end)", Range::nonnegative());
  }
  ps.add("window-tolerance", window_tolerance, "1",
         "window detect: first and last thirds agree within this many standard errors", Range::positive());
  ps.add("theta-bins", theta_bins, "1", "bins of the polar distribution on [0, 90] deg", Range::closed(1, 100000));
  ps.add("profile-bins", profile_bins, "1", "bins of the rotation profile on [-90, 90) deg", Range::closed(1, 100000));
  ps.add("acf-max-lag-fraction", acf_max_lag_fraction, "1",
         "orientational autocorrelation: largest lag as a fraction of the window", Range::open(0.0, 1.0));
  ps.add("acf-max-lags", acf_max_lags, "1", "orientational autocorrelation: at most this many lags",
         Range::closed(4, 100000));
  ps.add("acf-max-origins", acf_max_origins, "1", "orientational autocorrelation: at most this many time origins",
         Range::closed(1, 1000000));
  ps.add("acf-jackknife-blocks", acf_jackknife_blocks, "1",
         "orientational autocorrelation: blocks of time origins of the jackknife errors (< 2: fit errors)",
         Range::closed(0, 1000));
}

void MeasurementConfig::validate() const {
  if (window_end > 0.0 && !(window_end > window_start))
    throw ParameterError("window-end", fmt::format("> window-start = {} (or 0: to the end)", window_start),
                         fmt::format("{}", window_end));
}

MeasurementOptions MeasurementConfig::options() const {
  validate();
  MeasurementOptions o;
  o.window.mode = window == "detect" ? SteadyWindowOptions::Mode::Detect : SteadyWindowOptions::Mode::Range;
  o.window.start = window_start;
  o.window.end = window_end > 0.0 ? window_end : std::numeric_limits<double>::infinity();
  o.window.tolerance = window_tolerance;
  o.thetaBins = theta_bins;
  o.profileBins = profile_bins;
  o.autocorrelation.maxLagFraction = acf_max_lag_fraction;
  o.autocorrelation.maxLags = static_cast<std::size_t>(acf_max_lags);
  o.autocorrelation.maxOrigins = static_cast<std::size_t>(acf_max_origins);
  o.autocorrelation.jackknifeBlocks = static_cast<std::size_t>(std::max(0, acf_jackknife_blocks));
  return o;
}

namespace {

// InputError for snapshots or time-series columns that cannot be measured.
void checkMeasurementInput(const SnapshotSeries& s, const TimeSeriesColumns& series) {
  if (s.frames() == 0 || s.grains == 0) throw InputError("DEM measurement: the run has no snapshots");
  if (s.orientation.size() != s.frames() * s.grains * 3 || s.omega.size() != s.orientation.size())
    throw InputError(fmt::format("DEM measurement: snapshot arrays hold {} orientation and {} angular-velocity values "
                                 "for {} frames of {} grains",
                                 s.orientation.size(), s.omega.size(), s.frames(), s.grains));
  if (!series.empty()) {
    const auto it = series.find("strain");
    if (it == series.end()) throw InputError("DEM measurement: the time series has no 'strain' column");
    for (const auto& [name, col] : series)
      if (col.size() != it->second.size())
        throw InputError(fmt::format("DEM measurement: time-series column '{}' has {} samples, 'strain' has {}",
                                     name, col.size(), it->second.size()));
  }
}

// The statistics window into m (window, firstFrame, lastFrame) with its warnings.
void chooseWindow(const SnapshotSeries& s, const TimeSeriesColumns& series, const MeasurementOptions& opt,
                  DemMeasurement& m) {
  m.window = SteadyWindow::find(series, opt.window);
  if (!std::isfinite(m.window.end)) m.window.end = std::max(m.window.start, s.strain.back());
  if (opt.window.mode == SteadyWindowOptions::Mode::Detect && !m.window.detected) m.warnings.push_back(m.window.message);
  const auto [first, last] = SteadyWindow::frameRange(s.strain, m.window);
  m.firstFrame = first;
  m.lastFrame = last;
  // The window actually used: the requested range clipped to the snapshots it contains, so
  // that the time-series averages and the snapshot statistics cover the same strains.
  m.window.start = std::max(m.window.start, s.strain[first]);
  m.window.end = std::min(m.window.end, s.strain[last - 1]);
  if (m.frames() < 10)
    m.warnings.push_back(fmt::format("only {} snapshots in the statistics window: errors are unreliable", m.frames()));
}

// The time-series samples of the shear stage ("stage" == 2 when the column exists), and
// those of them inside the window.
void shearSamples(const TimeSeriesColumns& series, const SteadyWindowResult& window, std::vector<std::size_t>& shear,
                  std::vector<std::size_t>& inWindow) {
  if (series.empty()) return;
  const auto& strain = series.at("strain");
  const auto st = series.find("stage");
  for (std::size_t i = 0; i < strain.size(); ++i) {
    if (st != series.end() && st->second[i] != 2.0) continue;
    shear.push_back(i);
    if (strain[i] >= window.start && strain[i] <= window.end) inWindow.push_back(i);
  }
}

// Block-averaged window means of phi, mu_eff, Pyy, coordination and the inertial number
// into m; a warning names the columns without samples in the window.
void averageTimeSeries(const TimeSeriesColumns& series, const std::vector<std::size_t>& inWindow,
                       const MeasurementOptions& opt, DemMeasurement& m) {
  m.timeSeriesSamples = inWindow.size();
  std::vector<std::string> missing;
  auto average = [&](const std::string& name) {
    const auto x = column(series, name, inWindow);
    if (x.empty()) missing.push_back(name);
    return blocked(x);
  };
  m.phi = average("phi");
  m.mu_eff = average("mu_eff");
  m.Pyy = average("Pyy");
  m.coordination = average("coordination");
  // I = γ̇ d √(ρ/⟨P_yy⟩) (ρ = 1, docs/model.md §1) from the window mean of P_yy, with its error
  // propagated from ⟨P_yy⟩'s block-averaged error: δI = I δP / (2⟨P⟩). (The mean of
  // per-sample γ̇ d/√P would overstate I by ≈ (3/8) var(P)/⟨P⟩².) A column
  // "inertial_number" is used only when P_yy or the rate is unavailable.
  double rate = opt.shearRate;
  const auto t = column(series, "time", inWindow);
  const auto g = column(series, "strain", inWindow);
  if (std::isnan(rate) && t.size() >= 2 && t.size() == g.size() && t.back() > t.front())
    rate = (g.back() - g.front()) / (t.back() - t.front());
  if (std::isfinite(rate) && m.Pyy.value > 0.0) {
    m.inertial_number.value = rate * opt.diameter / std::sqrt(m.Pyy.value);
    m.inertial_number.error = 0.5 * m.inertial_number.value * m.Pyy.error / m.Pyy.value;
  } else if (series.count("inertial_number")) {
    m.inertial_number = average("inertial_number");
  } else {
    missing.push_back("inertial_number");
  }
  if (!missing.empty())
    m.warnings.push_back(fmt::format("no time-series samples in the window for: {}", fmt::join(missing, ", ")));
}

// Transients: the shear stage of the time series (NaN where a column is absent).
void transients(const TimeSeriesColumns& series, const std::vector<std::size_t>& shear, DemMeasurement& m) {
  auto full = [&](const std::string& name) {
    std::vector<double> out(shear.size(), kNaN);
    const auto it = series.find(name);
    if (it != series.end())
      for (std::size_t j = 0; j < shear.size(); ++j) out[j] = it->second[shear[j]];
    return out;
  };
  m.transientStrain = full("strain");
  m.transientS2 = full("S2");
  m.transientEta = full("eta_deg");
  m.transientR = full("r");
}


// A run without angular velocities (every ω NaN: an imported trajectory without them,
// docs/import.md): the profile's bins and counts from the orientations, every rate NaN.
bool hasAngularVelocities(const SnapshotSeries& s) {
  return std::any_of(s.omega.begin(), s.omega.end(), [](float w) { return std::isfinite(w); });
}

RotationStatisticsResult unmeasuredRotation(const SnapshotSeries& s, std::size_t first, std::size_t last, int bins) {
  SnapshotSeries still = s;
  std::fill(still.omega.begin(), still.omega.end(), 0.0f);
  RotationStatisticsResult r = RotationStatistics::compute(still, first, last, bins);
  for (double* v : {&r.omega_tilde, &r.omega_tilde_err, &r.omega_tilde_axis, &r.omega_tilde_axis_err}) *v = kNaN;
  for (auto* v : {&r.frame_omega_tilde, &r.frame_omega_tilde_axis, &r.omega_tilde_profile, &r.omega_tilde_profile_err})
    std::fill(v->begin(), v->end(), kNaN);
  return r;
}

}  // namespace

DemMeasurement measure(const SnapshotSeries& s, const TimeSeriesColumns& series, const MeasurementOptions& opt) {
  validate(opt);
  checkMeasurementInput(s, series);
  DemMeasurement m;
  m.grains = s.grains;
  chooseWindow(s, series, opt, m);
  const std::size_t first = m.firstFrame, last = m.lastFrame;
  m.orientation = OrientationStatistics::compute(s, first, last, opt.thetaBins);
  if (hasAngularVelocities(s)) {
    m.rotation = RotationStatistics::compute(s, first, last, opt.profileBins);
  } else {
    m.rotation = unmeasuredRotation(s, first, last, opt.profileBins);
    m.warnings.push_back("omega_tilde not measured: the run has no angular velocities");
  }
  m.autocorrelation = OrientationalAutocorrelation::compute(s, first, last, opt.autocorrelation);
  if (!m.autocorrelation.initialRate.measured)
    m.warnings.push_back("D_r not measured: " + m.autocorrelation.initialRate.message);
  else if (m.autocorrelation.initialRate.truncated)
    m.warnings.push_back("D_r: " + m.autocorrelation.initialRate.message);
  if (!m.autocorrelation.fitted)
    m.warnings.push_back("dr_exp (exponential fit of the autocorrelation) not measured: " +
                         m.autocorrelation.message);
  std::vector<std::size_t> shear, inWindow;
  shearSamples(series, m.window, shear, inWindow);
  averageTimeSeries(series, inWindow, opt, m);
  transients(series, shear, m);
  return m;
}

void writeMeasurement(io::H5Output& out, const DemMeasurement& m) {
  for (const auto& [name, e] : observables(m)) {
    out.write("/observables/" + name, e.value);
    out.write("/observables/" + name + "_err", e.error);
  }
  const auto& o = m.orientation;
  std::vector<double> q(9), dir(3), ev(3);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) q[static_cast<std::size_t>(3 * i + j)] = o.order.Q(i, j);
    dir[static_cast<std::size_t>(i)] = o.order.director(i);
    ev[static_cast<std::size_t>(i)] = o.order.eigenvalues(i);
  }
  out.write("/observables/Q", q, {3, 3});
  out.write("/observables/eigenvalues", ev);
  out.write("/observables/director", dir);
  out.attribute("/observables", "window_mode", m.window.mode);
  out.attribute("/observables", "window_detected", std::int64_t{m.window.detected ? 1 : 0});
  out.attribute("/observables", "window_message", m.window.message);
  out.attribute("/observables", "strain_start", m.window.start);
  out.attribute("/observables", "strain_end", m.window.end);
  out.attribute("/observables", "frames", static_cast<std::int64_t>(m.frames()));
  out.attribute("/observables", "grains", static_cast<std::int64_t>(m.grains));
  out.attribute("/observables", "timeseries_samples", static_cast<std::int64_t>(m.timeSeriesSamples));
  out.attribute("/observables", "errors",
                std::string("X_err: block-averaged standard error (Flyvbjerg-Petersen, Jonsson's test) of the "
                            "per-frame/per-sample series; dr (initial decay rate), dr_exp/A_inf/gamma_r (exponential "
                            "fit) errors: delete-one-block jackknife over blocks of time origins"));

  out.write("/distribution/theta_deg", o.theta_deg);
  out.write("/distribution/theta_edges_deg", o.theta_edges_deg);
  out.write("/distribution/f_tilde", o.f_tilde);
  out.write("/distribution/f_bar", o.f_bar);

  const auto& w = m.rotation;
  out.write("/profile/theta_deg", w.theta_deg);
  out.write("/profile/theta_edges_deg", w.theta_edges_deg);
  out.write("/profile/omega_tilde", w.omega_tilde_profile);
  out.write("/profile/omega_tilde_err", w.omega_tilde_profile_err);
  out.write("/profile/count", w.count);

  const auto& a = m.autocorrelation;
  out.write("/autocorrelation/dgamma", a.dgamma);
  out.write("/autocorrelation/C", a.C);
  out.write("/autocorrelation/C_err", a.C_err);
  out.write("/autocorrelation/C_fit", a.C_fit);
  std::vector<std::int64_t> lags(a.lagFrames.begin(), a.lagFrames.end());
  out.write("/autocorrelation/lag_frames", lags);
  out.attribute("/autocorrelation", "fitted", std::int64_t{a.fitted ? 1 : 0});
  out.attribute("/autocorrelation", "converged", std::int64_t{a.converged ? 1 : 0});
  out.attribute("/autocorrelation", "reduced_chi2", a.reduced_chi2);
  out.attribute("/autocorrelation", "rms_residual", a.rms_residual);
  out.attribute("/autocorrelation", "origins", static_cast<std::int64_t>(a.origins));
  out.attribute("/autocorrelation", "jackknife_replicates", static_cast<std::int64_t>(a.jackknifeReplicates));
  out.attribute("/autocorrelation", "A_inf_fit_err", a.A_inf_fit_err);
  out.attribute("/autocorrelation", "gamma_r_fit_err", a.gamma_r_fit_err);
  out.attribute("/autocorrelation", "dr_exp_fit_err", a.dr_exp_fit_err);
  out.attribute("/autocorrelation", "message", a.message);
  const auto& ir = a.initialRate;
  const std::string g = "/autocorrelation/initial_rate";
  out.write(g + "/dgamma", ir.dgamma);
  out.write(g + "/C", ir.C);
  out.write(g + "/C_local", ir.C_local);
  out.attribute(g, "estimator", std::string("initial-rate"));
  out.attribute(g, "definition",
                std::string("D_r = rate/4, rate = -dC/ddgamma at max(delay, 0) of the local model "
                            "C ~ c0 - slope (1 - exp(-kappa dgamma))/kappa fitted on the window "
                            "(docs/rotational-diffusion.md)"));
  out.attribute(g, "measured", std::int64_t{ir.measured ? 1 : 0});
  out.attribute(g, "message", ir.message);
  out.attribute(g, "rate", ir.rate);
  out.attribute(g, "rate_err", ir.rate_err);
  out.attribute(g, "slope", ir.slope);
  out.attribute(g, "delay", ir.delay);
  out.attribute(g, "intercept", ir.intercept);
  out.attribute(g, "kappa", ir.kappa);
  out.attribute(g, "rms_residual", ir.rms_residual);
  out.attribute(g, "window_start", ir.window_start);
  out.attribute(g, "window_end", ir.window_end);
  out.attribute(g, "lag_first", static_cast<std::int64_t>(ir.lag_first));
  out.attribute(g, "lag_last", static_cast<std::int64_t>(ir.lag_last));
  out.attribute(g, "window_factor", ir.windowFactor);
  out.attribute(g, "truncated", std::int64_t{ir.truncated ? 1 : 0});
  out.attribute(g, "points", static_cast<std::int64_t>(ir.points));
  out.attribute(g, "origins", static_cast<std::int64_t>(ir.origins));
  out.attribute(g, "jackknife_replicates", static_cast<std::int64_t>(ir.jackknifeReplicates));
  out.attribute(g, "iterations", static_cast<std::int64_t>(ir.iterations));

  out.write("/transients/strain", m.transientStrain);
  out.write("/transients/S2", m.transientS2);
  out.write("/transients/eta_deg", m.transientEta);
  out.write("/transients/r", m.transientR);
}

void addToSummary(nlohmann::json& summary, const DemMeasurement& m) {
  for (const auto& [name, e] : observables(m)) {
    summary[name] = io::jsonNumber(e.value);
    summary[name + "_err"] = io::jsonNumber(e.error);
  }
  summary["window"] = {{"mode", m.window.mode},
                       {"detected", m.window.detected},
                       {"strain_start", io::jsonNumber(m.window.start)},
                       {"strain_end", io::jsonNumber(m.window.end)},
                       {"frames", m.frames()},
                       {"message", m.window.message}};
  const auto& ir = m.autocorrelation.initialRate;
  summary["dr_estimator"] = {{"name", "initial-rate"},
                             {"measured", ir.measured},
                             {"window_start", io::jsonNumber(ir.window_start)},
                             {"window_end", io::jsonNumber(ir.window_end)},
                             {"truncated", ir.truncated},
                             {"message", ir.message}};
  summary["autocorrelation_fit"] = {{"fitted", m.autocorrelation.fitted},
                                    {"converged", m.autocorrelation.converged},
                                    {"reduced_chi2", io::jsonNumber(m.autocorrelation.reduced_chi2)},
                                    {"rms_residual", io::jsonNumber(m.autocorrelation.rms_residual)}};
  if (!m.warnings.empty()) {
    if (!summary.contains("warnings") || !summary["warnings"].is_array()) summary["warnings"] = nlohmann::json::array();
    for (const auto& w : m.warnings) summary["warnings"].push_back(w);
  }
}

}  // namespace granlc::dem
