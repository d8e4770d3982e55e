// `granlc dem`: the Discrete Element run of docs/model.md §3 (spheres, spheroids and
// superellipsoid rods: docs/dem-shapes.md) —
// insertion, compression, shear in a Lees–Edwards box at constant normal stress or volume,
// the time series, the snapshots and the steady-state measurement (docs/dem.md, output
// layout; docs/dem-command.md for the user's view).
//
// Output: /grains, /timeseries, /snapshots, /run (dt, shear_rate, diameter, steps,
// neighbor_builds, strain) written here; /observables, /distribution, /profile,
// /autocorrelation, /transients by dem/measure/DemMeasurement; /config by the front end.
//
// Checkpoints: SIGINT/SIGTERM (and stop-after-steps) write the checkpoint and stop with
// status 130 without an output file; periodic checkpoints every checkpoint-interval wall
// seconds; --resume FILE continues bit for bit (same build and thread count). The
// checkpoint written by a run, and the one it resumed from, are removed once its result is
// committed.

#include <csignal>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <ostream>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <omp.h>

#include "cli/Command.hpp"
#include "cli/driver/ProgressLine.hpp"
#include "cli/driver/StopSignals.hpp"
#include "core/Error.hpp"
#include "core/ParameterSet.hpp"
#include "dem/io/Checkpoint.hpp"
#include "dem/DemConfig.hpp"
#include "dem/measure/DemMeasurement.hpp"
#include "dem/DemSimulation.hpp"
#include "io/H5Output.hpp"
#include "io/JsonSummary.hpp"

namespace {

const char* stageName(granlc::dem::DemStage s) {
  using granlc::dem::DemStage;
  switch (s) {
    case DemStage::Relax: return "relax";
    case DemStage::Compress: return "compress";
    case DemStage::Shear: return "shear";
    case DemStage::Done: return "done";
  }
  return "?";
}

class DemCommand final : public granlc::cli::Command {
 public:
  std::string name() const override { return "dem"; }
  std::string description() const override {
    return "Discrete Element shear run of frictional spheres, spheroids or rods at constant normal stress or volume "
           "(Lees-Edwards box)";
  }
  std::string defaultOutput() const override { return "granlc-dem.h5"; }
  void describe(granlc::ParameterSet& params) override { config_.describe(params); }
  // The checkpoint and the dump are outputs like --out: checked and locked before the run.
  std::vector<granlc::cli::OutputFile> outputs(const std::string& out) const override {
    std::vector<granlc::cli::OutputFile> o{{"out", out}, {"checkpoint", checkpointPath(out), true}};
    if (!config_.dump.empty()) o.push_back({"dump", config_.dump});
    return o;
  }
  std::vector<std::string> inputs() const override { return {config_.resume, config_.read_data}; }
  void run(granlc::cli::RunContext& ctx) override;
  void afterCommit() override {
    std::error_code ec;
    for (const std::string& f : finishedCheckpoints_)
      if (!f.empty()) std::filesystem::remove(f, ec);
  }

 private:
  std::vector<std::string> finishedCheckpoints_;
  std::string checkpointPath(const std::string& out) const {
    return config_.checkpoint.empty() ? out + ".checkpoint.h5" : config_.checkpoint;
  }
  // A line of the log (none with --quiet).
  static void say(granlc::cli::RunContext& ctx, const std::string& line) {
    if (!ctx.quiet) ctx.log << line << std::endl;
  }
  // The simulation resumed from --resume (stepsBefore: its steps then) or set up afresh.
  std::unique_ptr<granlc::dem::DemSimulation> startSimulation(granlc::cli::RunContext& ctx,
                                                              std::int64_t& stepsBefore) const;
  // Shears to the end; a NumericalError names the last good checkpoint.
  granlc::dem::DemSimulation::Outcome runSimulation(granlc::cli::RunContext& ctx, granlc::dem::DemSimulation& sim,
                                                    const std::string& ckPath) const;
  // Throws for a run that stopped early (step limit: NumericalError; signal or
  // stop-after-steps: Interrupted), both naming the checkpoint to resume from.
  void requireFinished(granlc::dem::DemSimulation::Outcome outcome, const granlc::dem::DemSimulation& sim,
                       const std::string& ckPath, std::int64_t sessionSteps) const;
  // The results, the steady-state measurement and the summary of a finished run.
  void writeResults(granlc::cli::RunContext& ctx, granlc::dem::DemSimulation& sim, std::int64_t sessionSteps,
                    double wall) const;
  granlc::dem::DemConfig config_;
};

std::unique_ptr<granlc::dem::DemSimulation> DemCommand::startSimulation(granlc::cli::RunContext& ctx,
                                                                        std::int64_t& stepsBefore) const {
  using namespace granlc::dem;
  std::unique_ptr<DemSimulation> sim;
  if (!config_.resume.empty()) {
    const CheckpointData ck = Checkpoint::read(config_.resume);
    try {
      sim = std::make_unique<DemSimulation>(config_, ck);
    } catch (const granlc::ParameterError&) {
      throw;
    } catch (const granlc::InputError& e) {
      throw granlc::InputError(config_.resume + ": " + e.what());
    }
    stepsBefore = sim->steps();
    say(ctx, fmt::format("granlc dem: resumed {} at step {} (strain {:.4f})", config_.resume, sim->steps(),
                         sim->strain()));
  } else {
    sim = std::make_unique<DemSimulation>(config_);
  }
  for (const std::string& n : sim->notes()) say(ctx, "granlc dem: " + n);
  const auto& L = sim->engine().box().lengths();
  say(ctx, fmt::format("granlc dem: {} grains, box {:.3f} x {:.3f} x {:.3f}, phi {:.4f}, dt {:.4g}, shear rate {:.4g} "
                       "(d = {:.4g}, {} convention), mode {}, {} thread(s)",
                       sim->engine().particles().size(), L.x(), L.y(), L.z(), sim->packingFraction(), sim->dt(),
                       sim->shearRate(), sim->diameter(), config_.diameter_convention, config_.mode, config_.threads));
  return sim;
}

granlc::dem::DemSimulation::Outcome DemCommand::runSimulation(granlc::cli::RunContext& ctx,
                                                             granlc::dem::DemSimulation& sim,
                                                             const std::string& ckPath) const {
  using namespace granlc::dem;
  // Progress on a terminal only (ctx.progress: stderr is a terminal and not --quiet).
  granlc::cli::ProgressLine progress(ctx);
  DemRunControl control;
  control.stopRequested = [] { return granlc::cli::StopSignals::received() != 0; };
  if (progress.enabled())
    control.progress = [&](const DemProgress& p) {
      progress.update(fmt::format("{:<8} strain {:7.3f}/{:<6.3g} phi {:.4f} Pyy {:8.4g} {:7.0f} steps/s  left {:<8}",
                                  stageName(p.stage), p.strain, p.strainEnd, p.phi, p.pyy, p.stepsPerSecond,
                                  granlc::cli::ProgressLine::duration(p.secondsLeft)));
    };
  control.checkpointPath = ckPath;
  control.checkpointInterval = config_.checkpoint_interval;
  control.stopAfterSteps = config_.stop_after_steps;
  DemSimulation::Outcome outcome = DemSimulation::Outcome::Finished;
  try {
    outcome = sim.run(control);
  } catch (const granlc::NumericalError& e) {
    progress.finish();
    std::error_code ec;
    throw granlc::NumericalError(std::string(e.what()) +
                                 (std::filesystem::is_regular_file(ckPath, ec)
                                      ? "; the last good checkpoint " + ckPath + " is kept"
                                      : std::string("; no checkpoint was written before")));
  }
  progress.finish();
  return outcome;
}

void DemCommand::requireFinished(granlc::dem::DemSimulation::Outcome outcome, const granlc::dem::DemSimulation& sim,
                                 const std::string& ckPath, std::int64_t sessionSteps) const {
  using granlc::dem::DemSimulation;
  if (outcome == DemSimulation::Outcome::StepLimit)
    throw granlc::NumericalError(fmt::format(
        "the run reached max-grain-steps = {} at step {}, strain {:.4f} (stage {}); checkpoint written to {}; "
        "continue with: granlc dem --resume {} --max-grain-steps N (N larger) and the same options",
        config_.max_grain_steps, sim.steps(), sim.strain(), stageName(sim.stage()), ckPath, ckPath));
  if (outcome == DemSimulation::Outcome::Stopped) {
    throw granlc::cli::Interrupted(fmt::format(
        "{} after {} steps (step {}, strain {:.4f}); checkpoint written to {}; continue with: granlc dem --resume {} "
        "and the same options",
        granlc::cli::StopSignals::received() != 0 ? "stopped by signal" : "stopped (stop-after-steps)", sessionSteps, sim.steps(),
        sim.strain(), ckPath, ckPath));
  }
}

void DemCommand::writeResults(granlc::cli::RunContext& ctx, granlc::dem::DemSimulation& sim, std::int64_t sessionSteps,
                              double wall) const {
  using namespace granlc::dem;
  sim.writeResults(ctx.out);
  MeasurementOptions mo = config_.measurement.options();
  mo.window.start = config_.shear_steps > 0 ? 0.0 : config_.strain_stats;
  mo.window.end = sim.strainEnd();
  mo.shearRate = sim.shearRate();
  mo.diameter = sim.diameter();
  nlohmann::json& s = ctx.summary;
  if (sim.snapshots().frames() > 0) {
    const DemMeasurement m = measure(sim.snapshots(), sim.timeSeries().columns(), mo);
    writeMeasurement(ctx.out, m);
    addToSummary(s, m);
  } else {
    s["warnings"].push_back("no snapshots (snapshots = 0 or a window without frames): no steady-state measurement");
  }
  for (const std::string& n : sim.notes())
    if (n.find("did not settle") != std::string::npos) s["warnings"].push_back(n);
  s["steps"] = sim.steps();
  s["session_steps"] = sessionSteps;
  s["dt"] = sim.dt();
  s["shear_rate"] = sim.shearRate();
  s["strain"] = sim.strain();
  s["grains"] = sim.engine().particles().size();
  s["neighbor_builds"] = sim.engine().builds();
  s["shape"] = config_.shape;
  s["newton_failures"] = sim.engine().totalNewtonFailures();
  if (sim.engine().totalNewtonFailures() > 0)
    s["warnings"].push_back(fmt::format("{} contact detections failed (Newton); those pairs got no force in that step",
                                        sim.engine().totalNewtonFailures()));
  s["wall_seconds"] = wall;
  s["steps_per_second"] = granlc::io::jsonNumber(static_cast<double>(sessionSteps) / wall);
  s["phi_final"] = sim.packingFraction();
  say(ctx, fmt::format("granlc dem: {} steps in {:.1f} s ({:.0f} steps/s), strain {:.3f}, phi {:.4f}, {} neighbour builds",
                       sessionSteps, wall, static_cast<double>(sessionSteps) / wall, sim.strain(),
                       sim.packingFraction(), sim.engine().builds()));
}

void DemCommand::run(granlc::cli::RunContext& ctx) {
  using granlc::dem::DemSimulation;
  config_.validate();
  omp_set_num_threads(config_.threads);
  const std::string ckPath = checkpointPath(ctx.out.path());
  const auto wall0 = std::chrono::steady_clock::now();
  // From here on SIGINT/SIGTERM only set a flag; the step loop sees it after the set-up.
  const granlc::cli::StopSignals stopSignals;
  std::int64_t stepsBefore = 0;
  const std::unique_ptr<DemSimulation> sim = startSimulation(ctx, stepsBefore);
  const DemSimulation::Outcome outcome = runSimulation(ctx, *sim, ckPath);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const std::int64_t sessionSteps = sim->steps() - stepsBefore;
  requireFinished(outcome, *sim, ckPath, sessionSteps);
  writeResults(ctx, *sim, sessionSteps, wall);
  // The run is complete: its checkpoint, and the one it resumed from, go once the result is
  // committed (afterCommit).
  finishedCheckpoints_ = {ckPath, config_.resume};
}

}  // namespace

GRANLC_REGISTER_COMMAND(DemCommand);
