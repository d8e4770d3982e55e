#pragma once
// The `granlc dem` protocol (docs/model.md §3; docs/dem.md): grains → insertion (random with
// the overlaps pushed apart, or sequential; or a LAMMPS data file) → compression
// (mode stress: isotropic barostat on the mean stress until |P/P0 − 1| < compress-tol held
// for one time unit; mode volume: affine compression at compress-rate to phi) → shear at
// γ̇ (mode stress: L_y under the P_yy controller, dem/integrate/StressBarostat.hpp) to strain-end,
// with the time series sampled every sample-strain and snapshots (orientation u = q·ẑ,
// ω/γ̇, float32, id order) at `snapshots` equally spaced strains in [strain-stats, strain-end).
//
// Shear rate: γ̇ = shear-rate, or I/(d √(ρ/P)) with d = 1 (volume-equivalent convention)
// or the number mean of 2(2a + c)/3 (diameter-convention authors; the same for spheres).
// At the start of the shear the streaming profile γ̇ (y − Ly/2) is added to the velocities.
//
// Determinism and resume: a run is a deterministic function of the configuration (same
// build and thread count). checkpointData() captures the whole state at a step boundary and
// the resuming constructor restores it so that the continued run is bitwise identical to
// an uninterrupted one; writing a checkpoint only reads the state.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "dem/io/Checkpoint.hpp"
#include "dem/DemConfig.hpp"
#include "dem/DemEngine.hpp"
#include "dem/measure/SnapshotSeries.hpp"
#include "dem/integrate/StressBarostat.hpp"
#include "dem/measure/TimeSeries.hpp"

namespace granlc::io {
class H5Output;
}

namespace granlc::dem {

class LammpsDumpWriter;

enum class DemStage : int { Relax = 0, Compress = 1, Shear = 2, Done = 3 };

struct DemProgress {
  DemStage stage;
  double strain, strainEnd, phi, pyy, stepsPerSecond, secondsLeft;  // secondsLeft < 0: unknown
  std::int64_t steps;
};

struct DemRunControl {
  std::function<bool()> stopRequested;                 // e.g. SIGINT/SIGTERM seen
  std::function<void(const DemProgress&)> progress;    // called about every 0.25 s of wall time
  std::string checkpointPath;                          // where checkpoints go (empty: none)
  double checkpointInterval = 600.0;                   // wall seconds (0: no periodic checkpoints)
  std::int64_t stopAfterSteps = 0;                     // > 0: stop after this many steps
};

class DemSimulation {
 public:
  // A new run: builds the grains, inserts them, relaxes the overlaps (may throw
  // ParameterError, e.g. phi-insert unreachable).
  explicit DemSimulation(const DemConfig& config);
  // Resume from a checkpoint (InputError if its configuration differs from `config`
  // in any key but the run-control ones, DemConfig::isRunControlKey).
  DemSimulation(const DemConfig& config, const CheckpointData& checkpoint);
  ~DemSimulation();

  // Stopped: control asked to stop; StepLimit: max-grain-steps reached (checkpoint written).
  enum class Outcome { Finished, Stopped, StepLimit };
  // Runs until the end of the protocol or until control asks to stop (a checkpoint is
  // then written to control.checkpointPath).
  Outcome run(const DemRunControl& control);
  // One time step of the protocol (stage logic, barostat, sampling, snapshots).
  void advance();
  bool finished() const { return stage_ == DemStage::Done; }

  CheckpointData checkpointData() const;
  void writeCheckpoint(const std::string& path) const {
    engine_->checkState();  // a checkpoint never holds a blown-up state
    Checkpoint::write(path, checkpointData());
  }
  // /grains, /timeseries, /snapshots and /run (dt, shear rate, steps, …).
  void writeResults(io::H5Output& out) const;

  const DemEngine& engine() const { return *engine_; }
  DemEngine& engine() { return *engine_; }
  const TimeSeries& timeSeries() const { return series_; }
  const SnapshotSeries& snapshots() const { return snapshots_; }
  DemStage stage() const { return stage_; }
  double strain() const { return strain_; }
  double shearRate() const { return shearRate_; }
  double diameter() const { return diameter_; }  // d of the inertial number
  double dt() const { return engine_->dt(); }
  std::int64_t steps() const { return step_; }
  double packingFraction() const;
  const std::vector<std::string>& notes() const { return notes_; }
  double strainEnd() const { return strainEnd_; }

  // The configuration as key → value text (as the checkpoint stores it).
  static std::map<std::string, std::string> configMap(const DemConfig& config);

 private:
  void setupCommon();
  void requireRoomForNeighbourCutoff(const Particles& p) const;
  void requireAffordable(double dt, std::size_t grains) const;
  double ratesAndTimeStep(const Particles& p, const Vec3& L);
  void endRelaxation();
  void beginShear();
  void sample();
  void snapshot();
  double solidVolume_ = 0.0;

  DemConfig config_;
  std::unique_ptr<DemEngine> engine_;
  std::optional<StressBarostat> barostat_;
  std::unique_ptr<LammpsDumpWriter> dump_;
  std::mt19937_64 rng_;
  DemStage stage_ = DemStage::Relax;
  std::int64_t step_ = 0, stageStep_ = 0, shearStep_ = 0, settled_ = 0, nextSnapshot_ = 0, sampleEvery_ = 1,
               settleSteps_ = 1, shearSteps_ = 0;
  double strain_ = 0.0, shearRate_ = 0.0, diameter_ = 1.0, strainEnd_ = 0.0, targetVolume_ = 0.0;
  TimeSeries series_;
  SnapshotSeries snapshots_;
  std::vector<std::string> notes_;
};

}  // namespace granlc::dem
