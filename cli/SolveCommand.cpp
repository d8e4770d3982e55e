// `granlc solve`: steady state (or evolution over a given strain) of the strain-parametrised
// Smoluchowski equation (paper Eq. 1; docs/model.md §2) in real spherical harmonics.
//
// Output (HDF5):
//   /solution/coefficients, degree, order   f_lm with their (l, m) (SphericalHarmonicBasis.hpp);
//                                           attributes L, symmetry, status, method, strain
//   /observables/*                          the scalars of scalarObservables() below (Pi NaN
//                                           where undefined; attribute Pi_defined), Q,
//                                           eigenvalues, director, spectrum
//   /distribution/theta_deg, f_bar, f_tilde polar distribution about the director
//   /projection2d/theta2d_deg, g            2D projection on the plane containing n [1/rad]
//   /profile/theta_deg, omega_tilde         ω̃(ϑ) from the total current
//   /history/strain, S2, eta_deg            the approach (final L)
//   /solver/*                               attempts per L, steps, rhs evaluations, wall time
//   /calibration_source (attributes)        with --calibration: file, format, shape, alpha range, runs
#include <cmath>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <CLI/CLI.hpp>

#include "calibration/CalibrationTable.hpp"
#include "cli/Command.hpp"
#include "cli/driver/ProgressLine.hpp"
#include "core/ParameterSet.hpp"
#include "io/H5Input.hpp"
#include "io/H5Output.hpp"
#include "io/JsonSummary.hpp"
#include "solver/SmoluchowskiSolver.hpp"

namespace {

using granlc::io::jsonNumber;

std::vector<double> flat(const Eigen::Matrix3d& m) {
  std::vector<double> v;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) v.push_back(m(i, j));
  return v;
}

// The scalar observables of a solve, each with its one name: written to /observables/<name>,
// and, when `summary`, to the JSON summary under the same name (NaN there: null).
struct ScalarObservable {
  const char* name;
  double value;
  bool summary;
};

std::vector<ScalarObservable> scalarObservables(const granlc::solver::Observables& o) {
  return {{"S2", o.order.S2, true},
          {"S4", o.S4, true},
          {"eta_deg", o.order.eta_deg, true},
          {"r", o.order.r, true},
          {"omega_tilde", o.omega_tilde, true},
          {"omega_tilde_total", o.omega_tilde_total, false},
          {"dr", o.dr, true},
          {"U2", o.U2, true},
          {"U4", o.U4, true},
          {"S2eq", o.S2eq, true},
          {"Pi", o.Pi ? *o.Pi : std::nan(""), true},
          {"Pe", o.Pe, true},
          {"tail", o.tail, true},
          {"f_min", o.f_min, true},
          {"f_max", o.f_max, true},
          {"normalisation", o.normalisation, false}};
}

// /solution: the coefficients with their (l, m) and how the solve ended.
void writeSolution(granlc::io::H5Output& out, const granlc::solver::SolveResult& r, const std::string& closures) {
  using granlc::solver::Symmetry;
  out.write("/solution/coefficients", r.coeffs);
  out.write("/solution/degree", std::vector<std::int64_t>(r.degree.begin(), r.degree.end()));
  out.write("/solution/order", std::vector<std::int64_t>(r.order.begin(), r.order.end()));
  out.attribute("/solution", "L", static_cast<std::int64_t>(r.L));
  out.attribute("/solution", "symmetry", std::string(r.symmetry == Symmetry::Full ? "full" : "reflection"));
  out.attribute("/solution", "status", toString(r.steady.status));
  out.attribute("/solution", "method", r.steady.method);
  out.attribute("/solution", "strain", r.steady.strain);
  out.attribute("/solution", "residual", r.steady.residual);
  out.attribute("/solution", "period", r.steady.period);
  out.attribute("/solution", "stability_growth", r.steady.stability_growth);
  out.attribute("/solution", "rejected_unstable", static_cast<std::int64_t>(r.steady.rejected_unstable));
  out.attribute("/solution", "closures", closures);
}

// /observables: the scalars of scalarObservables, the tensors and the degree spectrum.
void writeObservables(granlc::io::H5Output& out, const granlc::solver::Observables& o) {
  const std::string g = "/observables";
  for (const ScalarObservable& v : scalarObservables(o)) out.write(g + "/" + v.name, v.value);
  out.attribute(g, "Pi_defined", static_cast<std::int64_t>(o.Pi ? 1 : 0));
  out.write(g + "/Q", flat(o.order.Q), {3, 3});
  out.write(g + "/eigenvalues", std::vector<double>(o.order.eigenvalues.data(), o.order.eigenvalues.data() + 3));
  out.write(g + "/director", std::vector<double>(o.order.director.data(), o.order.director.data() + 3));
  out.write(g + "/spectrum", o.spectrum);
}

// /distribution, /projection2d, /profile and /history.
void writeProfilesAndHistory(granlc::io::H5Output& out, const granlc::solver::SolveResult& r) {
  const granlc::solver::Observables& o = r.observables;
  out.write("/distribution/theta_deg", o.theta_deg);
  out.write("/distribution/f_bar", o.f_bar);
  out.write("/distribution/f_tilde", o.f_tilde);
  out.write("/projection2d/theta2d_deg", o.theta2d_deg);
  out.write("/projection2d/g", o.g2d);
  out.write("/profile/theta_deg", o.profile_deg);
  out.write("/profile/omega_tilde", o.profile_omega);
  out.write("/history/strain", r.steady.history_strain);
  out.write("/history/S2", r.steady.history_S2);
  out.write("/history/eta_deg", r.steady.history_eta);
}

// /solver: the attempts per L, the work done and the warnings.
void writeSolverStatistics(granlc::io::H5Output& out, const granlc::solver::SolveResult& r) {
  std::vector<double> aL, aTail, aSec;
  for (const auto& a : r.attempts) {
    aL.push_back(a.L);
    aTail.push_back(a.tail);
    aSec.push_back(a.seconds);
  }
  out.write("/solver/attempt_L", aL);
  out.write("/solver/attempt_tail", aTail);
  out.write("/solver/attempt_seconds", aSec);
  out.write("/solver/steps", static_cast<std::int64_t>(r.total_steps));
  out.write("/solver/rhs_evals", static_cast<std::int64_t>(r.total_rhs));
  out.write("/solver/wall_seconds", r.seconds);
  std::string warnings;
  for (const auto& w : r.warnings) warnings += w + "\n";
  out.attribute("/solver", "warnings", warnings);
}

// The JSON summary: status, L, the summary scalars of scalarObservables, the dynamics and the work.
void summarise(nlohmann::json& s, const granlc::solver::SolveResult& r, const std::string& closures) {
  s["status"] = toString(r.steady.status);
  s["L"] = r.L;
  for (const ScalarObservable& v : scalarObservables(r.observables))
    if (v.summary) s[v.name] = jsonNumber(v.value);
  s["period"] = r.steady.period > 0 ? jsonNumber(r.steady.period) : nlohmann::json(nullptr);
  s["stability_growth"] = r.steady.stability_growth > 0 ? jsonNumber(r.steady.stability_growth) : nlohmann::json(nullptr);
  s["rejected_unstable"] = r.steady.rejected_unstable;
  s["steps"] = r.total_steps;
  s["rhs_evals"] = r.total_rhs;
  s["wall_seconds"] = jsonNumber(r.seconds);
  s["closures"] = closures;
  s["warnings"] = r.warnings;
}

void logResult(std::ostream& log, const granlc::solver::SolveResult& r) {
  const granlc::solver::Observables& o = r.observables;
  log << fmt::format("solve: {} (L = {}, {} at strain {:.4g}, {} steps, {} rhs, {:.3f} s)\n", toString(r.steady.status), r.L,
                     r.steady.method, r.steady.strain, r.total_steps, r.total_rhs, r.seconds);
  log << fmt::format("  S2 = {:.6f}  S4 = {:.6f}  eta = {:.3f} deg  r = {:.4g}  omega~ = {:.4g}\n", o.order.S2, o.S4,
                     o.order.eta_deg, o.order.r, o.omega_tilde);
  log << fmt::format("  D_r~ = {:.4g}  U2 = {:.5g}  U4 = {:.5g}  S2eq = {:.6f}  Pi = {}  Pe = {:.4g}\n", o.dr, o.U2,
                     o.U4, o.S2eq, o.Pi ? fmt::format("{:.4g}", *o.Pi) : std::string("undefined"), o.Pe);
  log << fmt::format("  tail = {:.2e}  min f = {:.3e}\n", o.tail, o.f_min);
}

class SolveCommand final : public granlc::cli::Command {
 public:
  std::string name() const override { return "solve"; }
  std::string description() const override {
    return "steady state of the Smoluchowski equation (Eq. 1) for sheared elongated grains";
  }
  std::string defaultOutput() const override { return "granlc-solve.h5"; }
  void describe(granlc::ParameterSet& params) override { config_.describe(params); }
  void positionals(CLI::App& sub) override { app_ = &sub; }
  std::vector<std::string> inputs() const override { return {config_.calibration}; }
  void run(granlc::cli::RunContext& ctx) override;

 private:
  // --calibration FILE: set the closure fields from the table (phi too unless --phi given,
  // the start's director angle unless --initial-angle given).
  void applyCalibration(granlc::cli::RunContext& ctx);
  granlc::solver::SolveConfig config_;
  CLI::App* app_ = nullptr;
  std::string closures_ = "user";
};

void SolveCommand::applyCalibration(granlc::cli::RunContext& ctx) {
  const auto table = granlc::calibration::CalibrationTable::read(config_.calibration);
  const bool phiGiven = app_ != nullptr && app_->get_option("--phi")->count() > 0;
  const bool angleGiven = app_ != nullptr && app_->get_option("--initial-angle")->count() > 0;
  table.apply(config_, phiGiven, angleGiven);
  const bool angleFromTable = !angleGiven && config_.initial == "nematic" && std::isfinite(table.directorAt(config_.alpha, config_.mu));
  closures_ = "calibrated";
  const std::string g = "/calibration_source";
  ctx.out.attribute(g, "file", config_.calibration);
  ctx.out.attribute(g, "format", std::string(granlc::calibration::CalibrationTable::kFormat));
  ctx.out.attribute(g, "shape", table.shape);
  ctx.out.attribute(g, "alpha_range", std::vector<double>{table.alphaMin(), table.alphaMax()});
  ctx.out.attribute(g, "phi_from_table", static_cast<std::int64_t>(phiGiven ? 0 : 1));
  ctx.out.attribute(g, "initial_angle_from_table", static_cast<std::int64_t>(angleFromTable ? 1 : 0));
  std::string runs;
  for (const auto& r : table.runs) runs += r.path + "\n";
  ctx.out.attribute(g, "runs", runs);
  ctx.summary["calibration"] = config_.calibration;
  ctx.summary["calibration_runs"] = table.runs.size();
  if (!ctx.quiet)
    ctx.log << fmt::format("calibrated closures from {} ({} runs): c0 = {:.4g}, c2 = {:.4g}, s2 = {:.4g}, C_D = {:.4g}, "
                           "nu = {:.4g}, phi = {:.4g}\n",
                           config_.calibration, table.runs.size(), config_.c0, config_.c2, config_.s2, config_.cd,
                           config_.nu, config_.phi);
}

void SolveCommand::run(granlc::cli::RunContext& ctx) {
  using namespace granlc::solver;
  if (!config_.calibration.empty()) applyCalibration(ctx);
  else if (!config_.uncalibrated()) closures_ = "user";
  if (config_.uncalibrated()) closures_ = "uncalibrated";
  config_.validate();
  // One progress line per L attempt of the automatic-L continuation: drawn in place on a
  // terminal (cli/driver/ProgressLine), otherwise written to the log.
  granlc::cli::ProgressLine progress(ctx);
  SmoluchowskiSolver solver(config_, [&](const std::string& line) {
    if (progress.enabled()) progress.update("solve: " + line);
    else if (!ctx.quiet) ctx.log << "  " << line << std::endl;
  });
  if (config_.initial == "file") {
    granlc::io::H5Input in(config_.initial_file);
    const auto deg = in.readInts("/solution/degree");
    const auto ord = in.readInts("/solution/order");
    solver.setInitialCoefficients(std::vector<int>(deg.begin(), deg.end()), std::vector<int>(ord.begin(), ord.end()),
                                  in.readDoubles("/solution/coefficients"));
  }
  const SolveResult r = solver.solve();
  progress.finish();
  writeSolution(ctx.out, r, closures_);
  writeObservables(ctx.out, r.observables);
  writeProfilesAndHistory(ctx.out, r);
  writeSolverStatistics(ctx.out, r);
  summarise(ctx.summary, r, closures_);
  logResult(ctx.log, r);
  // Warnings are printed once by the front end (from summary["warnings"]), even with --quiet.
}

}  // namespace

GRANLC_REGISTER_COMMAND(SolveCommand);
