#include "calibration/RunSummary.hpp"

#include <cmath>
#include <numbers>

#include "core/Error.hpp"
#include "io/H5Input.hpp"

namespace granlc::calibration {

namespace {
double scalarOr(const io::H5Input& in, const std::string& name, double fallback) {
  return in.isDataset(name) ? in.readDouble(name) : fallback;
}
}  // namespace

RunSummary RunSummary::read(const std::string& path) {
  io::H5Input in(path);
  RunSummary r;
  r.path = path;
  if (!in.isGroup("/config") || !in.hasAttribute("/config", "command"))
    throw InputError(path + ": not a granlc dem run (no /config command attribute)");
  const std::string command = in.attributeString("/config", "command");
  std::string cfg = "/config";
  if (command == "analyze" || command == "import") {
    if (!in.isGroup("/source")) throw InputError(path + ": granlc " + command + " output without /source (run configuration)");
    cfg = "/source";
  } else if (command != "dem") {
    throw InputError(path + ": not a granlc dem run (written by `granlc " + command + "`)");
  }
  for (const char* need : {"shape", "mu"})
    if (!in.hasAttribute(cfg, need)) throw InputError(path + ": " + cfg + " has no attribute '" + need + "'");
  r.shape = in.attributeString(cfg, "shape");
  r.mu = in.attributeDouble(cfg, "mu");
  // A sphere is α = 1 (its /config keeps the unused alpha default of `granlc dem`).
  r.alpha = r.shape != "sphere" && in.hasAttribute(cfg, "alpha") ? in.attributeDouble(cfg, "alpha") : 1.0;
  if (r.shape != "sphere" && !in.hasAttribute(cfg, "alpha"))
    throw InputError(path + ": " + cfg + " has no attribute 'alpha' for shape " + r.shape);
  if (r.mu < 0)
    throw InputError(path + ": the run's friction coefficient is not stated (import it with --mu)");
  // dem's /config key, or the analyze/import /source attribute; runs without one used the volume convention.
  for (const char* key : {"diameter-convention", "diameter_convention"})
    if (in.hasAttribute(cfg, key)) r.diameter_convention = in.attributeString(cfg, key);
  if (in.hasAttribute(cfg, "config_toml")) r.config_toml = in.attributeString(cfg, "config_toml");
  const std::string o = "/observables/";
  r.S2 = in.readDouble(o + "S2");
  r.S2_err = scalarOr(in, o + "S2_err", NAN);
  r.S4 = scalarOr(in, o + "S4", NAN);
  r.eta_deg = in.readDouble(o + "eta_deg");
  r.eta_err = scalarOr(in, o + "eta_deg_err", NAN);
  r.r = scalarOr(in, o + "r", NAN);
  r.phi = in.readDouble(o + "phi");
  r.phi_err = scalarOr(in, o + "phi_err", NAN);
  r.omega_tilde = in.readDouble(o + "omega_tilde");
  r.omega_tilde_err = scalarOr(in, o + "omega_tilde_err", NAN);
  if (!std::isfinite(r.omega_tilde))
    throw InputError(path + ": omega_tilde was not measured (the run has no angular velocities); calibrate needs it");
  r.dr = in.readDouble(o + "dr");
  r.dr_err = scalarOr(in, o + "dr_err", NAN);
  if (in.isGroup("/autocorrelation/initial_rate") && in.hasAttribute("/autocorrelation/initial_rate", "estimator"))
    r.dr_estimator = in.attributeString("/autocorrelation/initial_rate", "estimator");
  else if (in.isGroup("/autocorrelation"))
    r.dr_estimator = "exponential-fit";
  r.profile_theta_deg = in.readDoubles("/profile/theta_deg");
  r.profile_omega = in.readDoubles("/profile/omega_tilde");
  r.profile_err = in.readDoubles("/profile/omega_tilde_err");
  const auto ft = in.readDoubles("/distribution/f_tilde");
  if (in.isDataset("/distribution/theta_edges_deg")) {
    for (double e : in.readDoubles("/distribution/theta_edges_deg")) r.f_tilde.edges.push_back(e * std::numbers::pi / 180.0);
    r.f_tilde.f_tilde = ft;
  } else {
    r.f_tilde = solver::polarFromCentresDeg(in.readDoubles("/distribution/theta_deg"), ft, path + ": /distribution");
  }
  return r;
}

}  // namespace granlc::calibration
