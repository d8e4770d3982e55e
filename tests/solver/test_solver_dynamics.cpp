// Director dynamics of Eq. 1 with the Jeffery drive and a strong nematic potential
// (docs/model.md §2.1, §2.3): Larson's sequence tumbling → wagging → flow-aligning as the flow
// Péclet number 1/D̃_r grows, and the steady flow-aligned state of the screened-Jeffery drive.
//
//   * Tumbling (α = 5, φ = 0.6, D̃_r = 0.1): no steady state, status "tumbling"; the reported
//     period (strain per 180° of the director) is re-measured here from the (γ, η) history,
//     unwrapped modulo 180° and interpolated at level crossings, and from a longer
//     fixed-strain run; the half-turns are all equal (periodic, not a slow drift).
//   * Physical bounds: with the in-plane director rate dϑ/dγ = −(1/2)(1 − λ cos 2ϑ) the
//     half-turn takes 2π/√(1 − λ²) strain, from 2π (λ = 0, rigid rotation with the
//     vorticity) to the isolated-grain Jeffery value π(α + 1/α) (λ = β). A strongly ordered
//     nematic rotates almost as one grain, so the period lies between the two and moves
//     toward the Jeffery bound as the order grows (φ = 0.5 → 0.6 → 0.7).
//   * At φ = 0.45: tumbling at D̃_r = 0.1, a sustained wagging limit cycle at D̃_r = 0.05
//     (period re-measured from the η maxima, constant amplitude), a steady flow-aligned
//     state at D̃_r = 0.01 (constant η).
//   * Screened Jeffery (the default drive; flow-aligning by construction): steady, constant η
//     between 0 and η0.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "solver/model/ExcludedVolumeKernel.hpp"
#include "solver/model/SmoluchowskiProblem.hpp"
#include "solver/SmoluchowskiSolver.hpp"
#include "solver/SolveConfig.hpp"
#include "tests/support/DenseSpectrum.hpp"

using namespace granlc::solver;

using granlc::testsupport::rightmostEigenvalue;

namespace {

constexpr double kPi = std::numbers::pi;

SolveConfig jefferyConfig(double phi, double dr, int L) {
  SolveConfig c;
  c.alpha = 5.0;
  c.phi = phi;
  c.drive = "jeffery";
  c.diffusivity = "constant";
  c.dr = dr;
  c.L = L;
  c.method = "cvode";  // time integration: the only method that sees the dynamics
  c.linear_solver = "gmres";
  // The diffusion-diagonal preconditioner: 2.5-3.7x faster than the sparse exact-Jacobian
  // LU for these ever-changing states (measured, L = 40-64).
  c.preconditioner = "diagonal";
  c.rtol = 1e-9;
  c.atol = 1e-14;
  return c;
}

struct Timed {
  SolveResult r;
  double seconds = 0.0;
};

Timed solve(const SolveConfig& c) {
  const auto t0 = std::chrono::steady_clock::now();
  Timed t{SmoluchowskiSolver(c).solve(), 0.0};
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return t;
}

// η (period 180°, head–tail symmetric director) unwrapped into a continuous angle.
std::vector<double> unwrap(const std::vector<double>& eta) {
  std::vector<double> u(eta.size());
  if (eta.empty()) return u;
  u[0] = eta[0];
  for (std::size_t i = 1; i < eta.size(); ++i) {
    double d = eta[i] - eta[i - 1];
    while (d > 90.0) d -= 180.0;
    while (d < -90.0) d += 180.0;
    u[i] = u[i - 1] + d;
  }
  return u;
}

// Strains at which the (decreasing) unwrapped angle u passes level − k·180°, k = 0, 1, ...,
// linearly interpolated between samples; only crossings after strain `from`.
std::vector<double> halfTurnCrossings(const std::vector<double>& g, const std::vector<double>& u, double level,
                                      double from) {
  std::vector<double> t;
  double next = level;
  for (std::size_t i = 1; i < u.size(); ++i) {
    while (u[i - 1] > next && u[i] <= next) {
      const double s = (u[i - 1] - next) / (u[i - 1] - u[i]);
      const double gc = g[i - 1] + s * (g[i] - g[i - 1]);
      if (gc >= from) t.push_back(gc);
      next -= 180.0;
    }
    while (u[i] <= next) next -= 180.0;  // (never taken for a smooth history)
  }
  return t;
}

// Mean strain per 180° measured from the history after strain `from`: for six phase
// levels 30° apart, the mean spacing of the interpolated crossings; returns the mean over
// levels and, in `spread`, the largest relative deviation of a single half-turn from it.
double periodFromHistory(const std::vector<double>& g, const std::vector<double>& eta, double from, double& spread,
                         std::size_t& halfTurns) {
  const auto u = unwrap(eta);
  const auto it = std::lower_bound(g.begin(), g.end(), from);
  const double u0 = u[static_cast<std::size_t>(it - g.begin())];
  std::vector<double> intervals;
  double sum = 0.0;
  int levels = 0;
  halfTurns = 0;
  for (int k = 0; k < 6; ++k) {
    const auto t = halfTurnCrossings(g, u, u0 - 1.0 - 30.0 * k, from);
    if (t.size() < 2) continue;
    sum += (t.back() - t.front()) / static_cast<double>(t.size() - 1);
    ++levels;
    halfTurns = std::max(halfTurns, t.size() - 1);
    for (std::size_t i = 1; i < t.size(); ++i) intervals.push_back(t[i] - t[i - 1]);
  }
  const double p = levels ? sum / levels : 0.0;
  spread = 0.0;
  for (double d : intervals) spread = std::max(spread, std::abs(d - p) / p);
  return p;
}

double rigidRotationHalfTurn() { return 2.0 * kPi; }
double jefferyHalfTurn(double alpha) { return kPi * (alpha + 1.0 / alpha); }

// Kuzuu–Doi-type closure estimate (printed only): a rigidly rotating uniaxial distribution
// with the moments S2, S4 has an effective tumbling parameter λ = β (14 + 5 S2 + 16 S4)/(35 S2)
// (from d⟨uu⟩/dγ of the drift alone; exact only if the distortion of f by the flow did not
// feed back on the director through the relaxation terms).
double closureHalfTurn(double alpha, double S2, double S4) {
  const double lam = brethertonBeta(alpha) * (14.0 + 5.0 * S2 + 16.0 * S4) / (35.0 * S2);
  return lam < 1.0 ? 2.0 * kPi / std::sqrt(1.0 - lam * lam) : INFINITY;
}

// Local maxima of η, refined by a parabola through the three samples around each.
struct Extrema {
  std::vector<double> maxStrain, maxEta, minEta;
};
Extrema extrema(const std::vector<double>& g, const std::vector<double>& e, double from) {
  Extrema x;
  for (std::size_t i = 1; i + 1 < e.size(); ++i) {
    if (g[i] < from) continue;
    const bool isMax = e[i] > e[i - 1] && e[i] >= e[i + 1];
    const bool isMin = e[i] < e[i - 1] && e[i] <= e[i + 1];
    if (!isMax && !isMin) continue;
    // Parabola through (g[i−1], e[i−1]), (g[i], e[i]), (g[i+1], e[i+1]).
    const double x0 = g[i - 1] - g[i], x2 = g[i + 1] - g[i];
    const double d0 = e[i - 1] - e[i], d2 = e[i + 1] - e[i];
    const double a = (d0 * x2 - d2 * x0) / (x0 * x2 * (x0 - x2));
    const double b = (d0 - a * x0 * x0) / x0;
    const double xs = a != 0.0 ? -b / (2.0 * a) : 0.0;
    const double es = e[i] + a * xs * xs + b * xs;
    if (isMax) {
      x.maxStrain.push_back(g[i] + xs);
      x.maxEta.push_back(es);
    } else {
      x.minEta.push_back(es);
    }
  }
  return x;
}

}  // namespace

// α = 5, φ = 0.6 (U2 = 14.4, S2eq = 0.934), D̃_r = 0.1 (flow Péclet number 10).
TEST(SolverDynamics, TumblingPeriodFromHistoryAndPhysicalBounds) {
  const double alpha = 5.0;
  SolveConfig c = jefferyConfig(0.6, 0.1, 40);
  c.max_strain = 400.0;
  const Timed t = solve(c);
  const SteadyResult& s = t.r.steady;
  ASSERT_EQ(s.status, granlc::solver::SteadyStatus::Tumbling) << "residual " << s.residual << " at strain " << s.strain;
  ASSERT_GT(s.period, 0.0);
  EXPECT_LT(s.strain, c.max_strain);  // classified, not run out
  // The tumbling status is also among the warnings (no steady state).
  EXPECT_TRUE(std::any_of(t.r.warnings.begin(), t.r.warnings.end(),
                          [](const std::string& w) { return w.find("tumbling") != std::string::npos; }));

  // (a) The period from this run's own history (after the start-up transient, γ > 5).
  double spread = 0.0;
  std::size_t turns = 0;
  const double pHist = periodFromHistory(s.history_strain, s.history_eta, 5.0, spread, turns);
  std::printf("[ dynamics ] tumbling alpha=5 phi=0.6 Dr=0.1 L=40: status %s, period %.5f (history %.5f, %zu half-turns), "
              "S2 %.5f, stopped at strain %.2f (%.2f s)\n",
              toString(s.status).c_str(), s.period, pHist, turns, t.r.observables.order.S2, s.strain, t.seconds);
  ASSERT_GE(turns, 1u);
  EXPECT_NEAR(pHist / s.period, 1.0, 0.01);
  // The director turns with the vorticity (η decreases: clockwise in the x–y plane).
  const auto u = unwrap(s.history_eta);
  EXPECT_LT(u.back() - u.front(), -2.0 * 180.0);

  // A longer run over a fixed strain: never steady (the relative rate stays O(1), far above
  // steady-tol), the order stays nematic while the director turns, and every half-turn
  // lasts the reported period.
  SolveConfig lc = c;
  lc.mode = "strain";
  lc.strain = 60.0;
  const Timed lt = solve(lc);
  const SteadyResult& ls = lt.r.steady;
  ASSERT_EQ(ls.status, granlc::solver::SteadyStatus::StrainReached);
  EXPECT_GT(ls.residual, 1e3 * c.steady_tol);
  const double pLong = periodFromHistory(ls.history_strain, ls.history_eta, 5.0, spread, turns);
  double s2min = 1.0, s2max = 0.0;
  for (std::size_t i = 0; i < ls.history_strain.size(); ++i) {
    if (ls.history_strain[i] < 5.0) continue;
    s2min = std::min(s2min, ls.history_S2[i]);
    s2max = std::max(s2max, ls.history_S2[i]);
  }
  std::printf("[ dynamics ] tumbling over strain 60: period %.5f from %zu half-turns (max deviation of one half-turn "
              "%.2e), residual %.3g, S2 in [%.5f, %.5f] (%.2f s)\n",
              pLong, turns, spread, ls.residual, s2min, s2max, lt.seconds);
  EXPECT_GE(turns, 3u);
  EXPECT_NEAR(pLong / s.period, 1.0, 0.01);
  EXPECT_LT(spread, 0.01);
  EXPECT_GT(s2min, 0.9);

  // (b) Between rigid rotation (2π) and the isolated Jeffery grain (π(α + 1/α)).
  const double lo = rigidRotationHalfTurn(), hi = jefferyHalfTurn(alpha);
  std::printf("[ dynamics ] bounds: 2 pi = %.4f < period %.4f < pi (alpha + 1/alpha) = %.4f; closure estimate %.4f\n", lo,
              s.period, hi, closureHalfTurn(alpha, t.r.observables.order.S2, t.r.observables.S4));
  EXPECT_GT(s.period, lo);
  EXPECT_LT(s.period, hi);
}

// Stronger order (larger φ, i.e. larger U at fixed α and D̃_r): the nematic turns more like a
// single grain, so the period grows toward the Jeffery bound (and stays below it).
TEST(SolverDynamics, TumblingPeriodApproachesJefferyBoundAsOrderGrows) {
  const double alpha = 5.0, lo = rigidRotationHalfTurn(), hi = jefferyHalfTurn(alpha);
  struct Case {
    double phi;
    int L;
  };
  std::vector<double> period, S2;
  for (Case k : {Case{0.5, 40}, Case{0.6, 48}, Case{0.7, 64}}) {
    SolveConfig c = jefferyConfig(k.phi, 0.1, k.L);
    c.rtol = 1e-8;
    c.max_strain = 400.0;
    const Timed t = solve(c);
    const SteadyResult& s = t.r.steady;
    ASSERT_EQ(s.status, granlc::solver::SteadyStatus::Tumbling) << "phi " << k.phi;
    double spread = 0.0;
    std::size_t turns = 0;
    const double pHist = periodFromHistory(s.history_strain, s.history_eta, 5.0, spread, turns);
    const auto& o = t.r.observables;
    std::printf("[ dynamics ] phi = %.2f (U2 = %.3f), L = %d: period %.4f (history %.4f), (P - 2pi)/(P_J - 2pi) = %.4f, "
                "S2 %.5f (S2eq %.5f), tail %.1e; closure estimate %.4f (%.2f s)\n",
                k.phi, o.U2, k.L, s.period, pHist, (s.period - lo) / (hi - lo), o.order.S2, o.S2eq, o.tail,
                closureHalfTurn(alpha, o.order.S2, o.S4), t.seconds);
    EXPECT_NEAR(pHist / s.period, 1.0, 0.01) << "phi " << k.phi;
    EXPECT_LT(o.tail, 1e-6) << "phi " << k.phi;  // resolved enough for the period
    period.push_back(s.period);
    S2.push_back(o.order.S2);
  }
  for (std::size_t i = 0; i < period.size(); ++i) {
    EXPECT_GT(period[i], lo);
    EXPECT_LT(period[i], hi);
    if (i == 0) continue;
    EXPECT_GT(S2[i], S2[i - 1]);
    // Each step of φ moves the period by several percent toward the Jeffery value.
    EXPECT_GT(period[i], 1.03 * period[i - 1]);
  }
}

// Larson's sequence at φ = 0.45 (U2 = 6.89): D̃_r = 0.1 tumbling, 0.05 wagging, 0.01
// flow-aligning.
TEST(SolverDynamics, TumblingWaggingAligningSequence) {
  // Tumbling.
  {
    SolveConfig c = jefferyConfig(0.45, 0.1, 32);
    c.max_strain = 300.0;
    const Timed t = solve(c);
    EXPECT_EQ(t.r.steady.status, granlc::solver::SteadyStatus::Tumbling);
    EXPECT_GT(t.r.steady.period, rigidRotationHalfTurn());
    EXPECT_LT(t.r.steady.period, jefferyHalfTurn(5.0));
    std::printf("[ dynamics ] phi 0.45, Dr 0.1: %s, period %.4f (%.2f s)\n", toString(t.r.steady.status).c_str(),
                t.r.steady.period, t.seconds);
  }
  // Wagging: a limit cycle of η about a mean, without full turns.
  {
    SolveConfig c = jefferyConfig(0.45, 0.05, 32);
    c.max_strain = 150.0;
    const Timed t = solve(c);
    const SteadyResult& s = t.r.steady;
    ASSERT_EQ(s.status, granlc::solver::SteadyStatus::Wagging);
    ASSERT_GT(s.period, 0.0);
    const auto u = unwrap(s.history_eta);
    const auto [mn, mx] = std::minmax_element(u.begin(), u.end());
    EXPECT_LT(*mx - *mn, 90.0);  // never a half-turn: the director oscillates
    // The period from the maxima of η over the second half, and the amplitude of each cycle.
    const Extrema x = extrema(s.history_strain, s.history_eta, 0.5 * c.max_strain);
    ASSERT_GE(x.maxStrain.size(), 4u);
    ASSERT_GE(x.minEta.size(), 4u);
    const double pPeaks = (x.maxStrain.back() - x.maxStrain.front()) / static_cast<double>(x.maxStrain.size() - 1);
    const auto [maxLo, maxHi] = std::minmax_element(x.maxEta.begin(), x.maxEta.end());
    const auto [minLo, minHi] = std::minmax_element(x.minEta.begin(), x.minEta.end());
    std::printf("[ dynamics ] phi 0.45, Dr 0.05: %s, period %.4f (from %zu maxima %.4f), eta oscillates in "
                "[%.3f, %.3f] deg (cycle-to-cycle spread of max %.2e, of min %.2e) (%.2f s)\n",
                toString(s.status).c_str(), s.period, x.maxStrain.size(), pPeaks, *minLo, *maxHi, *maxHi - *maxLo, *minHi - *minLo,
                t.seconds);
    EXPECT_NEAR(pPeaks / s.period, 1.0, 0.01);
    // Sustained, not damped: the extremes repeat from cycle to cycle.
    EXPECT_GT(*maxLo - *minHi, 20.0);
    EXPECT_LT(*maxHi - *maxLo, 0.05);
    EXPECT_LT(*minHi - *minLo, 0.05);
  }
  // Flow-aligning: steady, η constant.
  {
    SolveConfig c = jefferyConfig(0.45, 0.01, 40);
    c.max_strain = 600.0;
    const Timed t = solve(c);
    const SteadyResult& s = t.r.steady;
    ASSERT_EQ(s.status, granlc::solver::SteadyStatus::Steady);
    EXPECT_LE(s.residual, c.steady_tol);
    const auto& h = s.history_eta;
    const std::size_t n = h.size();
    ASSERT_GT(n, 100u);
    double spread = 0.0;
    for (std::size_t i = n - n / 10; i < n; ++i) spread = std::max(spread, std::abs(h[i] - h.back()));
    std::printf("[ dynamics ] phi 0.45, Dr 0.01: %s at strain %.1f, eta %.6f deg, spread over the last 10%% of the "
                "history %.2e deg, S2 %.5f (%.2f s)\n",
                toString(s.status).c_str(), s.strain, t.r.observables.order.eta_deg, spread, t.r.observables.order.S2, t.seconds);
    EXPECT_LT(spread, 1e-3);
    EXPECT_NEAR(h.back(), t.r.observables.order.eta_deg, 1e-9);
    EXPECT_LT(std::abs(t.r.observables.order.eta_deg), 45.0);
  }
}

// The default drive (screened Jeffery, η0 = 12°) aligns a single grain at η0; with the
// nematic potential and D̃_r = 0.1 the steady director sits between the flow direction and η0.
TEST(SolverDynamics, ScreenedJefferyIsSteadyAndFlowAligned) {
  SolveConfig c;
  c.method = "cvode";
  c.diffusivity = "constant";
  c.dr = 0.1;
  c.L = 40;
  c.linear_solver = "gmres";
  c.rtol = 1e-9;
  c.atol = 1e-14;
  const Timed t = solve(c);
  const SteadyResult& s = t.r.steady;
  ASSERT_EQ(s.status, granlc::solver::SteadyStatus::Steady) << "residual " << s.residual << " at strain " << s.strain;
  const auto& h = s.history_eta;
  const std::size_t n = h.size();
  ASSERT_GT(n, 100u);
  double spread = 0.0;
  for (std::size_t i = n - n / 10; i < n; ++i) spread = std::max(spread, std::abs(h[i] - h.back()));
  const double eta = t.r.observables.order.eta_deg;
  std::printf("[ dynamics ] screened Jeffery, Dr 0.1, L 40: %s at strain %.1f, eta %.5f deg (spread %.2e), S2 %.5f (%.2f s)\n",
              toString(s.status).c_str(), s.strain, eta, spread, t.r.observables.order.S2, t.seconds);
  EXPECT_LT(spread, 1e-3);
  EXPECT_GT(eta, 0.0);
  EXPECT_LT(eta, c.eta0);
  EXPECT_TRUE(std::any_of(t.r.warnings.begin(), t.r.warnings.end(),
                          [](const std::string& w) { return w.find("uncalibrated") != std::string::npos; }));
}

// The default CVODE tolerances of SolveConfig (rtol 1e-7, atol 1e-12) reach the default
// steady-tol 1e-8 with the default (sparse exact-Jacobian) preconditioner.
TEST(SolverDynamics, DefaultTolerancesReachTheSteadyState) {
  SolveConfig c;
  c.method = "cvode";
  c.diffusivity = "constant";
  c.dr = 0.1;
  c.L = 40;
  c.linear_solver = "gmres";
  const Timed t = solve(c);
  std::printf("[ dynamics ] screened Jeffery with default rtol/atol: %s at strain %.1f, residual %.3g (%.2f s)\n",
              toString(t.r.steady.status).c_str(), t.r.steady.strain, t.r.steady.residual, t.seconds);
  EXPECT_EQ(t.r.steady.status, granlc::solver::SteadyStatus::Steady);
  EXPECT_LT(t.r.steady.strain, 500.0);
}

// Regression test: with the diffusion-diagonal preconditioner the same case never meets
// steady-tol 1e-8 at the default rtol 1e-7: the relative rate stalls at ≈ 4.4e-8 and the run
// ends "not-converged" at max-strain 2e4 (rtol 1e-9 reaches steady at strain ≈ 77); the
// default rtol is now 1e-9.
TEST(SolverDynamics, DefaultTolerancesReachTheSteadyStateDiagonalPreconditioner) {
  SolveConfig c;
  c.method = "cvode";
  c.diffusivity = "constant";
  c.dr = 0.1;
  c.L = 40;
  c.linear_solver = "gmres";
  c.preconditioner = "diagonal";
  const Timed t = solve(c);
  std::printf("[ dynamics ] screened Jeffery, default rtol/atol, diagonal preconditioner: %s at strain %.1f, residual "
              "%.3g (%.2f s)\n",
              toString(t.r.steady.status).c_str(), t.r.steady.strain, t.r.steady.residual, t.seconds);
  EXPECT_EQ(t.r.steady.status, granlc::solver::SteadyStatus::Steady);
}

// Regression test (fixed): a damped oscillation on its way to a steady state is classified as
// "wagging" when max-strain ends it while its amplitude is still above 0.5° (φ = 0.45,
// D̃_r = 0.03, near the wagging/aligning transition: the η extremes shrink every cycle).
// SteadyStateSolver.cpp wagging() looks only at the range of η over the second half of the
// history; it also requires the swing of the last cycle to be ≥ 0.9 × the first.
TEST(SolverDynamics, DampedOscillationIsNotWagging) {
  SolveConfig c = jefferyConfig(0.45, 0.03, 32);
  c.max_strain = 100.0;
  const Timed t = solve(c);
  const SteadyResult& s = t.r.steady;
  const Extrema x = extrema(s.history_strain, s.history_eta, 0.0);
  ASSERT_GE(x.maxEta.size(), 5u);
  // The oscillation is damped: each maximum minus the following minimum shrinks.
  for (std::size_t i = 1; i < std::min(x.maxEta.size(), x.minEta.size()); ++i)
    ASSERT_LT(x.maxEta[i] - x.minEta[i], x.maxEta[i - 1] - x.minEta[i - 1]);
  std::printf("[ dynamics ] damped oscillation, phi 0.45, Dr 0.03, max-strain 100: status %s (period %.3f)\n",
              toString(s.status).c_str(), s.period);
  EXPECT_NE(s.status, granlc::solver::SteadyStatus::Wagging);
}

// A steady state found by time integration is an attractor: the spectrum of the Jacobian
// there lies in the left half-plane (screened Jeffery, D̃_r = 0.1, L = 32).
TEST(SolverDynamics, CvodeSteadyStateIsLinearlyStable) {
  SolveConfig c;
  c.method = "cvode";
  c.diffusivity = "constant";
  c.dr = 0.1;
  c.L = 32;
  c.linear_solver = "gmres";
  c.rtol = 1e-9;
  c.atol = 1e-14;
  const Timed t = solve(c);
  ASSERT_EQ(t.r.steady.status, granlc::solver::SteadyStatus::Steady);
  SmoluchowskiProblem p(c.model(c.L), c.L, c.resolvedSymmetry());
  const double re = rightmostEigenvalue(p, t.r.coeffs);
  std::printf("[ dynamics ] screened Jeffery (cvode): eta %.4f deg, S2 %.5f, rightmost eigenvalue %.4e (%.2f s)\n",
              t.r.observables.order.eta_deg, t.r.observables.order.S2, re, t.seconds);
  EXPECT_LT(re, -1e-3);
}

// Regression test (fixed): the default steady method (kinsol, Newton straight from the initial
// state, SteadyStateSolver::run) accepts any root of ∂f/∂γ = 0. It returns unstable
// stationary states: for the default drive (screened Jeffery, D̃_r = 0.1) the saddle at
// η ≈ −8.2° instead of the attractor at η ≈ +8.8°, and in the tumbling regime (Jeffery,
// φ = 0.45, D̃_r = 0.1) a "steady" S2 ≈ 0.51 state where the dynamics tumble. KINSOL answers
// are checked by StabilityCheck (Cayley power iteration on the assembled Jacobian).
TEST(SolverDynamics, KinsolSteadyStatesAreStable) {
  SolveConfig a;
  a.diffusivity = "constant";
  a.dr = 0.1;
  a.L = 32;
  SolveConfig b = jefferyConfig(0.45, 0.1, 32);
  b.method = "kinsol";
  b.max_strain = 300.0;
  for (const SolveConfig& c : {a, b}) {
    SCOPED_TRACE(c.drive);
    const Timed t = solve(c);
    SmoluchowskiProblem p(c.model(c.L), c.L, c.resolvedSymmetry());
    const double re = rightmostEigenvalue(p, t.r.coeffs);
    std::printf("[ dynamics ] %s (kinsol): %s by %s, eta %.4f deg, S2 %.5f, rightmost eigenvalue %.4e\n",
                c.drive.c_str(), toString(t.r.steady.status).c_str(), t.r.steady.method.c_str(), t.r.observables.order.eta_deg,
                t.r.observables.order.S2, re);
    if (t.r.steady.status == granlc::solver::SteadyStatus::Steady) {
      EXPECT_LT(re, 0.0);
    }
  }
  // The tumbling case of the lead (φ = 0.6) must not be reported steady by any method.
  SolveConfig d = jefferyConfig(0.6, 0.1, 32);
  d.method = "kinsol";
  d.max_strain = 400.0;
  EXPECT_EQ(solve(d).r.steady.status, granlc::solver::SteadyStatus::Tumbling);
}
