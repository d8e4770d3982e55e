// `granlc calibrate RUNS... --out FILE`: the calibration table of the continuum closures
// from DEM runs (calibration/Calibrator.hpp, calibration/CalibrationTable.hpp;
// docs/calibration.md). Every run is read and checked before any fit; on bad input (a file
// that is not a DEM run, mismatched shapes, fewer than five μp values per aspect ratio)
// the command exits with status 2 and writes nothing.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <ostream>
#include <string>
#include <vector>

#include "calibration/Calibrator.hpp"
#include "cli/Command.hpp"
#include "cli/driver/ProgressLine.hpp"
#include "core/ParameterSet.hpp"
#include "io/H5Output.hpp"
#include "io/JsonSummary.hpp"
#include "solver/model/ModelNames.hpp"

namespace {

using granlc::io::jsonNumber;

class CalibrateCommand final : public granlc::cli::Command {
 public:
  std::string name() const override { return "calibrate"; }
  std::string description() const override {
    return "calibrate the continuum closures (drive, two-state switch, tube model) from granlc dem (or imported) runs";
  }
  std::string defaultOutput() const override { return "granlc-calibration.h5"; }
  void describe(granlc::ParameterSet& ps) override {
    ps.add("kernel", opt_.kernel, "excluded-volume kernel of the drive fits (auto: by shape)",
           granlc::solver::choices(granlc::solver::kernelNames()));
    ps.add("L", opt_.L, "1", "truncation of the drive-fit solves (0: from tail-tol)", granlc::Range::closed(0, 512))
        .even_only = true;
    ps.add("tail-tol", opt_.tailTol, "1", "tail tolerance choosing L of the drive fits", granlc::Range::open(0.0, 1.0));
    ps.add("l-max", opt_.lMax, "1", "largest L of the drive fits", granlc::Range::closed(4, 512)).even_only = true;
    ps.add("fit-director", opt_.fitDirector,
           fmt::format("drive fits match the run's S2 and director angle eta as well as omega~(theta) (errors floored "
                       "at {:g}, {:g} deg); false: omega~(theta) only",
                       opt_.directorS2ErrorFloor, opt_.directorEtaErrorFloor));
    ps.add("profile-offset", opt_.profileOffset,
           "drive fits add a free offset to the model's omega~(theta): they match its shape, not its mean (the "
           "mean-field steady state carries almost no net rotation where the DEM's grains flip individually); measured "
           "worse than without on this project's runs (docs/calibration.md)");
    ps.add("drive-states", opt_.driveStates,
           "how the two drive states (low and high friction) of each aspect ratio are fitted: anchored (runs whose "
           "own drive fit determines their coefficients enter by those, the others - the screening runs - by their "
           "profiles and directors through the calibrated model; calibration/JointDriveFit.hpp), switch (generalised "
           "least squares of all runs' coefficients; calibration/DriveSwitchFit.hpp) or joint (every run by its "
           "profile and director). Measured on this project's runs: with switch and joint the alpha = 3 screening "
           "states change with the per-run fits' starts, with anchored they do not (docs/calibration.md)",
           {"anchored", "switch", "joint"});
    ps.add("identified-ratio", opt_.identifiedRatio, "1",
           "drive states anchored: a run's drive is identified when |c| > this x its largest standard error",
           granlc::Range::atLeast(0.1));
    ps.add("fit-max-strain", opt_.fitMaxStrain, "strain",
           "steady solves of the drive fits give up after this much strain of time integration (the fallback when "
           "Newton fails; a trial step near tumbling is then rejected quickly)",
           granlc::Range::positive());
    ps.add("start-jitter", opt_.startJitter, "1",
           "robustness studies: start every drive fit from its guess moved by up to this much per coefficient "
           "(uniform, seeded by start-seed; 0: the guess)",
           granlc::Range::closed(0.0, 1.0));
    ps.add("start-seed", opt_.startSeed, "1", "seed of start-jitter", granlc::Range::atLeast(0));
    ps.add("compare-model", opt_.compareModel,
           "solve the calibrated model at every run and report sqrt JSD of f~(theta) against it");
  }
  std::vector<std::string> inputs() const override { return runs_; }
  void positionals(CLI::App& sub) override {
    sub.add_option("runs", runs_, "granlc dem run files (.h5), at least five friction values per aspect ratio")
        ->required();
  }
  void run(granlc::cli::RunContext& ctx) override {
    using namespace granlc::calibration;
    // Progress on a terminal (cli/driver/ProgressLine): runs read, then fits done out of
    // (one drive fit per run + one two-state fit per aspect ratio + two tube fits);
    // otherwise the fit lines go to the log.
    granlc::cli::ProgressLine progress(ctx);
    std::vector<RunSummary> runs;
    for (std::size_t i = 0; i < runs_.size(); ++i) {
      progress.update("calibrate: reading run", i + 1, runs_.size(), runs_[i]);
      runs.push_back(RunSummary::read(runs_[i]));
    }
    Calibrator::check(runs);
    std::set<double> alphas;
    for (const auto& r : runs) alphas.insert(r.alpha);
    const std::size_t fits = runs.size() + alphas.size() + 2;
    progress.finish();
    granlc::cli::ProgressLine fitProgress(ctx);
    std::size_t done = 0;
    fitProgress.update("calibrate: fit", 0, fits, "");
    Calibrator cal(opt_, [&](const std::string& s) {
      ++done;
      if (fitProgress.enabled()) fitProgress.update("calibrate: fit", std::min(done, fits), fits, s.substr(0, 60));
      else if (!ctx.quiet) ctx.log << "  " << s << std::endl;
    });
    const CalibrationTable t = cal.calibrate(runs);
    fitProgress.finish();
    t.write(ctx.out);
    auto& s = ctx.summary;
    s["shape"] = t.shape;
    s["runs"] = runs_;
    nlohmann::json per = nlohmann::json::array();
    for (const auto& e : t.entries) {
      per.push_back({{"alpha", e.alpha},
                     {"mu_t", jsonNumber(e.muT.value)},
                     {"mu_t_interval", {jsonNumber(e.muT.lo), jsonNumber(e.muT.hi)}},
                     {"k", jsonNumber(e.k.value)},
                     {"k_interval", {jsonNumber(e.k.lo), jsonNumber(e.k.hi)}},
                     {"omega_0", jsonNumber(e.omega0.value)},
                     {"omega_inf", jsonNumber(e.omegaInf.value)}});
      ctx.log << fmt::format("alpha {:g}: k = {:.3f} [{:.3f}, {:.3f}], mu_t = {:.4g} [{:.4g}, {:.4g}]\n", e.alpha,
                             e.k.value, e.k.lo, e.k.hi, e.muT.value, e.muT.lo, e.muT.hi);
    }
    s["aspect_ratios"] = per;
    for (const auto& [name, tc] : {std::pair{"tube_low", &t.tubeLow}, std::pair{"tube_high", &t.tubeHigh}}) {
      s[name] = {{"C_D", jsonNumber(tc->cd.value)}, {"C_D_interval", {jsonNumber(tc->cd.lo), jsonNumber(tc->cd.hi)}},
                 {"nu", jsonNumber(tc->nu.value)}, {"nu_interval", {jsonNumber(tc->nu.lo), jsonNumber(tc->nu.hi)}},
                 {"points", tc->points}};
      ctx.log << fmt::format("{}: nu = {:.3f} [{:.3f}, {:.3f}], C_D = {:.4g}\n", name, tc->nu.value, tc->nu.lo,
                             tc->nu.hi, tc->cd.value);
    }
    s["warnings"] = cal.warnings;
    // Runs measured before the initial-rate D_r (docs/rotational-diffusion.md) carry the
    // exponential fit's value as dr: calibrated as they are, and said so.
    for (const auto& r : runs)
      if (r.dr_estimator == "exponential-fit")
        s["warnings"].push_back(r.path + ": its dr is the exponential fit's (the file predates the initial-rate "
                                         "estimator, docs/rotational-diffusion.md); re-measure it with 'granlc analyze'");
  }

 private:
  granlc::calibration::CalibratorOptions opt_;
  std::vector<std::string> runs_;
};

}  // namespace

GRANLC_REGISTER_COMMAND(CalibrateCommand);
