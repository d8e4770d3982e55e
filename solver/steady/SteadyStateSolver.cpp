#include "solver/steady/SteadyStateSolver.hpp"

#include <algorithm>
#include <cmath>

#include "core/Error.hpp"
#include "stats/NematicTensor.hpp"
#include "solver/steady/StabilityCheck.hpp"
#include "solver/steady/SparsePreconditioner.hpp"
#include "solver/steady/SteadyResidual.hpp"
#include "solver/observe/Observables.hpp"

namespace granlc::solver {

namespace {
double norm2(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return std::sqrt(s);
}

// Unwrapped director angle history: the director is head–tail symmetric, so η has period 180°.
struct DirectorWatch {
  double last = 0.0, unwrapped = 0.0, start = 0.0;
  bool first = true;
  std::vector<double> halfTurnStrains;  // strains at which |unwrapped − start| passed k·180°
  void add(double gamma, double eta) {
    if (first) {
      last = eta;
      unwrapped = start = eta;
      first = false;
      return;
    }
    double d = eta - last;
    if (d > 90.0) d -= 180.0;
    if (d < -90.0) d += 180.0;
    unwrapped += d;
    last = eta;
    const auto turns = static_cast<std::size_t>(std::floor(std::abs(unwrapped - start) / 180.0));
    while (halfTurnStrains.size() < turns) halfTurnStrains.push_back(gamma);
  }
  bool tumbling() const { return halfTurnStrains.size() >= 3; }
  double period() const {
    const std::size_t n = halfTurnStrains.size();
    return n >= 2 ? (halfTurnStrains[n - 1] - halfTurnStrains[0]) / static_cast<double>(n - 1) : 0.0;
  }
};

// Wagging: the director angle keeps oscillating with a sustained amplitude over the last
// half of the history (a damped oscillation on its way to a steady state is not wagging).
bool wagging(const SteadyResult& r, double& period) {
  const std::size_t n = r.history_eta.size();
  if (n < 20) return false;
  const std::size_t from = n - n / 2;
  const auto& eta = r.history_eta;
  const auto [mn, mx] = std::minmax_element(eta.begin() + static_cast<long>(from), eta.end());
  if (*mx - *mn < 0.5) return false;
  std::vector<double> peakStrain, swing;
  double lastPeak = 0.0;
  bool havePeak = false;
  for (std::size_t i = from + 1; i + 1 < n; ++i) {
    if (eta[i] > eta[i - 1] && eta[i] >= eta[i + 1]) {
      peakStrain.push_back(r.history_strain[i]);
      lastPeak = eta[i];
      havePeak = true;
    } else if (havePeak && eta[i] < eta[i - 1] && eta[i] <= eta[i + 1]) {
      swing.push_back(lastPeak - eta[i]);  // a maximum minus the following minimum
      havePeak = false;
    }
  }
  if (peakStrain.size() < 2 || swing.size() < 2) return false;
  if (swing.back() < 0.9 * swing.front()) return false;  // decaying: not sustained
  period = (peakStrain.back() - peakStrain.front()) / static_cast<double>(peakStrain.size() - 1);
  return true;
}
// The stability of Newton's answer y from the sparse factorisation pc holds (StabilityCheck.hpp,
// arnoldiStability). That factorisation belongs to the state of Newton's last set-up; it is
// used as it is when that state lies within kReuseDistance (relative, 2-norm) of y and the
// verdict is not marginal (|rate| ≥ kMarginalRate); otherwise the Jacobian is refactorised
// at y first (the symbolic analysis is Newton's). nullopt without a converged verdict.
constexpr double kReuseDistance = 1e-6;
constexpr double kMarginalRate = 1e-4;

std::optional<StabilityReport> judgeStability(SmoluchowskiPreconditioner& pc, const std::vector<double>& setupState,
                                              const std::vector<double>& y) {
  auto arnoldi = [&pc, &y] {
    return arnoldiStability([&pc](const double* r, double* z) { pc.solve(r, z); }, y.size());
  };
  double d = setupState.size() == y.size() ? 0.0 : INFINITY;
  for (std::size_t i = 0; i < setupState.size() && setupState.size() == y.size(); ++i)
    d += (y[i] - setupState[i]) * (y[i] - setupState[i]);
  try {
    if (std::sqrt(d) <= kReuseDistance * norm2(y)) {
      StabilityReport rep = arnoldi();
      if (rep.converged > 0 && std::abs(rep.rate) >= kMarginalRate) return rep;
    }
    pc.setupSteady(y.data(), {});
    StabilityReport rep = arnoldi();
    if (rep.converged > 0) return rep;
  } catch (const NumericalError&) {
    // No verdict from the held factorisation (nearly singular): checkStability decides.
  }
  return std::nullopt;
}

// Puts the history of an earlier stage (before) in front of r's.
void prependHistory(SteadyResult& r, const SteadyResult& before) {
  r.history_strain.insert(r.history_strain.begin(), before.history_strain.begin(), before.history_strain.end());
  r.history_S2.insert(r.history_S2.begin(), before.history_S2.begin(), before.history_S2.end());
  r.history_eta.insert(r.history_eta.begin(), before.history_eta.begin(), before.history_eta.end());
}
}  // namespace

double SteadyStateSolver::relativeRate(SmoluchowskiProblem& problem, const std::vector<double>& y) {
  std::vector<double> d(y.size());
  problem.rhs(0.0, y.data(), d.data());
  return norm2(d) / (problem.diffusivity(y.data()) * norm2(y));
}

SteadyResult SteadyStateSolver::run(SmoluchowskiProblem& problem, const std::vector<double>& y0) const {
  if (options_.method != SteadyOptions::Method::Kinsol || options_.fixed_strain > 0.0) return integrate(problem, y0);
  // KINSOL straight from the initial state (Newton with the exact sparse Jacobian converges
  // in a few iterations from a nematic start). A Newton step may still land on another
  // branch — the isotropic state is an exact steady state — so an isotropic answer from an
  // ordered start is not accepted.
  SteadyResult direct;
  std::vector<double> y = y0;
  const double s2Start = stats::nematicOrder(problem.secondMoment(y0.data())).S2;
  if (solveKinsol(problem, y, direct)) {
    const stats::NematicOrder q = stats::nematicOrder(problem.secondMoment(y.data()));
    if (!(s2Start > 1e-2 && q.S2 < 1e-6)) {
      StabilityReport rep;
      if (acceptable(problem, y, direct, &rep)) {
        direct.method = "kinsol";
        direct.history_strain = {options_.strain_offset};
        direct.history_S2 = {q.S2};
        direct.history_eta = {q.eta_deg};
        direct.strain = options_.strain_offset;
        return direct;
      }
      // A saddle: leave it along its unstable direction rather than restart from y0 — except
      // in a gradient flow, where a kick near the neutral rotations would only turn the
      // director: the fallback restarts from y0 there.
      if (problem.gradientFlow()) return runFallback(problem, y0, direct.rejected_unstable);
      SteadyResult out = leave(problem, y, rep, direct.rejected_unstable, 0, options_.strain_offset);
      out.rhs_evals += direct.rhs_evals;
      return out;
    }
  }
  return runFallback(problem, y0, direct.rejected_unstable);
}

bool SteadyStateSolver::newton(SmoluchowskiProblem& problem, std::vector<double>& y, SteadyResult& out) const {
  const double s2Start = stats::nematicOrder(problem.secondMoment(y.data())).S2;
  std::vector<double> trial = y;
  if (!solveKinsol(problem, trial, out)) return false;
  const stats::NematicOrder q = stats::nematicOrder(problem.secondMoment(trial.data()));
  if (s2Start > 1e-2 && q.S2 < 1e-6) return false;
  if (!acceptable(problem, trial, out)) return false;
  out.method = "kinsol";
  out.history_strain = {options_.strain_offset};
  out.history_S2 = {q.S2};
  out.history_eta = {q.eta_deg};
  out.strain = options_.strain_offset;
  y = std::move(trial);
  return true;
}

SteadyResult SteadyStateSolver::leave(SmoluchowskiProblem& problem, const std::vector<double>& saddle,
                                      const StabilityReport& report, int rejected) const {
  return leave(problem, saddle, report, rejected, 0, options_.strain_offset);
}

SteadyResult SteadyStateSolver::leave(SmoluchowskiProblem& problem, const std::vector<double>& saddle,
                                      const StabilityReport& report, int rejected, int escapes,
                                      double strain) const {
  std::vector<double> y = saddle;
  if (report.direction.size() == y.size()) {
    const double kick = options_.escape_kick * norm2(saddle);
    for (std::size_t i = 1; i < y.size(); ++i) y[i] += kick * report.direction[i];
  }
  SteadyOptions from = options_;
  from.strain_offset = strain;
  return SteadyStateSolver(from).runFallback(problem, y, rejected, escapes + 1);
}

SteadyResult SteadyStateSolver::runFallback(SmoluchowskiProblem& problem, const std::vector<double>& y0,
                                            int rejected) const {
  return runFallback(problem, y0, rejected, 0);
}

SteadyResult SteadyStateSolver::runFallback(SmoluchowskiProblem& problem, const std::vector<double>& y0,
                                            int rejected, int escapes) const {
  // Otherwise: a few strain units of time integration to a loose rate first, then Newton;
  // if Newton fails again, time integration continues to the full tolerance.
  SteadyOptions loose = options_;
  loose.method = SteadyOptions::Method::Cvode;
  loose.steady_tol = std::max(options_.steady_tol, options_.kinsol_start_tol);
  SteadyResult pre = SteadyStateSolver(loose).integrate(problem, y0);
  pre.rejected_unstable = rejected;
  if (pre.status != SteadyStatus::Steady) {
    pre.method = "cvode";
    return pre;  // under-resolved, tumbling, ...: nothing for Newton to polish
  }
  SteadyResult out = pre;
  std::vector<double> y = pre.coeffs;
  StabilityReport rep;
  if (solveKinsol(problem, y, out)) {
    if (acceptable(problem, y, out, &rep)) {
      out.method = "kinsol";
      out.rhs_evals += pre.rhs_evals;
      return out;
    }
    if (escapes < options_.escape_attempts && !problem.gradientFlow()) {
      // Newton found the saddle again: leave it (the integration so far ends near it).
      SteadyResult left = leave(problem, y, rep, out.rejected_unstable, escapes, pre.strain);
      left.rhs_evals += out.rhs_evals + pre.rhs_evals;
      prependHistory(left, pre);
      return left;
    }
  }
  SteadyOptions rest = options_;
  rest.method = SteadyOptions::Method::Cvode;
  rest.strain_offset = pre.strain;
  SteadyResult t = SteadyStateSolver(rest).integrate(problem, pre.coeffs);
  t.method = "kinsol->cvode";
  t.kinsol = out.kinsol;
  t.rejected_unstable = out.rejected_unstable;
  t.stability_growth = out.stability_growth;
  t.rhs_evals += out.rhs_evals + pre.rhs_evals;
  prependHistory(t, pre);
  // Time integration can settle on a saddle too when the start has no component along its
  // unstable direction (a symmetry the flow keeps): such a state is not the answer (a
  // gradient flow's integration settles on minima: not checked there).
  if (t.status == SteadyStatus::Steady && !problem.gradientFlow() && !acceptable(problem, t.coeffs, t, &rep)) {
    if (escapes < options_.escape_attempts) {
      SteadyResult left = leave(problem, t.coeffs, rep, t.rejected_unstable, escapes, t.strain);
      left.rhs_evals += t.rhs_evals;
      prependHistory(left, t);
      return left;
    }
    t.status = SteadyStatus::NotConverged;
  }
  return t;
}

bool SteadyStateSolver::acceptable(SmoluchowskiProblem& problem, const std::vector<double>& y,
                                   SteadyResult& out, StabilityReport* report) const {
  if (!options_.check_stability) return true;
  StabilityReport rep = out.stability && out.coeffs == y ? *out.stability : checkStability(problem, y);
  out.stability_growth = rep.growth;
  if (!rep.stable) ++out.rejected_unstable;
  const bool stable = rep.stable;
  if (report != nullptr) *report = std::move(rep);
  return stable;
}

bool SteadyStateSolver::solveKinsol(SmoluchowskiProblem& problem, std::vector<double>& y,
                                    SteadyResult& out) const {
  const bool pin = options_.pin_director && problem.gradientFlow();
  SteadyResidual residual(problem, y, pin);
  KinsolOptions ko;
  ko.fnormtol = 0.1 * options_.steady_tol * problem.diffusivity(y.data()) * norm2(y);
  // Auto: with the sparse exact-Jacobian preconditioner GMRES needs one or two Krylov
  // iterations per Newton step at every size, which is far cheaper than a dense Jacobian
  // from difference quotients (n residuals per setup); without it, dense up to dense_max.
  ko.linear_solver = options_.linear_solver == CvodeOptions::LinearSolver::Dense   ? KinsolOptions::LinearSolver::Dense
                     : options_.linear_solver == CvodeOptions::LinearSolver::Gmres ? KinsolOptions::LinearSolver::Gmres
                     : problem.usesSparsePreconditioner()                          ? KinsolOptions::LinearSolver::Gmres
                                                                                   : KinsolOptions::LinearSolver::Auto;
  ko.dense_max = options_.dense_max;
  ko.max_setup_calls = 5;
  KinsolSolver kin(residual, ko);
  out.kinsol = kin.solve(y);
  out.rhs_evals = residual.evaluations();
  if (!out.kinsol.converged) return false;
  out.residual = relativeRate(problem, y);
  out.rhs_evals += 1;
  if (!(out.residual <= options_.steady_tol)) return false;
  out.coeffs = y;
  out.status = SteadyStatus::Steady;
  SmoluchowskiPreconditioner* pc = residual.sparse();
  if (options_.stability_tail >= 0.0 && pc != nullptr && residual.pinned().empty() &&
      degreeSpectrum(problem.basis(), y).back() <= options_.stability_tail) {
    out.stability = judgeStability(*pc, residual.lastSetupState(), y);
  }
  return true;
}

SteadyResult SteadyStateSolver::integrate(SmoluchowskiProblem& problem, const std::vector<double>& y0) const {
  SteadyResult out;
  out.method = "cvode";
  CvodeOptions o;
  o.rtol = options_.rtol;
  o.atol = options_.atol;
  o.linear_solver = options_.linear_solver;
  o.dense_max = options_.dense_max;
  o.max_steps = 1000000;
  o.stability_limit_detection = options_.stability_limit_detection;
  o.max_order = options_.max_order;
  CvodeIntegrator cv(problem, 0.0, y0, o);
  const bool fixed = options_.fixed_strain > 0.0;
  const double t0 = options_.strain_offset;
  const double target = (fixed ? options_.fixed_strain : options_.max_strain) - t0;
  const auto& basis = problem.basis();
  const std::size_t tailFrom = basis.offset(basis.lmax());
  std::vector<double> y = y0;
  auto tail = [&]() {
    double m = 0.0;
    for (std::size_t i = tailFrom; i < y.size(); ++i) m = std::max(m, std::abs(y[i]));
    return m / std::abs(y[0]);
  };
  double t = 0.0, nextSample = 0.0;
  long checks = 0;
  DirectorWatch watch;
  auto sample = [&](double gamma) {
    const stats::NematicOrder q = stats::nematicOrder(problem.secondMoment(y.data()));
    out.history_strain.push_back(t0 + gamma);
    out.history_S2.push_back(q.S2);
    out.history_eta.push_back(q.eta_deg);
    watch.add(gamma, q.eta_deg);
  };
  sample(0.0);
  nextSample = options_.sample_strain;
  out.status = fixed ? SteadyStatus::StrainReached : SteadyStatus::NotConverged;
  for (;;) {
    const bool reached = cv.step(target, t, y);
    if (t >= nextSample || reached) {
      sample(t);
      nextSample = t + options_.sample_strain;
    }
    if (options_.tail_abort > 0.0 && !reached && tail() > options_.tail_abort) {
      out.status = SteadyStatus::UnderResolved;
      break;
    }
    if (!fixed) {
      out.residual = relativeRate(problem, y);
      ++checks;
      if (out.residual <= options_.steady_tol) {
        out.status = SteadyStatus::Steady;
        break;
      }
      if (watch.tumbling()) {
        out.status = SteadyStatus::Tumbling;
        out.period = watch.period();
        break;
      }
    }
    if (reached) break;
  }
  if (fixed && out.status != SteadyStatus::UnderResolved) {
    out.residual = relativeRate(problem, y);
    ++checks;
  } else if (out.status == SteadyStatus::UnderResolved) {
    out.residual = relativeRate(problem, y);
    ++checks;
  } else if (out.status == SteadyStatus::NotConverged) {
    double period = 0.0;
    if (wagging(out, period)) {
      out.status = SteadyStatus::Wagging;
      out.period = period;
    }
  }
  out.strain = t0 + t;
  out.coeffs = std::move(y);
  out.cvode = cv.stats();
  out.rhs_evals = out.cvode.rhs_evals + checks;
  return out;
}

}  // namespace granlc::solver
