#include "solver/SmoluchowskiSolver.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>

#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <array>
#include <algorithm>

#include "core/Error.hpp"
#include "solver/model/InitialState.hpp"
#include "solver/steady/StabilityCheck.hpp"

namespace granlc::solver {

namespace {
double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// From the decay of the spectrum over its upper half, the L at which it reaches tol. The
// spectrum of a peaked f decays faster than exponentially (a peak of width w has
// coefficients ∝ exp(−l² w²/2)), so log spectrum is fitted by a quadratic in l over the
// upper half and extrapolated to log tol; where the fit does not curve downward, by its
// straight-line slope (which overestimates the L needed for a Gaussian-like decay).
int estimateL(const std::vector<double>& spectrum, int L, double tol, int lmax) {
  const std::size_t n = spectrum.size();
  const std::size_t from = n / 2;
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int cnt = 0;
  const double x0 = 2.0 * static_cast<double>(n - 1);  // degree of the last coefficient
  for (std::size_t i = from; i < n; ++i) {
    if (!(spectrum[i] > 0.0)) continue;
    const double x = 2.0 * static_cast<double>(i) - x0, yv = std::log(spectrum[i]);
    const Eigen::Vector3d phi(1.0, x, x * x);
    M += phi * phi.transpose();
    v += phi * yv;
    sx += x; sy += yv; sxx += x * x; sxy += x * yv; ++cnt;
  }
  int next = L + 16;
  if (spectrum.back() > 1e-3) {
    // Not yet decaying: the spectrum says little about the L needed; grow geometrically.
    next = static_cast<int>(std::ceil(1.5 * L));
  } else if (cnt >= 3) {
    const double drop = std::log(tol) - std::log(spectrum.back());  // < 0: still to fall
    const double slope = (cnt * sxy - sx * sy) / (cnt * sxx - sx * sx);
    double need = slope < 0.0 ? drop / slope : 16.0;  // extra degrees, straight line
    if (cnt >= 4) {
      const Eigen::Vector3d c = M.ldlt().solve(v);  // log s ≈ c0 + c1 x + c2 x², x = l − L
      const double disc = c(1) * c(1) + 4.0 * c(2) * drop;
      if (c(2) < 0.0 && c(1) < 0.0 && disc >= 0.0) need = std::min(need, (-c(1) - std::sqrt(disc)) / (2.0 * c(2)));
    }
    need = std::min(need, static_cast<double>(lmax));  // a nearly flat spectrum: no overflow
    next = L + static_cast<int>(std::ceil(1.1 * need)) + 2;
  }
  next = std::max(next, L + 8);
  next += next % 2;
  return std::min(next, lmax);
}
}  // namespace

SmoluchowskiSolver::SmoluchowskiSolver(SolveConfig config, Progress progress)
    : config_(std::move(config)), progress_(std::move(progress)) {
  config_.validate();
}

void SmoluchowskiSolver::setInitialCoefficients(std::vector<int> degree, std::vector<int> order,
                                                std::vector<double> values) {
  if (degree.size() != values.size() || order.size() != values.size()) {
    throw InputError("initial-file: degree, order and coefficient arrays differ in length");
  }
  initDegree_ = std::move(degree);
  initOrder_ = std::move(order);
  initValues_ = std::move(values);
}

std::vector<double> SmoluchowskiSolver::initialState(SphericalTransform& t) const {
  const auto& b = t.basis();
  if (config_.initial == "isotropic") return isotropicState(b);
  if (config_.initial == "perturbed") return perturbedState(b, config_.initial_amplitude, config_.initial_angle);
  if (config_.initial == "file") {
    if (initValues_.empty()) throw InputError("initial-file: no coefficients were loaded from " + config_.initial_file);
    std::vector<double> c(b.size(), 0.0);
    for (std::size_t i = 0; i < initValues_.size(); ++i)
      if (b.contains(initDegree_[i], initOrder_[i])) c[b.index(initDegree_[i], initOrder_[i])] = initValues_[i];
    if (!(c[0] > 0.0)) throw InputError("initial-file: " + config_.initial_file + " has no positive f_00");
    const double s = 0.5 / std::sqrt(std::numbers::pi) / c[0];
    for (double& v : c) v *= s;
    return c;
  }
  return nematicState(t, config_.initial_strength, config_.initial_angle);
}

SteadyOptions SmoluchowskiSolver::steadyOptions() const {
  SteadyOptions o;
  o.method = config_.method == "kinsol" ? SteadyOptions::Method::Kinsol : SteadyOptions::Method::Cvode;
  o.steady_tol = config_.steady_tol;
  o.max_strain = config_.max_strain;
  o.fixed_strain = config_.mode == "strain" ? config_.strain : 0.0;
  o.rtol = config_.rtol;
  o.atol = config_.atol;
  o.linear_solver = config_.linear_solver == "dense"   ? CvodeOptions::LinearSolver::Dense
                    : config_.linear_solver == "gmres" ? CvodeOptions::LinearSolver::Gmres
                                                       : CvodeOptions::LinearSolver::Auto;
  return o;
}

SolveResult SmoluchowskiSolver::solve() {
  const auto t0 = std::chrono::steady_clock::now();
  SolveResult res;
  res.symmetry = config_.resolvedSymmetry();
  const bool automatic = config_.L == 0;
  const bool fixedStrain = config_.mode == "strain";
  int L = automatic ? config_.l_start : config_.L;
  std::vector<double> carried;  // state carried over from the previous truncation
  std::unique_ptr<SphericalHarmonicBasis> carriedBasis;
  double strainDone = 0.0;
  for (;;) {
    const auto ta = std::chrono::steady_clock::now();
    auto problem = std::make_unique<SmoluchowskiProblem>(config_.model(L), L, res.symmetry);
    problem->useSparsePreconditioner(config_.preconditioner == "sparse");
    std::vector<double> y0 = carried.empty()
                                 ? initialState(problem->transform())
                                 : SphericalHarmonicBasis::convert(*carriedBasis, carried.data(), problem->basis());
    SteadyOptions so = steadyOptions();
    so.strain_offset = strainDone;
    // While L may still grow, stop as soon as the truncation visibly fails (tail well above
    // the tolerance) and continue at a larger L from the current state.
    if (automatic && L < config_.l_max) so.tail_abort = 10.0 * config_.tail_tol;
    // Stability of a Newton answer is checked once, on the accepted truncation (below): by
    // Arnoldi on Newton's own factorisation when its tail already meets the tolerance.
    so.check_stability = false;
    so.stability_tail = automatic && L < config_.l_max ? config_.tail_tol : std::numeric_limits<double>::infinity();
    SteadyResult sr = SteadyStateSolver(so).run(*problem, y0);
    auto spectrum = degreeSpectrum(problem->basis(), sr.coeffs);
    const SolveAttempt att{L, problem->size(), spectrum.back(), sr.status, sr.strain,
                           sr.cvode.steps, sr.rhs_evals, seconds(ta)};
    recordAttempt(att, res);
    const bool aborted = sr.status == SteadyStatus::UnderResolved;
    const bool resolved = att.tail <= config_.tail_tol;
    if (!aborted && (!automatic || resolved || L >= config_.l_max)) {
      const bool settled = settle(*problem, so, sr, L);
      spectrum = degreeSpectrum(problem->basis(), sr.coeffs);
      if (!automatic || L >= config_.l_max || (settled && spectrum.back() <= config_.tail_tol)) {
        accept(*problem, std::move(sr), L, res);
        break;
      }
      // The stable state found instead of Newton's saddle needs a larger L: carry it on.
    }
    if (aborted || !fixedStrain) {
      // Continue from the current state (steady search, or a strain run cut short).
      carried = sr.coeffs;
      carriedBasis = std::make_unique<SphericalHarmonicBasis>(problem->basis());
      strainDone = sr.strain;
    } else {
      // A strain run that finished under-resolved is redone from the start at the larger L.
      carried.clear();
      strainDone = 0.0;
    }
    L = estimateL(spectrum, L, config_.tail_tol, config_.l_max);
  }
  addWarnings(res);
  res.seconds = seconds(t0);
  return res;
}

void SmoluchowskiSolver::recordAttempt(const SolveAttempt& att, SolveResult& res) const {
  res.attempts.push_back(att);
  res.total_steps += att.steps;
  res.total_rhs += att.rhs_evals;
  if (progress_) {
    progress_(fmt::format("L = {:3d} ({} unknowns): {} at strain {:.4g}, tail {:.2e}, {} steps, {} rhs, {:.2f} s",
                          att.L, att.unknowns, toString(att.status), att.strain, att.tail, att.steps, att.rhs_evals,
                          att.seconds));
  }
}

namespace {
// Starts of the stable-state search: in-plane nematics at these director angles [deg].
constexpr std::array<double, 6> kSearchAngles{-45.0, -15.0, 0.0, 15.0, 45.0, 75.0};
}  // namespace

bool SmoluchowskiSolver::settle(SmoluchowskiProblem& problem, SteadyOptions so, SteadyResult& sr, int L) const {
  if (config_.mode == "strain" || sr.status != SteadyStatus::Steady) return true;
  // A state reached by time integration can be a saddle too (a start with no component
  // along its unstable direction, kept so by a symmetry of the flow), unless the flow is a
  // gradient flow.
  if (sr.method != "kinsol" && problem.gradientFlow()) return true;
  const StabilityReport rep = sr.stability ? *sr.stability : checkStability(problem, sr.coeffs);
  sr.stability_growth = rep.growth;
  if (rep.stable) return true;
  so.check_stability = true;
  // Newton found an unstable stationary state (a saddle). Newton from the other search
  // starts, nearest director first, costs a few Jacobians each; the first stable answer is
  // the steady state. Only if none is stable, leave the saddle along its unstable direction
  // by time integration (slow where the director relaxes slowly).
  std::vector<double> angles(kSearchAngles.begin(), kSearchAngles.end());
  std::stable_sort(angles.begin(), angles.end(), [&](double a, double b) {
    return std::abs(a - config_.initial_angle) < std::abs(b - config_.initial_angle);
  });
  const SteadyStateSolver steady(so);
  for (const double a : angles) {
    if (std::abs(a - config_.initial_angle) < 1e-9 && config_.initial == "nematic") continue;
    std::vector<double> y = nematicState(problem.transform(), config_.initial_strength, a);
    SteadyResult alt;
    const bool ok = steady.newton(problem, y, alt);
    sr.rhs_evals += alt.rhs_evals;
    if (ok) {
      if (progress_) progress_(fmt::format("L = {:3d}: Newton's state is unstable (growth {:.4f}); the start at {:g} deg gives a stable one", L, rep.growth, a));
      alt.rhs_evals = sr.rhs_evals;
      alt.rejected_unstable = 1;
      sr = std::move(alt);
      return true;
    }
  }
  if (progress_) progress_(fmt::format("L = {:3d}: Newton's state is unstable (growth {:.4f}) and no search start gives a stable one; leaving it along its unstable direction", L, rep.growth));
  const long searched = sr.rhs_evals;
  sr = steady.leave(problem, sr.coeffs, rep, 1);
  sr.rhs_evals += searched;
  return sr.status != SteadyStatus::UnderResolved;
}

void SmoluchowskiSolver::accept(SmoluchowskiProblem& problem, SteadyResult sr, int L, SolveResult& res) const {
  res.L = L;
  res.steady = std::move(sr);
  res.coeffs = res.steady.coeffs;
  res.observables = computeObservables(problem, res.coeffs, config_.bins, config_.profile_bins);
  for (std::size_t i = 0; i < res.coeffs.size(); ++i) {
    res.degree.push_back(problem.basis().degreeOf(i));
    res.order.push_back(problem.basis().orderOf(i));
  }
}

void SmoluchowskiSolver::addWarnings(SolveResult& res) const {
  const Observables& o = res.observables;
  if (o.tail > config_.tail_tol) {
    res.warnings.push_back(fmt::format("under-resolved: tail {:.2e} at L = {} exceeds tail-tol {:.1e}", o.tail, res.L, config_.tail_tol));
  }
  if (!o.projection_warning.empty()) res.warnings.push_back("2D projection not computed (NaN): " + o.projection_warning);
  if (o.f_min < -config_.tail_tol * o.f_max) {  // below the truncation level: not meaningful
    res.warnings.push_back(fmt::format("negative f on the grid (min {:.3e}, max {:.3e}): the truncation is under-resolved", o.f_min, o.f_max));
  }
  if (res.steady.status == SteadyStatus::NotConverged) {
    res.warnings.push_back(fmt::format("no steady state within max-strain = {:g} (residual {:.2e})", config_.max_strain, res.steady.residual));
  }
  if (res.steady.status == SteadyStatus::Tumbling || res.steady.status == SteadyStatus::Wagging) {
    res.warnings.push_back(fmt::format("no steady state: the director is {} with period {:.4g} strain", toString(res.steady.status), res.steady.period));
  }
  if (config_.uncalibrated()) res.warnings.push_back("uncalibrated closures: pre-calibration screened-Jeffery drive (docs/model.md §2.3)");
}

}  // namespace granlc::solver
