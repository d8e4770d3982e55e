// `granlc import FILE… --format lammps|liggghts|mercurydpm`: a foreign DEM trajectory
// (LAMMPS / LIGGGHTS text dumps, MercuryDPM .data files; gzip or plain) into a granlc run
// file (docs/import.md), so that analyze, calibrate, plot and report take it as they take
// a `granlc dem` run.
//
// Output: /grains, /timeseries, /snapshots, /run and /source (dem/io/TrajectoryImporter.hpp),
// the steady-state measurement /observables, /distribution, /profile, /autocorrelation,
// /transients (dem/measure/DemMeasurement.hpp) over strain-stats to the end, /config by the
// front end. The files are read completely before anything is written; a refusal leaves
// no output file.
#include <ostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "cli/Command.hpp"
#include "core/ParameterSet.hpp"
#include "dem/io/ImportConfig.hpp"
#include "dem/io/TrajectoryImporter.hpp"
#include "dem/measure/DemMeasurement.hpp"
#include "io/H5Output.hpp"

namespace {

class ImportCommand final : public granlc::cli::Command {
 public:
  std::string name() const override { return "import"; }
  std::string description() const override {
    return "turn a LAMMPS / LIGGGHTS dump or MercuryDPM .data trajectory into a granlc run file";
  }
  std::string defaultOutput() const override { return "granlc-import.h5"; }
  void describe(granlc::ParameterSet& ps) override { config_.describe(ps); }
  std::vector<std::string> inputs() const override { return files_; }
  void positionals(CLI::App& sub) override {
    sub.add_option("files", files_, "trajectory files, in time order (plain or .gz)")->required();
  }
  void run(granlc::cli::RunContext& ctx) override {
    using namespace granlc::dem;
    config_.validate();
    const ImportedRun run = importTrajectory(files_, config_);
    writeImportedRun(ctx.out, run, config_);
    MeasurementOptions opt = config_.measurement.options();
    opt.window.start = config_.strain_stats;
    opt.shearRate = run.shearRate;
    opt.diameter = run.diameter;
    const DemMeasurement m = measure(run.snapshots, run.timeSeries, opt);
    writeMeasurement(ctx.out, m);
    for (const std::string& w : run.warnings) ctx.summary["warnings"].push_back(w);
    addToSummary(ctx.summary, m);
    ctx.summary["snapshots"] = run.snapshots.frames();
    ctx.summary["grains"] = run.ids.size();
    ctx.summary["shape"] = run.shape;
    ctx.summary["alpha"] = run.alpha;
    ctx.summary["strain_from"] = run.strainFrom;
    ctx.log << fmt::format("granlc import: {} snapshot(s) of {} {} grain(s) (alpha {:.4g}, long axis {}) from {} file(s), "
                           "strain {:.4g} to {:.4g} (from the {}), shear rate {:.6g}\n",
                           run.snapshots.frames(), run.ids.size(), run.shape, run.alpha, run.longAxis, run.files.size(),
                           run.snapshots.strain.front(), run.snapshots.strain.back(), run.strainFrom, run.shearRate);
    ctx.log << fmt::format("granlc import: S2 = {:.4f}, eta = {:.2f} deg, phi = {:.4f}, omega~ = {:.4g}\n",
                           m.orientation.order.S2, m.orientation.order.eta_deg, m.phi.value, m.rotation.omega_tilde);
  }

 private:
  granlc::dem::ImportConfig config_;
  std::vector<std::string> files_;
};

}  // namespace

GRANLC_REGISTER_COMMAND(ImportCommand);
