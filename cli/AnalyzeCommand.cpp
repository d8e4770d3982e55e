// `granlc analyze RUN.h5`: re-measure a granlc dem or imported run (dem/io/RunFileReader.hpp,
// dem/measure/DemMeasurement.hpp) over a statistics window — the configured strain range
// (window-start/window-end; both 0: from the run's own strain-stats to its end) or a
// detected plateau of S2, η and φ (--window detect) — and add the paper's diagnostics
// (calibration/Diagnostics.hpp: S2eq at the measured φ, Π, Pe, |S2 − S2eq|/S2, √JSD of
// f̃(θ) against equilibrium).
//
// Output: the measurement layout of docs/dem.md (/observables, /distribution, /profile,
// /autocorrelation, /transients), /diagnostics/{S2eq, Pi (NaN where undefined, attribute
// Pi_defined), Pe, relative_deviation, sqrt_jsd_equilibrium}, and /source: the analysed
// file and the run's configuration (attributes shape, mu, alpha, config_toml, path), which
// lets `granlc calibrate` take analyze outputs as well as run files.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <ostream>
#include <string>

#include "calibration/Diagnostics.hpp"
#include "cli/Command.hpp"
#include "core/Error.hpp"
#include "core/ParameterSet.hpp"
#include "dem/measure/DemMeasurement.hpp"
#include "dem/io/RunFileReader.hpp"
#include "io/H5Input.hpp"
#include "io/H5Output.hpp"
#include "io/JsonSummary.hpp"
#include "solver/model/ModelNames.hpp"

namespace {

double number(const nlohmann::json& s, const char* key) {
  const auto it = s.find(key);
  return it != s.end() && it->is_number() ? it->get<double>() : std::nan("");
}

class AnalyzeCommand final : public granlc::cli::Command {
 public:
  std::string name() const override { return "analyze"; }
  std::string description() const override {
    return "re-measure a granlc dem (or imported) run over a statistics window, with the paper's diagnostics";
  }
  std::string defaultOutput() const override { return "granlc-analyze.h5"; }
  void describe(granlc::ParameterSet& ps) override { cfg_.describe(ps, true); }
  std::vector<std::string> inputs() const override { return {run_}; }
  void positionals(CLI::App& sub) override {
    sub.add_option("run", run_, "a granlc dem or import run file (.h5)")->required();
  }
  void run(granlc::cli::RunContext& ctx) override {
    using granlc::io::jsonNumber;
    granlc::dem::RunIdentity id;
    {
      granlc::io::H5Input in(run_);
      granlc::dem::RunFileReader::requireDemRun(in);
      id = granlc::dem::RunFileReader::identity(in);
    }
    const std::string& shape = id.shape;
    const double alpha = id.alpha, mu = id.mu, strainStats = id.strainStats;
    const granlc::dem::RunFile rf = granlc::dem::RunFileReader::read(run_);
    granlc::dem::MeasurementOptions opt = cfg_.options();
    if (cfg_.window == "range" && cfg_.window_start == 0.0 && cfg_.window_end == 0.0) opt.window.start = strainStats;
    opt.shearRate = id.shearRate;
    opt.diameter = id.diameter;
    const granlc::dem::DemMeasurement m = granlc::dem::measure(rf.snapshots, rf.timeSeries, opt);
    granlc::dem::writeMeasurement(ctx.out, m);
    granlc::dem::addToSummary(ctx.summary, m);
    ctx.out.attribute("/source", "path", run_);
    ctx.out.attribute("/source", "shape", shape);
    ctx.out.attribute("/source", "mu", mu);
    ctx.out.attribute("/source", "alpha", alpha);
    ctx.out.attribute("/source", "diameter_convention", id.diameterConvention);
    ctx.out.attribute("/source", "config_toml", id.configToml);

    // Diagnostics (docs/model.md §2.5) from the measured scalars.
    granlc::calibration::DiagnosticsInput d;
    d.kernel = granlc::solver::autoKernel(shape);
    d.alpha = alpha;
    d.phi = number(ctx.summary, "phi");
    d.S2 = number(ctx.summary, "S2");
    d.omega_tilde = number(ctx.summary, "omega_tilde");
    d.dr = number(ctx.summary, "dr");
    if (m.orientation.theta_edges_deg.size() == m.orientation.f_tilde.size() + 1 && !m.orientation.f_tilde.empty()) {
      granlc::solver::PolarDistribution f;
      for (double e : m.orientation.theta_edges_deg) f.edges.push_back(e * std::numbers::pi / 180.0);
      f.f_tilde = m.orientation.f_tilde;
      d.f_tilde = f;
    }
    const bool usable = std::isfinite(d.phi) && d.phi > 0 && d.phi < 1 && std::isfinite(d.S2) &&
                        std::isfinite(d.omega_tilde);
    if (!usable) {
      ctx.summary["warnings"].push_back("diagnostics not computed: phi, S2 or omega_tilde not measured");
      return;
    }
    const bool haveDr = std::isfinite(d.dr) && d.dr > 0;
    if (!haveDr) d.dr = 1.0;  // Π and Pe are not reported without D_r
    const auto r = granlc::calibration::Diagnostics::compute(d);
    const std::string g = "/diagnostics";
    ctx.out.write(g + "/S2eq", r.S2eq);
    ctx.out.write(g + "/U2", r.U2);
    const double pi = haveDr && r.Pi ? *r.Pi : std::nan("");
    const double pe = haveDr ? r.Pe : std::nan("");
    ctx.out.write(g + "/Pi", pi);
    ctx.out.attribute(g, "Pi_defined", static_cast<std::int64_t>(std::isfinite(pi) ? 1 : 0));
    ctx.out.write(g + "/Pe", pe);
    ctx.out.write(g + "/relative_deviation", r.relative_deviation ? *r.relative_deviation : std::nan(""));
    ctx.out.write(g + "/sqrt_jsd_equilibrium", r.sqrt_jsd_equilibrium ? *r.sqrt_jsd_equilibrium : std::nan(""));
    ctx.summary["S2eq"] = jsonNumber(r.S2eq);
    ctx.summary["Pi"] = std::isfinite(pi) ? jsonNumber(pi) : nlohmann::json(nullptr);
    ctx.summary["Pe"] = jsonNumber(pe);
    ctx.summary["relative_deviation"] = r.relative_deviation ? jsonNumber(*r.relative_deviation) : nlohmann::json(nullptr);
    ctx.summary["sqrt_jsd_equilibrium"] =
        r.sqrt_jsd_equilibrium ? jsonNumber(*r.sqrt_jsd_equilibrium) : nlohmann::json(nullptr);
    if (!haveDr) ctx.summary["warnings"].push_back("Pi and Pe not computed: D_r not measured");
    ctx.log << fmt::format("analyze {}: S2 = {:.4f}, phi = {:.4f}, omega~ = {:.4g}, S2eq = {:.4f}, Pi = {}, Pe = {}\n",
                           run_, d.S2, d.phi, d.omega_tilde, r.S2eq,
                           std::isfinite(pi) ? fmt::format("{:.4g}", pi) : std::string("undefined"),
                           std::isfinite(pe) ? fmt::format("{:.4g}", pe) : std::string("n/a"));
  }

 private:
  granlc::dem::MeasurementConfig cfg_;
  std::string run_;
};

}  // namespace

GRANLC_REGISTER_COMMAND(AnalyzeCommand);
