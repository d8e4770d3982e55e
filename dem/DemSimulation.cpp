#include "dem/DemSimulation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include <fmt/format.h>

#include "core/Error.hpp"
#include "core/ParameterSet.hpp"
#include "dem/setup/GrainGenerator.hpp"
#include "dem/setup/Insertion.hpp"
#include "dem/io/LammpsDataReader.hpp"
#include "dem/io/LammpsDumpWriter.hpp"
#include "dem/contact/MaterialParams.hpp"
#include "dem/integrate/MomentumControl.hpp"
#include "dem/integrate/TimeStep.hpp"
#include "io/H5Output.hpp"
#include "stats/NematicTensor.hpp"

namespace granlc::dem {

namespace {

ShapeContactOptions shapeOptions(const DemConfig& c) {
  ShapeContactOptions o;
  o.tolerance = c.newton_tolerance;
  o.maxIterations = c.newton_max_iterations;
  o.radiusCap = c.radius_cap;
  o.capBasis = c.radius_cap_basis == "pair-volume-equivalent" ? RadiusCapBasis::PairVolumeEquivalent
                                                               : RadiusCapBasis::LongSemiAxis;
  o.radius = c.radius_model == "volume-equivalent" ? EffectiveRadiusModel::VolumeEquivalent
             : c.radius_model == "mean-curvature"  ? EffectiveRadiusModel::MeanCurvature
                                                   : EffectiveRadiusModel::GaussianCurvature;
  return o;
}

DemEngine::Options engineOptions(const DemConfig& c, double dt) {
  DemEngine::Options o{dt, c.skin, c.momentum_removal, shapeOptions(c), c.candidate_margin};
  return o;
}

HertzMindlinContact::Params contactParams(const DemConfig& c) {
  ContactInputs in{MaterialParams(c.youngsModulus(), c.poisson), c.restitution, c.mu,
                   c.tensile == "clamp" ? TensileMode::Clamp : TensileMode::Keep, 0.0,
                   c.coulomb_normal == "absolute" ? CoulombNormal::Absolute : CoulombNormal::Positive};
  return HertzMindlinContact::Params::from(in);
}

// The grain size of the time step: the smallest radius (spheres) or semi-axis a (shapes).
double smallestRadius(const Particles& p) {
  if (p.shaped()) {
    double a = p.semiAxes[0].x();
    for (const Vec3& s : p.semiAxes) a = std::min(a, s.x());
    return a;
  }
  return *std::min_element(p.radius.begin(), p.radius.end());
}

}  // namespace

std::map<std::string, std::string> DemSimulation::configMap(const DemConfig& config) {
  DemConfig copy = config;
  ParameterSet ps("dem");
  copy.describe(ps);
  std::map<std::string, std::string> m;
  for (const Parameter& p : ps.all()) m[p.key] = p.valueString();
  return m;
}

DemSimulation::~DemSimulation() = default;

// The neighbour list needs every box length >= the cutoff 2 r_max + skin (docs/dem.md "Small
// boxes"). The box shrinks during the compression, so check the compressed box (at phi in
// mode volume; at an estimated dense packing fraction of 0.65 in mode stress) before any
// time is spent, and name the number of grains that would do.
void DemSimulation::requireRoomForNeighbourCutoff(const Particles& p) const {
  constexpr double kDensePhi = 0.65;
  const double phiEnd = config_.mode == "volume" ? config_.phi : kDensePhi;
  const double lx = std::cbrt(solidVolume_ / phiEnd / (2.0 * std::sqrt(2.0)));  // L = (1, 2√2, 1) L_x
  const double rmax = *std::max_element(p.radius.begin(), p.radius.end());
  const double need = 2.0 * rmax + config_.skin;
  if (lx >= need) return;
  const auto nMin = static_cast<long>(std::ceil(static_cast<double>(p.size()) * std::pow(need / lx, 3.0)));
  throw ParameterError("grains",
                       fmt::format(">= {} for this shape and skin (the compressed box, L_x ≈ {:.3g} at phi {:.2f}, "
                                   "must be at least the neighbour cutoff 2 r_max + skin = {:.3g})",
                                   nMin, lx, phiEnd, need),
                       std::to_string(config_.grains));
}

// The cost limit (docs/contract.md): the shear alone, in grain-steps, must fit into
// max-grain-steps.
void DemSimulation::requireAffordable(double dt, std::size_t grains) const {
  const double shear = config_.shear_steps > 0 ? static_cast<double>(config_.shear_steps)
                                               : std::ceil(config_.strain_end / (shearRate_ * dt));
  const double cost = shear * static_cast<double>(grains);
  if (!(cost <= config_.max_grain_steps))
    throw ParameterError("max-grain-steps",
                         fmt::format(">= {:.4g} for this run ({} grains x {:.4g} shear steps: strain-end {} at shear "
                                     "rate {:.4g} and dt {:.4g}; raise max-grain-steps to accept the cost)",
                                     cost, grains, shear, config_.strain_end, shearRate_, dt),
                         fmt::format("{}", config_.max_grain_steps));
}

// The inertial-number diameter, the shear rate and the time step of a new run, checked
// against the stable time step and the cost limit (before the costly insertion).
double DemSimulation::ratesAndTimeStep(const Particles& p, const Vec3& L) {
  if (config_.diameter_convention == "authors") {
    double s = 0.0;
    for (const Vec3& a : p.semiAxes) s += 2.0 * (2.0 * a.x() + a.z()) / 3.0;
    diameter_ = s / static_cast<double>(p.size());
  } else {
    diameter_ = 1.0;  // the volume-equivalent convention (docs/model.md §1.3)
  }
  shearRate_ = config_.shear_rate > 0.0 ? config_.shear_rate
                                        : config_.inertial_number / (diameter_ * std::sqrt(1.0 / config_.pressure));
  if (config_.mode == "stress" && config_.shear_rate > 0.0 && shearRate_ * diameter_ / std::sqrt(config_.pressure) > 1.0)
    throw ParameterError("shear-rate",
                         fmt::format("<= {:.4g} (an inertial number gamma-dot d sqrt(rho/P) <= 1)",
                                     std::sqrt(config_.pressure) / diameter_),
                         fmt::format("{}", config_.shear_rate));
  const double rmin = smallestRadius(p);
  const double vref = std::max(shearRate_ * L.y(), std::sqrt(config_.pressure));
  const double density = p.shaped() ? p.mass[0] / p.shape[0].volume()
                                    : p.mass[0] / (4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[0], 3));
  const auto timeStep = [&](double fraction) {
    return TimeStep::automatic(fraction, rmin, density, config_.youngsModulus(), config_.poisson, vref);
  };
  const double dt = config_.dt == 0.0 ? timeStep(config_.dt_fraction) : config_.dt;
  // A given dt must stay below half the smaller of the Rayleigh and Hertz times (the bound of
  // dt-fraction): above it the contacts are not resolved and the state blows up.
  if (config_.dt != 0.0 && !(config_.dt <= timeStep(0.5)))
    throw ParameterError("dt",
                         fmt::format("0 (automatic) or <= {:.4g} (half the smaller of the Rayleigh and Hertz times "
                                     "of the smallest grain)",
                                     timeStep(0.5)),
                         fmt::format("{}", config_.dt));
  requireAffordable(dt, p.size());
  return dt;
}

DemSimulation::DemSimulation(const DemConfig& config) : config_(config), rng_(static_cast<std::uint64_t>(config.seed)) {
  config_.validate();
  Particles p;
  Vec3 L;
  double offset = 0.0;
  double dt = 0.0;
  if (!config_.read_data.empty()) {
    LammpsData data = LammpsDataReader::read(config_.read_data);
    p = std::move(data.particles);
    L = data.lengths;
    offset = data.offset;
    for (const std::string& n : data.notes) notes_.push_back(config_.read_data + ": " + n);
    if (static_cast<int>(p.size()) != config_.grains)
      notes_.push_back(fmt::format("{} grains from {} (the grains parameter is not used)", p.size(), config_.read_data));
    if (p.size() < 2) throw ParameterError("grains", ">= 2", std::to_string(p.size()));
    solidVolume_ = GrainGenerator::solidVolume(p);
    dt = ratesAndTimeStep(p, L);
  } else {
    GrainGenerator gen(static_cast<std::size_t>(config_.grains), config_.effectivePolydispersity());
    if (config_.shaped()) gen.withShape(config_.alpha, config_.shapeN1(), config_.shapeN2());
    p = gen.generate(rng_);
    L = config_.shaped() && config_.insertion != "overlapping"
            ? Insertion::boxForBoundingPackingFraction(p, config_.phi_insert)
            : Insertion::boxForPackingFraction(p, config_.phi_insert);
    solidVolume_ = GrainGenerator::solidVolume(p);
    requireRoomForNeighbourCutoff(p);
    dt = ratesAndTimeStep(p, L);
    const LeesEdwardsBox box(L, 0.0);
    if (config_.insertion == "sequential") {
      Insertion::sequential(p, box, rng_);
    } else if (config_.insertion == "overlapping") {
      Insertion::random(p, box, rng_);  // overlaps kept (relax-steps relaxes them)
    } else {
      Insertion::random(p, box, rng_);
      const Insertion::RelaxResult r = Insertion::relaxOverlaps(p, box);
      if (!r.converged)
        throw ParameterError("phi-insert",
                             fmt::format("a packing fraction whose overlaps can be pushed apart (largest overlap "
                                         "still {:.3g} after {} iterations)",
                                         r.maxOverlap, r.iterations),
                             fmt::format("{}", config_.phi_insert));
    }
  }
  const LeesEdwardsBox box(L, 0.0, offset);

  engine_ = std::make_unique<DemEngine>(std::move(p), box, contactParams(config_), engineOptions(config_, dt));
  setupCommon();
  engine_->initialize();
  targetVolume_ = solidVolume_ / config_.phi;
  stage_ = DemStage::Relax;
  sample();
  if (!config_.read_data.empty() && config_.mode == "volume") {
    beginShear();
  } else if (config_.relax_steps > 0) {
    stageStep_ = 0;  // stage Relax: relax-steps steps without deformation
  } else {
    endRelaxation();
  }
  if (!config_.dump.empty()) {
    dump_ = std::make_unique<LammpsDumpWriter>(config_.dump, false);
    if (config_.dump_every > 0)
      dump_->writeFrame(step_, static_cast<double>(step_) * this->dt(), engine_->particles(), engine_->box());
  }
}

DemSimulation::DemSimulation(const DemConfig& config, const CheckpointData& ck) : config_(config) {
  config_.validate();
  const auto mine = configMap(config_);
  const auto defaults = configMap(DemConfig{});
  for (const auto& [key, value] : mine) {
    if (DemConfig::isRunControlKey(key)) continue;
    const auto it = ck.config.find(key);
    // A key the checkpoint lacks was added after it was written: the granlc that wrote it
    // behaved as the key's default, so only that value continues the same run.
    if (it == ck.config.end() && value == defaults.at(key)) continue;
    if (it == ck.config.end())
      throw InputError(fmt::format("resume: the checkpoint has no value of '{}' (written by an earlier granlc, which "
                                   "ran with its default {}; this run has {})",
                                   key, defaults.at(key), value));
    if (it->second != value)
      throw InputError(fmt::format(
          "resume: the checkpoint was written with {} = {}, this run has {} = {} (a resumed run must use the same "
          "configuration; only resume, checkpoint, checkpoint-interval, stop-after-steps, threads, dump, "
          "dump-every and the measurement options may differ)",
          key, it->second, key, value));
  }
  const auto scalar = [&](const char* k) {
    const auto it = ck.scalars.find(k);
    if (it == ck.scalars.end()) throw InputError(fmt::format("resume: the checkpoint lacks state/{}", k));
    return it->second;
  };
  const auto counter = [&](const char* k) {
    const auto it = ck.counters.find(k);
    if (it == ck.counters.end()) throw InputError(fmt::format("resume: the checkpoint lacks state/counter_{}", k));
    return it->second;
  };
  LeesEdwardsBox box(ck.lengths, ck.shearRate, ck.offset);
  box.setShift(ck.shift);
  shearRate_ = scalar("shear_rate");
  diameter_ = scalar("diameter");
  strainEnd_ = scalar("strain_end");
  targetVolume_ = scalar("target_volume");
  solidVolume_ = scalar("solid_volume");
  strain_ = scalar("strain");
  Particles particles = ck.particles;
  if (config_.shaped()) particles.setShapes(config_.shapeN1(), config_.shapeN2());
  engine_ = std::make_unique<DemEngine>(std::move(particles), box, contactParams(config_),
                                        engineOptions(config_, scalar("dt")));
  setupCommon();
  engine_->neighbors().restore(engine_->particles(), ck.neighbor);
  for (const auto& e : ck.contacts) engine_->history().insert(e);
  if (engine_->shapeForces()) {
    const auto it = ck.counters.find("newton_failures");
    engine_->shapeForces()->setTotalFailures(it == ck.counters.end() ? 0 : static_cast<std::size_t>(it->second));
  }
  engine_->setBuilds(static_cast<std::uint64_t>(counter("builds")));
  step_ = counter("step");
  stageStep_ = counter("stage_step");
  shearStep_ = counter("shear_step");
  settled_ = counter("settled");
  nextSnapshot_ = counter("next_snapshot");
  stage_ = static_cast<DemStage>(counter("stage"));
  std::istringstream rs(ck.rng);
  rs >> rng_;
  if (rs.fail()) throw InputError("resume: the checkpoint's random-number state is unreadable");
  series_ = ck.series;
  snapshots_ = ck.snapshots;
  requireAffordable(dt(), engine_->particles().size());
  try {
    engine_->checkState();
  } catch (const NumericalError& e) {
    throw InputError(std::string("resume: the checkpoint's state is unusable: ") + e.what());
  }
  if (!config_.dump.empty()) dump_ = std::make_unique<LammpsDumpWriter>(config_.dump, true);
}

void DemSimulation::setupCommon() {
  const double dt = engine_->dt();
  if (config_.mode == "stress")
    barostat_.emplace(config_.pressure, config_.barostat_gain, config_.barostat_max_rate);
  sampleEvery_ = std::max<std::int64_t>(1, std::llround(config_.sample_strain / (shearRate_ * dt)));
  settleSteps_ = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(1.0 / dt)));
  shearSteps_ = config_.shear_steps;
  if (strainEnd_ == 0.0)
    strainEnd_ = shearSteps_ > 0 ? static_cast<double>(shearSteps_) * shearRate_ * dt : config_.strain_end;
  snapshots_.grains = engine_->particles().size();
  for (std::size_t i = 1; i < engine_->particles().size(); ++i)
    if (engine_->particles().id[i] <= engine_->particles().id[i - 1])
      throw InputError("grain ids must be ascending");  // snapshots are in id order
}

double DemSimulation::packingFraction() const { return solidVolume_ / engine_->box().volume(); }

// After the insertion (and relax-steps): the compression, or at once the shear (compression none).
void DemSimulation::endRelaxation() {
  if (config_.compression == "none") {
    beginShear();
  } else {
    stage_ = DemStage::Compress;
    stageStep_ = 0;
  }
}

void DemSimulation::beginShear() {
  stage_ = DemStage::Shear;
  stageStep_ = 0;
  shearStep_ = 0;
  strain_ = 0.0;
  LeesEdwardsBox& box = engine_->box();
  box.setShearRate(shearRate_);
  Particles& p = engine_->particles();
  for (std::size_t i = 0; i < p.size(); ++i) p.v[i].x() += box.streamingVelocity(p.x[i].y());
  sample();
}

void DemSimulation::advance() {
  if (stage_ == DemStage::Done) return;
  DemEngine& e = *engine_;
  LeesEdwardsBox& box = e.box();
  const double dt = e.dt();
  e.step();
  ++step_;
  ++stageStep_;
  if (stage_ == DemStage::Relax) {
    if (stageStep_ % sampleEvery_ == 0) sample();
    if (stageStep_ >= config_.relax_steps) endRelaxation();
  } else if (stage_ == DemStage::Compress) {
    bool done = false;
    if (barostat_) {
      const double pm = e.pressureMean();
      box.remapLengths(box.lengths() * barostat_->scale(pm, dt), e.particles());
      settled_ = std::abs(pm / config_.pressure - 1.0) < config_.compress_tol ? settled_ + 1 : 0;
      done = settled_ >= settleSteps_;
    } else {
      const double v = box.volume();
      const double exact = std::cbrt(targetVolume_ / v);
      const double s = v > targetVolume_ ? std::max(1.0 - config_.compress_rate * dt, exact)
                                         : std::min(1.0 + config_.compress_rate * dt, exact);
      box.remapLengths(box.lengths() * s, e.particles());
      done = s == exact;
    }
    if (!done && static_cast<double>(stageStep_) * dt > config_.compress_time_max) {
      notes_.push_back(fmt::format("compression did not settle within compress-time-max = {} (phi = {:.4f}, "
                                   "P = {:.4g}); shearing anyway",
                                   config_.compress_time_max, packingFraction(), e.pressureMean()));
      done = true;
    }
    if (stageStep_ % sampleEvery_ == 0) sample();
    if (done) beginShear();
  } else {
    ++shearStep_;
    strain_ = static_cast<double>(shearStep_) * shearRate_ * dt;
    if (barostat_) {
      const double ly = box.lengths().y() * barostat_->scale(e.pressureYY(), dt);
      if (config_.barostat_remap == "none")
        box.setHeight(ly);
      else
        box.remapHeight(ly, e.particles());
    }
    const bool end = shearSteps_ > 0 ? shearStep_ >= shearSteps_ : strain_ >= strainEnd_ * (1.0 - 1e-12);
    if (shearStep_ % sampleEvery_ == 0 || end) sample();
    const std::int64_t nsnap = config_.snapshots;
    if (nextSnapshot_ < nsnap) {
      const double start = shearSteps_ > 0 ? 0.0 : config_.strain_stats;
      const double spacing = (strainEnd_ - start) / static_cast<double>(nsnap);
      if (strain_ >= start + static_cast<double>(nextSnapshot_) * spacing - 1e-9 * spacing) {
        snapshot();
        while (nextSnapshot_ < nsnap && strain_ >= start + static_cast<double>(nextSnapshot_) * spacing - 1e-9 * spacing)
          ++nextSnapshot_;
      }
    }
    if (end) stage_ = DemStage::Done;
  }
  if (dump_ && config_.dump_every > 0 && step_ % config_.dump_every == 0)
    dump_->writeFrame(step_, static_cast<double>(step_) * dt, e.particles(), e.box());
}

void DemSimulation::sample() {
  const DemEngine& e = *engine_;
  e.checkState();
  const Particles& p = e.particles();
  const LeesEdwardsBox& box = e.box();
  const Mat3 P = e.pressureTensor();
  const ContactStatistics& cs = e.contactStatistics();
  const auto [ket, ker] = MomentumControl::kineticEnergies(p, box);
  std::vector<Eigen::Vector3d> u(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) u[i] = p.axis(i);
  const stats::NematicOrder order = stats::nematicOrder(u);
  const double n = static_cast<double>(p.size());
  TimeSeries::Row r{};
  auto set = [&](const char* name, double v) { r[TimeSeries::column(name)] = v; };
  set("strain", strain_);
  set("time", static_cast<double>(step_) * e.dt());
  set("stage", static_cast<double>(static_cast<int>(stage_)));
  set("phi", packingFraction());
  set("Lx", box.lengths().x());
  set("Ly", box.lengths().y());
  set("Lz", box.lengths().z());
  set("Pyy", P(1, 1));
  set("Pxx", P(0, 0));
  set("Pzz", P(2, 2));
  set("sigma_xy", -P(0, 1));
  set("mu_eff", P(1, 1) != 0.0 ? -P(0, 1) / P(1, 1) : std::nan(""));
  set("coordination", 2.0 * static_cast<double>(cs.contacts) / n);
  set("contacts", static_cast<double>(cs.contacts));
  set("sliding_fraction", cs.contacts ? static_cast<double>(cs.sliding) / static_cast<double>(cs.contacts) : 0.0);
  set("ke_trans", ket);
  set("ke_rot", ker);
  set("max_overlap", cs.maxOverlap);
  set("neighbor_builds", static_cast<double>(e.builds()));
  set("newton_failures", static_cast<double>(e.totalNewtonFailures()));  // cumulative
  set("S2", order.S2);
  set("eta_deg", order.eta_deg);
  set("r", order.r);
  series_.append(r);
}

void DemSimulation::snapshot() {
  const Particles& p = engine_->particles();
  if (dump_ && config_.dump_every == 0) dump_->writeFrame(step_, static_cast<double>(step_) * dt(), p, engine_->box());
  snapshots_.strain.push_back(strain_);
  const double inv = 1.0 / shearRate_;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 u = p.axis(i);
    for (int c = 0; c < 3; ++c) {
      snapshots_.orientation.push_back(static_cast<float>(u[c]));
      snapshots_.omega.push_back(static_cast<float>(p.omega[i][c] * inv));
    }
  }
}

DemSimulation::Outcome DemSimulation::run(const DemRunControl& control) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto lastCheckpoint = t0, lastProgress = t0;
  std::int64_t session = 0;
  auto stopNow = [&]() {
    if (!control.checkpointPath.empty()) writeCheckpoint(control.checkpointPath);
    return Outcome::Stopped;
  };
  while (stage_ != DemStage::Done) {
    if (static_cast<double>(step_) * static_cast<double>(engine_->particles().size()) >= config_.max_grain_steps) {
      if (!control.checkpointPath.empty()) writeCheckpoint(control.checkpointPath);
      return Outcome::StepLimit;
    }
    try {
      advance();
    } catch (const NumericalError& e) {
      throw NumericalError(fmt::format("step {} (strain {:.4g}): {}", step_, strain_, e.what()));
    }
    ++session;
    if (stage_ == DemStage::Done) break;
    if ((session & 63) == 0) {
      const auto now = Clock::now();
      if (control.progress && now - lastProgress > std::chrono::milliseconds(250)) {
        lastProgress = now;
        const double elapsed = std::chrono::duration<double>(now - t0).count();
        const double rate = static_cast<double>(session) / std::max(elapsed, 1e-9);
        double left = -1.0;
        if (stage_ == DemStage::Shear) {
          const double remaining = shearSteps_ > 0 ? static_cast<double>(shearSteps_ - shearStep_)
                                                   : (strainEnd_ - strain_) / (shearRate_ * dt());
          left = remaining / rate;
        }
        control.progress(DemProgress{stage_, strain_, strainEnd_, packingFraction(), engine_->pressureYY(), rate, left,
                                     step_});
      }
      if (control.checkpointInterval > 0.0 && !control.checkpointPath.empty() &&
          std::chrono::duration<double>(now - lastCheckpoint).count() >= control.checkpointInterval) {
        writeCheckpoint(control.checkpointPath);
        lastCheckpoint = now;
      }
    }
    if (control.stopRequested && control.stopRequested()) return stopNow();
    if (control.stopAfterSteps > 0 && session >= control.stopAfterSteps) return stopNow();
  }
  return Outcome::Finished;
}

CheckpointData DemSimulation::checkpointData() const {
  CheckpointData d;
  d.config = configMap(config_);
  const DemEngine& e = *engine_;
  d.particles = e.particles();
  d.lengths = e.box().lengths();
  d.offset = e.box().offset();
  d.shift = e.box().shift();
  d.shearRate = e.box().shearRate();
  d.neighbor = e.neighbors().buildState();
  d.contacts = e.history().entries();
  d.scalars = {{"dt", e.dt()},
               {"shear_rate", shearRate_},
               {"diameter", diameter_},
               {"strain_end", strainEnd_},
               {"target_volume", targetVolume_},
               {"solid_volume", solidVolume_},
               {"strain", strain_}};
  d.counters = {{"builds", static_cast<std::int64_t>(e.builds())},
                {"step", step_},
                {"stage_step", stageStep_},
                {"shear_step", shearStep_},
                {"settled", settled_},
                {"next_snapshot", nextSnapshot_},
                {"stage", static_cast<std::int64_t>(stage_)},
                {"newton_failures", static_cast<std::int64_t>(e.totalNewtonFailures())}};
  std::ostringstream rs;
  rs << rng_;
  d.rng = rs.str();
  d.series = series_;
  d.snapshots = snapshots_;
  return d;
}

void DemSimulation::writeResults(io::H5Output& out) const {
  const Particles& p = engine_->particles();
  const std::size_t n = p.size();
  out.write("grains/id", std::vector<std::int64_t>(p.id.begin(), p.id.end()));
  std::vector<double> axes(3 * n);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) axes[3 * i + static_cast<std::size_t>(c)] = p.semiAxes[i][c];
  out.write("grains/semi_axes", axes, {n, 3});
  out.write("grains/mass", p.mass);
  series_.write(out, "timeseries");
  out.write("snapshots/strain", snapshots_.strain);
  out.write("snapshots/orientation", snapshots_.orientation, {snapshots_.frames(), n, 3});
  out.write("snapshots/omega", snapshots_.omega, {snapshots_.frames(), n, 3});
  out.write("run/dt", engine_->dt());
  out.write("run/shear_rate", shearRate_);
  out.write("run/diameter", diameter_);
  out.write("run/steps", static_cast<std::int64_t>(step_));
  out.write("run/neighbor_builds", static_cast<std::int64_t>(engine_->builds()));
  out.write("run/strain", strain_);
  out.write("run/newton_failures", static_cast<std::int64_t>(engine_->totalNewtonFailures()));
  out.attribute("/run", "diameter_convention", config_.diameter_convention);
}

}  // namespace granlc::dem
