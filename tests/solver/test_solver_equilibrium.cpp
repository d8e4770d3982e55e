// The zero-flux steady state of Eq. 1 (J = 0, any D_r > 0) is the extended Maier–Saupe /
// Parsons–Lee equilibrium (docs/model.md §2.1): the CVODE (and KINSOL) steady states of the
// spectral solver are compared with the global-minimum branch of EquilibriumSolver — S2,
// S4 (from Observables) and the whole f pointwise on the grid — for spheroids
// (spheroid-bp) α = 3, 5, 7 at φ = 0.6 and rods (rod-onsager) α = 5 at φ = 0.55, with a
// constant D_r = 0.1 and with the tube model, from a nematic and from a perturbed
// isotropic start. The truncation L of each case is checked in the test: the tail
// max_m |f_Lm|/f_00 of the solution is below 1e-12.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "solver/equilibrium/EquilibriumSolver.hpp"
#include "solver/model/ExcludedVolumeKernel.hpp"
#include "solver/model/InitialState.hpp"
#include "stats/NematicTensor.hpp"
#include "solver/observe/Observables.hpp"
#include "solver/model/SmoluchowskiProblem.hpp"
#include "solver/steady/SteadyStateSolver.hpp"

using namespace granlc::solver;

namespace {

constexpr double kPi = std::numbers::pi;

struct Case {
  std::string name;
  KernelKind kernel;
  double alpha, phi;
  int L;  // truncation; the test checks that the solution's tail is below 1e-12 there
};

const std::vector<Case>& cases() {
  static const std::vector<Case> c = {
      {"spheroid a=3", KernelKind::SpheroidBernePechukas, 3.0, 0.6, 44},
      {"spheroid a=5", KernelKind::SpheroidBernePechukas, 5.0, 0.6, 64},
      {"spheroid a=7", KernelKind::SpheroidBernePechukas, 7.0, 0.6, 76},
      {"rod a=5", KernelKind::RodOnsager, 5.0, 0.55, 64},
  };
  return c;
}

enum class Start { Nematic, Perturbed };
enum class Diff { Constant, Tube };

struct Outcome {
  SteadyResult result;
  double S2 = 0.0, S4 = 0.0, eta = 0.0, tail = 0.0, pointwise = 0.0, seconds = 0.0;
};

// Solve one case and compare with the equilibrium branch `eq` (director angle expected at
// `angleDeg` in the flow–gradient plane).
Outcome solveAndCompare(const Case& c, Diff diff, Start start, SteadyOptions::Method method,
                        const EquilibriumBranch& eq, double angleDeg) {
  const auto t0 = std::chrono::steady_clock::now();
  SmoluchowskiModel m;
  m.U = ExcludedVolumeKernel(c.kernel, c.alpha, 8).stericStrengths(c.phi);
  m.drive = DrivingFlux::none();
  m.diffusivity = diff == Diff::Constant ? RotationalDiffusivity::constant(0.1)
                                         : RotationalDiffusivity::tube(1.0, 2.0, c.alpha, c.phi);
  SmoluchowskiProblem p(m, c.L, Symmetry::Reflection);
  const double a = angleDeg * kPi / 180.0;
  const auto y0 = start == Start::Nematic ? nematicState(p.transform(), 5.0, {std::cos(a), std::sin(a), 0.0})
                                          : perturbedState(p.basis(), 0.05, angleDeg);
  SteadyOptions o;
  o.method = method;
  o.steady_tol = 1e-10;
  o.rtol = 1e-10;
  o.atol = 1e-14;
  o.max_strain = 1e9;  // the tube model has D_r ~ 1e-4: steady after ~1e5 strain units
  o.linear_solver = CvodeOptions::LinearSolver::Gmres;
  Outcome out;
  out.result = SteadyStateSolver(o).run(p, y0);
  const auto& y = out.result.coeffs;
  // S4 from Observables (its polar histograms are not used here: few bins keep it cheap).
  const Observables ob = computeObservables(p, y, 4, 3);
  out.S2 = ob.order.S2;
  out.S4 = ob.S4;
  out.eta = ob.order.eta_deg;
  out.tail = ob.tail;
  // Pointwise on the grid against f_eq(u·n), n at the expected angle.
  const Eigen::Vector3d n(std::cos(a), std::sin(a), 0.0);
  auto& t = p.transform();
  std::vector<double> f(t.gridSize());
  t.synthesize(y.data(), f.data());
  double maxDiff = 0.0, maxEq = 0.0;
  for (int r = 0; r < t.rings(); ++r)
    for (int j = 0; j < t.nPhi(); ++j) {
      const auto u = t.grid().point(r, j);
      const double feq = eq.distribution.value(n.dot(Eigen::Vector3d(u[0], u[1], u[2])));
      maxEq = std::max(maxEq, feq);
      maxDiff = std::max(maxDiff, std::abs(f[static_cast<std::size_t>(r) * t.nPhi() + j] - feq));
    }
  out.pointwise = maxDiff / maxEq;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

EquilibriumBranch equilibrium(const Case& c) {
  const auto U = ExcludedVolumeKernel(c.kernel, c.alpha, 8).stericStrengths(c.phi);
  const auto branches = EquilibriumSolver::solve(U);
  return branches[EquilibriumSolver::globalMinimum(branches)];
}

void report(const Case& c, const char* what, const Outcome& o, const EquilibriumBranch& eq) {
  std::printf("[ equil   ] %-13s %-26s %-13s %-8s S2 %.12f (dS2 %+.1e) S4 %.12f (dS4 %+.1e) |df|/max f %.1e tail %.1e "
              "strain %.2g, %.2f s\n",
              c.name.c_str(), what, o.result.method.c_str(), toString(o.result.status).c_str(), o.S2, o.S2 - eq.S2(), o.S4,
              o.S4 - eq.S4(), o.pointwise, o.tail, o.result.strain, o.seconds);
}

void expectEquilibrium(const Case& c, const Outcome& o, const EquilibriumBranch& eq, double angleDeg) {
  EXPECT_EQ(o.result.status, granlc::solver::SteadyStatus::Steady);
  EXPECT_LE(o.tail, 1e-12) << "L = " << c.L << " does not resolve f";
  EXPECT_NEAR(o.S2, eq.S2(), 1e-9);
  EXPECT_NEAR(o.S4, eq.S4(), 1e-9);
  EXPECT_NEAR(o.eta, angleDeg, 1e-6);
  EXPECT_LE(o.pointwise, 1e-8);
}

}  // namespace

// CVODE, constant D_r = 0.1, nematic start along x and a perturbed isotropic start tilted to
// 30° (with J = 0 the director keeps the angle of the perturbation: every rotation of f_eq
// is steady, and the reflection across the plane containing n and z is preserved).
TEST(SolverEquilibrium, CvodeSteadyStateIsMaierSaupeConstantDr) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const EquilibriumBranch eq = equilibrium(c);
    ASSERT_EQ(eq.kind, "prolate");
    const Outcome nem = solveAndCompare(c, Diff::Constant, Start::Nematic, SteadyOptions::Method::Cvode, eq, 0.0);
    report(c, "constant Dr, nematic", nem, eq);
    expectEquilibrium(c, nem, eq, 0.0);
    const Outcome per = solveAndCompare(c, Diff::Constant, Start::Perturbed, SteadyOptions::Method::Cvode, eq, 30.0);
    report(c, "constant Dr, perturbed 30°", per, eq);
    expectEquilibrium(c, per, eq, 30.0);
  }
}

// The tube model D_r(S2) (nonlinear through D_r, ~1e-4): the same steady state.
TEST(SolverEquilibrium, CvodeSteadyStateIsMaierSaupeTubeModel) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const EquilibriumBranch eq = equilibrium(c);
    const Outcome nem = solveAndCompare(c, Diff::Tube, Start::Nematic, SteadyOptions::Method::Cvode, eq, 0.0);
    report(c, "tube, nematic", nem, eq);
    expectEquilibrium(c, nem, eq, 0.0);
    const Outcome per = solveAndCompare(c, Diff::Tube, Start::Perturbed, SteadyOptions::Method::Cvode, eq, 30.0);
    report(c, "tube, perturbed 30°", per, eq);
    expectEquilibrium(c, per, eq, 30.0);
  }
}

// KINSOL (normalisation replacing the f_00 equation, director pinned since J = 0), with time
// integration as the fallback: whichever path produced it, the answer is the equilibrium —
// in particular not the isotropic root (an exact fixed point) from a clearly nematic start.
TEST(SolverEquilibrium, KinsolSteadyStateIsMaierSaupe) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const EquilibriumBranch eq = equilibrium(c);
    for (Diff d : {Diff::Constant, Diff::Tube}) {
      const Outcome k = solveAndCompare(c, d, Start::Nematic, SteadyOptions::Method::Kinsol, eq, 0.0);
      report(c, d == Diff::Constant ? "KINSOL constant, nematic" : "KINSOL tube, nematic", k, eq);
      EXPECT_TRUE(k.result.method == "kinsol" || k.result.method == "kinsol->cvode") << k.result.method;
      EXPECT_GT(k.S2, 0.5) << "KINSOL returned the isotropic root from a nematic start (S2 = " << k.S2 << ")";
      expectEquilibrium(c, k, eq, 0.0);
    }
  }
}
