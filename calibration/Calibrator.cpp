#include "calibration/Calibrator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include "calibration/Diagnostics.hpp"
#include "calibration/DriveFit.hpp"
#include "calibration/DriveSwitchFit.hpp"
#include "calibration/JointDriveFit.hpp"
#include "calibration/TubeModelFit.hpp"
#include "calibration/TwoStateFit.hpp"
#include "core/Error.hpp"
#include "solver/SmoluchowskiSolver.hpp"
#include "solver/model/ModelNames.hpp"
#include "solver/model/TwoStateSwitch.hpp"
#include "stats/NonlinearLeastSquares.hpp"

namespace granlc::calibration {

namespace {
Estimate estimateOf(const FitResult& r, const std::string& name) {
  const auto [lo, hi] = r.confidenceInterval(name, 0.95);
  return {r.value(name), r.error(name), lo, hi};
}

bool sameAlpha(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a)); }

// Groups of run indices by aspect ratio (sorted).
std::vector<std::pair<double, std::vector<std::size_t>>> byAlpha(const std::vector<RunSummary>& runs) {
  std::vector<std::pair<double, std::vector<std::size_t>>> g;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    auto it = std::find_if(g.begin(), g.end(), [&](const auto& e) { return sameAlpha(e.first, runs[i].alpha); });
    if (it == g.end()) g.push_back({runs[i].alpha, {i}});
    else it->second.push_back(i);
  }
  std::sort(g.begin(), g.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  return g;
}

// The calibrated continuum model at a run's point (α, μp, its measured φ, started at its
// director), with the table's closures there: the compare-model solve and, with the drive
// and L replaced, the joint drive fit's model of the run.
solver::SolveConfig modelAtRun(const RunSummary& r, const CalibrationTable& t, const CalibratorOptions& o, int lMax) {
  solver::SolveConfig m;
  m.shape = r.solverShape();
  m.kernel = o.kernel;
  m.alpha = r.alpha;
  m.mu = r.mu;
  m.phi = r.phi;
  m.tail_tol = o.tailTol;
  m.l_max = lMax;
  m.initial_angle = std::clamp(r.eta_deg, -89.0, 89.0);
  t.apply(m, true, true);  // the run's own director, not the table's interpolation
  return m;
}

std::string list(const std::vector<double>& v) {
  std::string s;
  for (double x : v) s += (s.empty() ? "" : ", ") + fmt::format("{:g}", x);
  return s;
}
}  // namespace

Calibrator::Calibrator(CalibratorOptions options, Progress progress)
    : options_(std::move(options)), progress_(std::move(progress)) {}

void Calibrator::check(const std::vector<RunSummary>& runs) {
  if (runs.empty()) throw InputError("calibrate: no DEM runs given");
  for (const auto& r : runs) {
    if (r.shape != runs.front().shape)
      throw InputError(fmt::format("calibrate: runs with mismatched shapes: {} is shape {}, {} is shape {}",
                                   runs.front().path, runs.front().shape, r.path, r.shape));
    if (r.diameter_convention != runs.front().diameter_convention)
      throw InputError(fmt::format("calibrate: runs with mismatched diameter conventions: {} uses {}, {} uses {}",
                                   runs.front().path, runs.front().diameter_convention, r.path, r.diameter_convention));
    auto need = [&](bool ok, const std::string& what, double v) {
      if (!ok) throw InputError(fmt::format("{}: {} = {} is not usable for the calibration", r.path, what, v));
    };
    need(std::isfinite(r.phi) && r.phi > 0 && r.phi < 1, "phi", r.phi);
    need(std::isfinite(r.S2), "S2", r.S2);
    need(std::isfinite(r.omega_tilde), "omega_tilde", r.omega_tilde);
    if (!(std::isfinite(r.dr) && r.dr > 0))
      throw InputError(fmt::format("{}: D_r not measured (dr = {}): the statistics window is too short for the "
                                   "initial decay rate of the autocorrelation; run longer (strain-end - strain-stats) or re-measure with "
                                   "`granlc analyze` over a longer window",
                                   r.path, r.dr));
    need(std::isfinite(r.alpha) && r.alpha >= 1, "alpha", r.alpha);
    need(std::isfinite(r.mu) && r.mu >= 0, "mu", r.mu);
  }
  for (const auto& [alpha, idx] : byAlpha(runs)) {
    std::set<double> mus;
    for (auto i : idx) mus.insert(runs[i].mu);
    if (static_cast<int>(mus.size()) < TwoStateFit::kMinimumFrictionValues) {
      throw ParameterError("mu",
                           fmt::format("at least {} distinct values per aspect ratio for the two-state fit",
                                       TwoStateFit::kMinimumFrictionValues),
                           fmt::format("{} at alpha = {:g} (mu = {}; from {} runs)", mus.size(), alpha,
                                       list(std::vector<double>(mus.begin(), mus.end())), idx.size()));
    }
  }
}

namespace {

// The steps 2–5 of Calibrator::calibrate (calibration/Calibrator.hpp), with the per-run
// results that later steps read: the drive fits (step 2), whether each run identifies its
// drive, and the switch weight S(μp) of its aspect ratio (step 3).
class CalibrationSteps {
 public:
  CalibrationSteps(const std::vector<RunSummary>& runs, const CalibratorOptions& options,
                   const Calibrator::Progress& progress, std::vector<std::string>& warnings)
      : runs_(runs), options_(options), progress_(progress), warnings_(warnings), n_(runs.size()),
        drive_(n_), driveL_(n_, 0), profiles_(n_), S_(n_, 0.0), identified_(n_) {}

  CalibrationTable run() {
    t_.shape = runs_.front().shape;
    for (std::size_t i = 0; i < n_; ++i) fitDrive(i);
    markIdentified();
    for (const auto& [alpha, idx] : byAlpha(runs_)) t_.entries.push_back(fitSwitch(alpha, idx));
    fitTubeModels();
    if (options_.driveStates != "switch")
      for (auto& a : t_.entries) fitJointDrive(a);
    for (std::size_t i = 0; i < n_; ++i) recordRun(i);
    return std::move(t_);
  }

 private:
  void log(const std::string& s) const {
    if (progress_) progress_(s);
  }

  // Step 2: the run's own closures (constant D̃_r = its measured one) for its drive fit.
  solver::SolveConfig driveFitBase(const RunSummary& r) const {
    solver::SolveConfig base;
    base.shape = r.solverShape();
    base.alpha = r.alpha;
    base.phi = r.phi;
    base.kernel = options_.kernel;
    base.diffusivity = solver::names::kConstant;
    base.dr = r.dr;
    base.drive = solver::names::kEmpirical;
    base.tail_tol = options_.tailTol;
    base.l_max = options_.lMax;
    base.initial_angle = std::clamp(r.eta_deg, -89.0, 89.0);
    base.max_strain = options_.fitMaxStrain;
    return base;
  }

  // Step 2: the data a drive fit matches: ω̃(ϑ), and S2 and η as two further residuals.
  DriveFit::Profile driveFitProfile(const RunSummary& r) const {
    DriveFit::Profile p{r.profile_theta_deg, r.profile_omega, r.profile_err};
    if (options_.fitDirector) {  // S2 and η as two further residuals (DriveFit::Profile)
      p.S2 = r.S2;
      p.S2_err = std::max(r.S2_err, options_.directorS2ErrorFloor);
      p.eta_deg = r.eta_deg;
      p.eta_err = std::max(r.eta_err, options_.directorEtaErrorFloor);
    }
    return p;
  }

  // Step 2: the fit's truncation: options.L, or an automatic solve at the initial guess.
  int driveFitL(solver::SolveConfig base, const DriveFit::Profile& p, const DriveFit::State& st) const {
    if (options_.L > 0) return options_.L;
    base.L = 2;  // placeholder for the guess (no solve)
    const auto g = DriveFit(base).initialGuess(p, st);
    solver::SolveConfig probe = base;
    probe.L = 0;
    probe.c0 = g.c0;
    probe.c2 = g.c2;
    probe.s2 = g.s2;
    return solver::SmoluchowskiSolver(probe).solve().L;
  }

  // Step 2: the drive coefficients of run i; errors name the run's file.
  void fitDrive(std::size_t i) {
    const RunSummary& r = runs_[i];
    solver::SolveConfig base = driveFitBase(r);
    const DriveFit::Profile p = driveFitProfile(r);
    const DriveFit::State st{r.S2, r.eta_deg};
    try {
      const int L = driveFitL(base, p, st);
      base.L = L;
      driveL_[i] = L;
      profiles_[i] = p;
      DriveFit::Options fo;
      fo.profileOffset = options_.profileOffset;
      DriveFit fit(base, fo);
      if (options_.startJitter > 0.0) {
        std::mt19937_64 rng(static_cast<std::uint64_t>(options_.startSeed) * 1000003u + i);
        std::uniform_real_distribution<double> u(-options_.startJitter, options_.startJitter);
        solver::DriveCoefficients start = fit.initialGuess(p, st);
        start.c0 += u(rng);
        start.c2 += u(rng);
        start.s2 += u(rng);
        drive_[i] = fit.fit(p, start);
      } else {
        drive_[i] = fit.fit(p, st);
      }
      const FitResult& d = drive_[i];
      log(fmt::format("{}: alpha {:g}, mu {:g}: c0 = {:.4f} +- {:.4f}, c2 = {:.4f} +- {:.4f}, s2 = {:.4f} +- {:.4f} "
                      "(L = {}, chi2/dof = {:.3g}, {} solves)",
                      r.path, r.alpha, r.mu, d.value("c0"), d.error("c0"), d.value("c2"), d.error("c2"),
                      d.value("s2"), d.error("s2"), L, d.reducedChi2(), fit.solves()));
      if (!d.converged) warnings_.push_back(r.path + ": the drive fit did not converge");
    } catch (const InputError& e) {
      throw InputError(r.path + ": " + e.what());
    } catch (const NumericalError& e) {
      throw NumericalError(r.path + ": " + e.what());
    }
  }

  // Step 3: which runs identify their drive alone (DriveSwitchFit::identified).
  void markIdentified() {
    for (std::size_t i = 0; i < n_; ++i) {
      // a fit that did not converge anchors nothing: its covariance is not that of a minimum
      identified_[i] = drive_[i].converged && DriveSwitchFit::identified(drive_[i], options_.identifiedRatio);
      if (!identified_[i])
        log(fmt::format("{}: drive not identified by the run alone (|c| = {:.3g} within {:g} of its largest standard "
                        "error)",
                        runs_[i].path, DriveSwitchFit::coefficients(drive_[i]).norm(), options_.identifiedRatio));
    }
  }

  // Step 3: the two-state fit of ω̃(μp) at one aspect ratio (runs idx).
  AspectRatioCalibration fitTwoState(double alpha, const std::vector<std::size_t>& idx) {
    std::vector<double> mu, om, sig;
    bool haveSigma = true;
    for (auto i : idx) {
      mu.push_back(runs_[i].mu);
      om.push_back(runs_[i].omega_tilde);
      sig.push_back(runs_[i].omega_tilde_err);
      haveSigma = haveSigma && std::isfinite(runs_[i].omega_tilde_err) && runs_[i].omega_tilde_err > 0;
    }
    if (!haveSigma)
      warnings_.push_back(fmt::format("alpha = {:g}: omega_tilde_err missing; two-state errors from residuals", alpha));
    const FitResult ts = TwoStateFit::fit(mu, om, haveSigma ? sig : std::vector<double>{});
    AspectRatioCalibration a;
    a.alpha = alpha;
    a.omega0 = estimateOf(ts, "omega_0");
    a.omegaInf = estimateOf(ts, "omega_inf");
    a.muT = estimateOf(ts, "mu_t");
    a.k = estimateOf(ts, "k");
    log(fmt::format("alpha {:g}: two-state omega~: omega_0 = {:.4f}, omega_inf = {:.4f}, mu_t = {:.4g} +- {:.2g}, "
                    "k = {:.3f} +- {:.3f}",
                    alpha, a.omega0.value, a.omegaInf.value, a.muT.value, a.muT.error, a.k.value, a.k.error));
    return a;
  }

  // Step 3: the runs of idx whose coefficients enter the switch fit; with anchored drive
  // states, the identified ones when at least two are.
  std::vector<std::size_t> switchFitRuns(double alpha, const std::vector<std::size_t>& idx) {
    std::vector<std::size_t> used;
    if (options_.driveStates == "anchored") {
      for (auto i : idx)
        if (identified_[i]) used.push_back(i);
      if (used.size() == idx.size()) {
        log(fmt::format("alpha {:g}: every run's drive is identified; the switch fit of its coefficients stands", alpha));
      } else if (used.size() < 2) {
        warnings_.push_back(fmt::format("alpha = {:g}: only {} of {} runs have an identified drive; the anchored fit "
                                        "starts from the switch fit of all runs' coefficients",
                                        alpha, used.size(), idx.size()));
        used = idx;
      }
    }
    if (used.empty()) used = idx;
    return used;
  }

  // Step 3 at one aspect ratio: the two-state switch, then the switch applied to the drive
  // coefficients (calibration/DriveSwitchFit.hpp).
  AspectRatioCalibration fitSwitch(double alpha, const std::vector<std::size_t>& idx) {
    AspectRatioCalibration a = fitTwoState(alpha, idx);
    const solver::TwoStateSwitch sw{a.muT.value, a.k.value};
    for (auto i : idx) S_[i] = sw.weight(runs_[i].mu);
    const std::vector<std::size_t> used = switchFitRuns(alpha, idx);
    std::vector<double> Si;
    std::vector<FitResult> di;
    for (auto i : used) {
      Si.push_back(S_[i]);
      di.push_back(drive_[i]);
    }
    const DriveSwitchFit::Result sf = DriveSwitchFit::fit(Si, di, fmt::format("alpha = {:g}", alpha));
    for (std::size_t r : sf.diagonalFallback)
      warnings_.push_back(runs_[used[r]].path + ": drive-fit covariance unusable; the switch fit uses its standard "
                                                "errors only");
    for (const std::string c : {"c0", "c2", "s2"}) {
      a.low[c] = estimateOf(sf.fit, c + "_low");
      a.high[c] = estimateOf(sf.fit, c + "_high");
    }
    // joint covariance in the table's order (names of sf.fit: c0_low, c2_low, s2_low, c0_high, ...)
    const std::vector<std::string> order = {"c0_low", "c2_low", "s2_low", "c0_high", "c2_high", "s2_high"};
    std::vector<Eigen::Index> at;
    for (const auto& name : order) at.push_back(static_cast<Eigen::Index>(sf.fit.index(name)));
    a.driveCovariance.resize(36);
    for (std::size_t r = 0; r < 6; ++r)
      for (std::size_t c = 0; c < 6; ++c) a.driveCovariance[6 * r + c] = sf.fit.covariance(at[r], at[c]);
    return a;
  }

  // Step 4: the tube model on the runs at low (S < 1/2) or high friction.
  void fitTubeModel(bool high) {
    std::vector<TubeModelFit::Point> pts;
    bool sigma = true;
    for (std::size_t i = 0; i < n_; ++i)
      if ((S_[i] >= 0.5) == high) {
        pts.push_back({runs_[i].alpha, runs_[i].phi, runs_[i].S2, runs_[i].dr, runs_[i].dr_err});
        sigma = sigma && std::isfinite(runs_[i].dr_err) && runs_[i].dr_err > 0;
      }
    const std::string which = high ? "high" : "low";
    if (pts.size() < 3)
      throw InputError(fmt::format("calibrate: the tube-model fit at {} friction (runs with S(mu) {} 1/2) needs at least "
                                   "3 runs, got {}",
                                   which, high ? ">=" : "<", pts.size()));
    if (!sigma)
      for (auto& p : pts) p.sigma.reset();
    const FitResult tf = TubeModelFit::fit(pts);
    TubeCalibration& tc = high ? t_.tubeHigh : t_.tubeLow;
    tc.cd = estimateOf(tf, "C_D");
    tc.nu = estimateOf(tf, "nu");
    tc.points = static_cast<int>(pts.size());
    log(fmt::format("tube model at {} friction ({} runs): C_D = {:.4g} [{:.4g}, {:.4g}], nu = {:.4f} [{:.4f}, {:.4f}]",
                    which, pts.size(), tc.cd.value, tc.cd.lo, tc.cd.hi, tc.nu.value, tc.nu.lo, tc.nu.hi));
  }

  // Step 4: both tube fits; their C_D, ν are every aspect ratio's cd/nu low/high.
  void fitTubeModels() {
    for (const bool high : {false, true}) fitTubeModel(high);
    for (auto& a : t_.entries) {
      a.low["cd"] = t_.tubeLow.cd;
      a.high["cd"] = t_.tubeHigh.cd;
      a.low["nu"] = t_.tubeLow.nu;
      a.high["nu"] = t_.tubeHigh.nu;
    }
  }

  // Step 4b at one aspect ratio: the runs fitted by their data (jr) and, with anchored
  // drive states, the identified ones by their coefficients (anchors).
  void jointDriveFitInputs(const AspectRatioCalibration& a, bool anchored, std::vector<JointDriveFit::Run>& jr,
                           std::vector<JointDriveFit::Anchor>& anchors) const {
    for (std::size_t i = 0; i < n_; ++i) {
      if (!sameAlpha(runs_[i].alpha, a.alpha)) continue;
      const RunSummary& r = runs_[i];
      const auto w = DriveSwitchFit::whitening(drive_[i]);
      if (anchored && identified_[i] && w) {
        anchors.push_back({r.path, DriveSwitchFit::coefficients(drive_[i]), *w, S_[i]});
        continue;
      }
      JointDriveFit::Run run;
      run.name = r.path;
      // closures at (α, μp): switched C_D, ν; the drive is the fit's
      run.base = modelAtRun(r, t_, options_, options_.lMax);
      run.base.friction_switch = false;
      run.base.L = driveL_[i];
      run.profile = profiles_[i];
      run.S = S_[i];
      jr.push_back(std::move(run));
    }
  }

  // Step 4b: the drive states of one aspect ratio by JointDriveFit (calibration/JointDriveFit.hpp),
  // from step 3, each model run with its calibrated closures (tube D̃_r of step 4).
  void fitJointDrive(AspectRatioCalibration& a) {
    const bool anchored = options_.driveStates == "anchored";
    std::vector<JointDriveFit::Run> jr;
    std::vector<JointDriveFit::Anchor> anchors;
    jointDriveFitInputs(a, anchored, jr, anchors);
    if (anchored && jr.empty()) return;  // every run identified: step 3 stands
    Eigen::Matrix<double, 6, 1> start;
    start << a.low["c0"].value, a.low["c2"].value, a.low["s2"].value, a.high["c0"].value, a.high["c2"].value,
        a.high["s2"].value;
    const std::string method = anchored ? "anchored drive fit" : "joint drive fit";
    JointDriveFit::Options jointOptions;
    jointOptions.maxStrain = options_.fitMaxStrain;
    try {
      const JointDriveFit::Result jf =
          JointDriveFit::fit(jr, anchors, start, fmt::format("alpha = {:g}", a.alpha), jointOptions);
      for (const std::string c : {"c0", "c2", "s2"}) {
        a.low[c] = estimateOf(jf.fit, c + "_low");
        a.high[c] = estimateOf(jf.fit, c + "_high");
      }
      for (std::size_t r = 0; r < 6; ++r)
        for (std::size_t c = 0; c < 6; ++c)
          a.driveCovariance[6 * r + c] = jf.fit.covariance(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c));
      log(fmt::format("alpha {:g}: {}: low (c0, c2, s2) = ({:.4f}, {:.4f}, {:.4f}), high = ({:.4f}, {:.4f}, "
                      "{:.4f}), chi2/dof = {:.3g} ({} of {} runs by their data, {} by their coefficients, {} "
                      "pass(es), {} solves)",
                      a.alpha, method, a.low["c0"].value, a.low["c2"].value, a.low["s2"].value, a.high["c0"].value,
                      a.high["c2"].value, a.high["s2"].value, jf.fit.reducedChi2(), jr.size() - jf.excluded.size(),
                      jr.size(), anchors.size(), jf.passes, jf.solves));
      for (std::size_t r : jf.excluded)
        warnings_.push_back(fmt::format("{}: left out of the {} of alpha = {:g} (no steady state at its start)",
                                        jr[r].name, method, a.alpha));
      if (!jf.fit.converged) warnings_.push_back(fmt::format("alpha = {:g}: the {} did not converge", a.alpha, method));
    } catch (const NumericalError& e) {
      warnings_.push_back(fmt::format("alpha = {:g}: {} not possible ({}); the table keeps the switch fit of the "
                                      "{}per-run coefficients",
                                      a.alpha, method, e.what(), anchored ? "identified " : ""));
    }
  }

  // Step 5: the diagnostics' input of a run (the solver kernel resolved by its shape).
  DiagnosticsInput diagnosticsInput(const RunSummary& r) const {
    DiagnosticsInput din;
    din.kernel = solver::resolveKernel(options_.kernel, r.solverShape());
    din.alpha = r.alpha;
    din.phi = r.phi;
    din.omega_tilde = r.omega_tilde;
    din.dr = r.dr;
    din.S2 = r.S2;
    din.f_tilde = r.f_tilde;
    return din;
  }

  // Step 5, compare-model: the calibrated continuum solution at the run, into its record
  // and the diagnostics' model f̃(θ).
  void compareModel(const RunSummary& r, DiagnosticsInput& din, RunRecord& rec) {
    solver::SolveConfig m = modelAtRun(r, t_, options_, std::max(options_.lMax, 24));
    m.bins = static_cast<int>(r.f_tilde.bins());
    const auto sr = solver::SmoluchowskiSolver(m).solve();
    din.f_tilde_model = solver::PolarDistribution{solver::uniformPolarEdges(m.bins), sr.observables.f_tilde};
    rec.values["model_S2"] = sr.observables.order.S2;
    rec.values["model_eta_deg"] = sr.observables.order.eta_deg;
    rec.values["model_omega_tilde"] = sr.observables.omega_tilde;
    rec.values["model_dr"] = sr.observables.dr;
    rec.model_status = sr.steady.status;
    if (sr.steady.status != solver::SteadyStatus::Steady)
      warnings_.push_back(fmt::format("{}: calibrated model status {}", r.path, toString(sr.steady.status)));
  }

  // Step 5: run i's φ-table entry and record (measured values, fits, diagnostics).
  void recordRun(std::size_t i) {
    const RunSummary& r = runs_[i];
    t_.phiTable.push_back({r.alpha, r.mu, r.phi, r.phi_err});
    DiagnosticsInput din = diagnosticsInput(r);
    t_.runs.push_back({});
    RunRecord& rec = t_.runs.back();
    if (options_.compareModel) compareModel(r, din, rec);
    const DiagnosticsResult d = Diagnostics::compute(din);
    rec.path = r.path;
    rec.config_toml = r.config_toml;
    auto& v = rec.values;
    v["alpha"] = r.alpha;
    v["mu"] = r.mu;
    v["phi"] = r.phi;
    v["phi_err"] = r.phi_err;
    v["S2"] = r.S2;
    v["S2_err"] = r.S2_err;
    v["eta_deg"] = r.eta_deg;
    v["r"] = r.r;
    v["omega_tilde"] = r.omega_tilde;
    v["omega_tilde_err"] = r.omega_tilde_err;
    v["dr"] = r.dr;
    v["dr_err"] = r.dr_err;
    v["switch_S"] = S_[i];
    for (const std::string c : {"c0", "c2", "s2"}) {
      v[c] = drive_[i].value(c);
      v[c + "_err"] = drive_[i].error(c);
    }
    v["drive_chi2_dof"] = drive_[i].reducedChi2();
    v["drive_identified"] = identified_[i] ? 1.0 : 0.0;  // DriveSwitchFit::identified
    if (options_.profileOffset) {
      v["omega_offset"] = drive_[i].value("offset");
      v["omega_offset_err"] = drive_[i].error("offset");
    }
    v["S2eq"] = d.S2eq;
    v["Pi"] = d.Pi ? *d.Pi : NAN;
    v["Pe"] = d.Pe;
    v["relative_deviation"] = d.relative_deviation ? *d.relative_deviation : NAN;
    v["sqrt_jsd_equilibrium"] = d.sqrt_jsd_equilibrium ? *d.sqrt_jsd_equilibrium : NAN;
    v["sqrt_jsd_model"] = d.sqrt_jsd_model ? *d.sqrt_jsd_model : NAN;
  }

  const std::vector<RunSummary>& runs_;
  const CalibratorOptions& options_;
  const Calibrator::Progress& progress_;
  std::vector<std::string>& warnings_;
  const std::size_t n_;
  CalibrationTable t_;
  std::vector<FitResult> drive_;            // step 2, per run
  std::vector<int> driveL_;                 // step 2: the truncation of each drive fit
  std::vector<DriveFit::Profile> profiles_;  // step 2: the data each drive fit matched
  std::vector<double> S_;                   // step 3: switch weight S(μp) of each run
  std::vector<bool> identified_;            // step 3: DriveSwitchFit::identified
};

}  // namespace

CalibrationTable Calibrator::calibrate(const std::vector<RunSummary>& runs) {
  check(runs);
  if (options_.driveStates != "anchored" && options_.driveStates != "switch" && options_.driveStates != "joint")
    throw ParameterError("drive-states", "one of anchored, switch, joint", options_.driveStates);
  if (!(options_.fitMaxStrain > 0.0))
    throw ParameterError("fit-max-strain", "> 0", fmt::format("{}", options_.fitMaxStrain));
  if (!(options_.identifiedRatio > 0.0))
    throw ParameterError("identified-ratio", "> 0", fmt::format("{}", options_.identifiedRatio));
  return CalibrationSteps(runs, options_, progress_, warnings).run();
}

}  // namespace granlc::calibration
