// Verification of the linear content of the Smoluchowski operator (SmoluchowskiProblem)
// against analytic results (docs/model.md §2, §4):
//   * the diffusion term: with J = 0, U = 0, D_r = 1, rhs(Y_lm) = −l(l+1) Y_lm;
//   * linear stability of the isotropic state with J = 0: a small Y_lm perturbation decays
//     at rate l(l+1) D_r (1 − U_l/(2l+1)) — read off both from a central finite difference
//     of rhs (Rayleigh quotient, independent of the time integrator) and from the decay of
//     a 1e-6 perturbation integrated by CVODE;
//   * the pure-P2 Maier–Saupe transition seen by the dynamics: the nematic branch at the
//     transition U = 4.5415 has S2 = 0.4290; it is metastable between the fold (4.4877)
//     and the transition, the isotropic state is unstable above U = 5, and below the fold
//     every start decays to the isotropic state;
//   * conservation of the normalisation in a run with drift.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "solver/steady/CvodeIntegrator.hpp"
#include "solver/model/DrivingFlux.hpp"
#include "solver/equilibrium/EquilibriumSolver.hpp"
#include "solver/model/InitialState.hpp"
#include "stats/NematicTensor.hpp"
#include "solver/observe/Observables.hpp"
#include "solver/model/SmoluchowskiProblem.hpp"
#include "solver/basis/SphericalGrid.hpp"
#include "solver/steady/SteadyStateSolver.hpp"

using namespace granlc::solver;

namespace {

constexpr double kPi = std::numbers::pi;
const double kF00 = 0.5 / std::sqrt(kPi);  // f_00 of a normalised distribution

SmoluchowskiModel pureModel(int l, double Ul, double dr) {
  SmoluchowskiModel m;
  m.U.assign(static_cast<std::size_t>(l) + 1, 0.0);
  m.U[static_cast<std::size_t>(l)] = Ul;
  m.drive = DrivingFlux::none();
  m.diffusivity = RotationalDiffusivity::constant(dr);
  return m;
}

double analyticRate(int l, double Ul, double dr) { return l * (l + 1.0) * dr * (1.0 - Ul / (2.0 * l + 1.0)); }

double S2of(SmoluchowskiProblem& p, const std::vector<double>& c) { return granlc::stats::nematicOrder(p.secondMoment(c.data())).S2; }

}  // namespace

// ∇² in the basis: rhs(e_k) = −l(l+1) e_k with J = 0, U = 0, D_r = 1 (rhs is linear then).
TEST(SolverLinear, LaplacianEigenvalues) {
  for (Symmetry sym : {Symmetry::Full, Symmetry::Reflection}) {
    SmoluchowskiModel m;  // U empty, drive none, D = 1
    SmoluchowskiProblem p(m, 16, sym);
    const auto& b = p.basis();
    std::vector<double> y(p.size()), d(p.size());
    double worst = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k) {
      std::fill(y.begin(), y.end(), 0.0);
      y[k] = 1.0;
      p.rhs(0.0, y.data(), d.data());
      const int l = b.degreeOf(k);
      for (std::size_t i = 0; i < p.size(); ++i) {
        const double expect = i == k ? -l * (l + 1.0) : 0.0;
        worst = std::max(worst, std::abs(d[i] - expect));
      }
    }
    EXPECT_LE(worst, 1e-12) << (sym == Symmetry::Full ? "full" : "reflection");
  }
}

// Jacobian–vector product at the isotropic state by a central difference (rhs is exactly
// quadratic in f for a constant D_r, so the central difference has no truncation error):
// every Y_lm is an eigenvector with eigenvalue −l(l+1) D (1 − U_l/(2l+1)).
TEST(SolverLinear, IsotropicLinearisationRayleighQuotient) {
  struct Case {
    int lU;
    double U;
  };
  const double dr = 0.1;
  double worstRel = 0.0;
  for (Case c : {Case{2, 3.0}, Case{2, 4.5415}, Case{2, 6.0}, Case{4, 6.0}, Case{4, 12.0}}) {
    SmoluchowskiProblem p(pureModel(c.lU, c.U, dr), 8, Symmetry::Full);
    const auto& b = p.basis();
    const auto iso = isotropicState(b);
    const double eps = 1e-4 * kF00;
    std::vector<double> yp(p.size()), ym(p.size()), dp(p.size()), dm(p.size());
    for (int l : {2, 4}) {
      for (int mm = -l; mm <= l; ++mm) {
        const std::size_t k = b.index(l, mm);
        yp = iso;
        ym = iso;
        yp[k] += eps;
        ym[k] -= eps;
        p.rhs(0.0, yp.data(), dp.data());
        p.rhs(0.0, ym.data(), dm.data());
        std::vector<double> jv(p.size());
        for (std::size_t i = 0; i < p.size(); ++i) jv[i] = (dp[i] - dm[i]) / (2.0 * eps);
        const double lambda = jv[k];  // Rayleigh quotient ⟨e_k, J e_k⟩
        const double expect = -analyticRate(l, l == c.lU ? c.U : 0.0, dr);
        double offDiag = 0.0;
        for (std::size_t i = 0; i < p.size(); ++i)
          if (i != k) offDiag = std::max(offDiag, std::abs(jv[i]));
        const double rel = std::abs(lambda - expect) / std::abs(expect);
        worstRel = std::max(worstRel, rel);
        EXPECT_LE(rel, 1e-8) << "U" << c.lU << " = " << c.U << ", (l, m) = (" << l << ", " << mm << "): " << lambda
                             << " vs " << expect;
        EXPECT_LE(offDiag, 1e-8 * std::abs(expect)) << "Y_lm is not an eigenvector: (l, m) = (" << l << ", " << mm << ")";
      }
    }
  }
  std::printf("[ linear  ] Rayleigh quotient: worst relative error of the decay rates %.2e\n", worstRel);
}

// The same rates from the time integration of a 1e-6 perturbation: fit the exponential
// between two CVODE outputs (rtol 1e-12). Y_22 (resp. Y_44) squared has no Y_22 (Y_44)
// component, so the nonlinear correction to the fitted rate is O(amplitude²).
TEST(SolverLinear, IsotropicDecayRatesFromCvode) {
  struct Case {
    int lU;
    double U;
    int l;  // perturbed degree (m = l)
  };
  const double dr = 0.1;
  for (Case c : {Case{2, 3.0, 2}, Case{2, 3.0, 4}, Case{4, 6.0, 4}, Case{4, 6.0, 2}}) {
    SmoluchowskiProblem p(pureModel(c.lU, c.U, dr), 8, Symmetry::Reflection);
    const auto& b = p.basis();
    auto y = isotropicState(b);
    const std::size_t k = b.index(c.l, c.l);
    y[k] = 1e-6 * kF00;
    CvodeOptions o;
    o.rtol = 1e-12;
    o.atol = 1e-24;
    o.linear_solver = CvodeOptions::LinearSolver::Dense;
    CvodeIntegrator cv(p, 0.0, y, o);
    const double expect = analyticRate(c.l, c.l == c.lU ? c.U : 0.0, dr);
    const double g1 = 0.5 / expect, g2 = 2.5 / expect;
    std::vector<double> y1, y2;
    cv.advance(g1, y1);
    cv.advance(g2, y2);
    const double rate = std::log(y1[k] / y2[k]) / (g2 - g1);
    const double rel = std::abs(rate - expect) / expect;
    std::printf("[ linear  ] CVODE decay: U%d = %g, l = %d: rate %.12f, analytic %.12f, rel. error %.2e\n", c.lU, c.U,
                c.l, rate, expect, rel);
    EXPECT_LE(rel, 1e-6) << "U" << c.lU << " = " << c.U << ", l = " << c.l;
  }
}

// Pure P2 (U4 = 0), docs/model.md §4: at the transition U = 4.5415 the nematic branch has
// S2 = 0.4290; the dynamics from a nematic start finds it.
TEST(SolverLinear, PureP2NematicBranchAtTransition) {
  SmoluchowskiProblem p(pureModel(2, 4.5415, 1.0), 28, Symmetry::Reflection);
  const auto y0 = nematicState(p.transform(), 5.0, {1.0, 0.0, 0.0});
  SteadyOptions o;
  o.steady_tol = 1e-10;
  o.rtol = 1e-10;
  o.atol = 1e-14;
  o.linear_solver = CvodeOptions::LinearSolver::Gmres;
  const auto r = SteadyStateSolver(o).run(p, y0);
  ASSERT_EQ(r.status, granlc::solver::SteadyStatus::Steady);
  const double S2 = S2of(p, r.coeffs);
  const double tail = degreeSpectrum(p.basis(), r.coeffs).back();
  std::printf("[ linear  ] pure P2 at U = 4.5415: S2 = %.8f (strain %.3g, tail %.2e)\n", S2, r.strain, tail);
  EXPECT_NEAR(S2, 0.4290, 1e-4);
  EXPECT_LE(tail, 1e-12);  // L = 28 resolves this broad f
}

// Between the fold (4.4877) and the transition (4.5415) both states are locally stable:
// the dynamics keeps a nematic start nematic and lets a perturbed isotropic start decay.
TEST(SolverLinear, PureP2MetastableBetweenFoldAndTransition) {
  const double U = 4.51;
  SmoluchowskiProblem p(pureModel(2, U, 1.0), 24, Symmetry::Reflection);
  SteadyOptions o;
  o.steady_tol = 1e-10;
  o.rtol = 1e-10;
  o.atol = 1e-14;
  o.linear_solver = CvodeOptions::LinearSolver::Gmres;
  const auto nem = SteadyStateSolver(o).run(p, nematicState(p.transform(), 5.0, {1.0, 0.0, 0.0}));
  ASSERT_EQ(nem.status, granlc::solver::SteadyStatus::Steady);
  const double S2n = S2of(p, nem.coeffs);
  // The stable nematic branch of the mean field (not the global minimum here).
  const auto branches = EquilibriumSolver::solve({0.0, 0.0, U});
  double S2branch = -1.0;
  bool nematicIsGlobal = true;
  for (const auto& br : branches)
    if (br.kind == "prolate" && br.stable) {
      S2branch = br.S2();
      nematicIsGlobal = br.globalMinimum;
    }
  ASSERT_GT(S2branch, 0.3);
  EXPECT_FALSE(nematicIsGlobal) << "below the transition the isotropic state is the global minimum";
  EXPECT_NEAR(S2n, S2branch, 1e-8);
  const auto iso = SteadyStateSolver(o).run(p, perturbedState(p.basis(), 0.05, 0.0));
  ASSERT_EQ(iso.status, granlc::solver::SteadyStatus::Steady);
  EXPECT_LT(S2of(p, iso.coeffs), 1e-9);
  std::printf("[ linear  ] pure P2 at U = %.2f: nematic start S2 = %.8f (branch %.8f), perturbed start S2 = %.2e\n", U, S2n,
              S2branch, S2of(p, iso.coeffs));
}

// Above U = 5 the isotropic state is unstable: a small perturbation grows into the nematic
// (the global minimum); below the fold every start decays to the isotropic state.
TEST(SolverLinear, PureP2IsotropicStabilityLimits) {
  SteadyOptions o;
  o.steady_tol = 1e-10;
  o.rtol = 1e-10;
  o.atol = 1e-14;
  o.linear_solver = CvodeOptions::LinearSolver::Gmres;
  {
    const double U = 5.2;
    SmoluchowskiProblem p(pureModel(2, U, 1.0), 24, Symmetry::Reflection);
    const auto r = SteadyStateSolver(o).run(p, perturbedState(p.basis(), 1e-3, 0.0));
    ASSERT_EQ(r.status, granlc::solver::SteadyStatus::Steady);
    const auto branches = EquilibriumSolver::solve({0.0, 0.0, U});
    const double S2eq = branches[EquilibriumSolver::globalMinimum(branches)].S2();
    ASSERT_GT(S2eq, 0.5);
    EXPECT_NEAR(S2of(p, r.coeffs), S2eq, 1e-8);
    std::printf("[ linear  ] pure P2 at U = %.2f: perturbed start grows to S2 = %.8f (equilibrium %.8f)\n", U,
                S2of(p, r.coeffs), S2eq);
  }
  {
    const double U = 4.47;
    SmoluchowskiProblem p(pureModel(2, U, 1.0), 24, Symmetry::Reflection);
    for (double strength : {5.0, 20.0}) {
      const auto r = SteadyStateSolver(o).run(p, nematicState(p.transform(), strength, {1.0, 0.0, 0.0}));
      ASSERT_EQ(r.status, granlc::solver::SteadyStatus::Steady);
      EXPECT_LT(S2of(p, r.coeffs), 1e-9) << "nematic start, strength " << strength;
    }
    const auto r = SteadyStateSolver(o).run(p, perturbedState(p.basis(), 0.5, 30.0));
    ASSERT_EQ(r.status, granlc::solver::SteadyStatus::Steady);
    EXPECT_LT(S2of(p, r.coeffs), 1e-9);
  }
}

// Normalisation in a run with drift (Jeffery, α = 5, D_r = 0.05, a P2 potential, 20 strain
// units): f_00 and the integral of f (on the problem grid and on an independent grid) stay 1.
TEST(SolverLinear, NormalisationConservedWithDrift) {
  SmoluchowskiModel m = pureModel(2, 3.0, 0.05);
  m.drive = DrivingFlux::jeffery(5.0);
  const int L = 24;
  SmoluchowskiProblem p(m, L, Symmetry::Reflection);
  const double a = 30.0 * kPi / 180.0;
  const auto y0 = nematicState(p.transform(), 4.0, {std::cos(a), std::sin(a), 0.0});
  SteadyOptions o;
  o.fixed_strain = 20.0;
  o.rtol = 1e-10;
  o.atol = 1e-14;
  o.linear_solver = CvodeOptions::LinearSolver::Gmres;
  const auto r = SteadyStateSolver(o).run(p, y0);
  EXPECT_EQ(r.status, granlc::solver::SteadyStatus::StrainReached);
  EXPECT_NEAR(r.strain, 20.0, 1e-9);
  EXPECT_LE(std::abs(r.coeffs[0] - y0[0]), 1e-12 * y0[0]);
  std::vector<double> g(p.transform().gridSize());
  p.transform().synthesize(r.coeffs.data(), g.data());
  EXPECT_NEAR(p.transform().integrate(g.data()), 1.0, 1e-12);
  // An independent (full, finer) Gauss–Legendre × uniform grid with pointwise evaluation.
  const SphericalGrid fine(2 * L + 3, 2 * L + 6);
  std::vector<double> fg(fine.size()), yb(p.size());
  for (int i = 0; i < fine.nTheta(); ++i)
    for (int j = 0; j < fine.nPhi(); ++j) {
      p.basis().evaluate(fine.point(i, j), yb.data());
      double v = 0.0;
      for (std::size_t k = 0; k < yb.size(); ++k) v += yb[k] * r.coeffs[k];
      fg[static_cast<std::size_t>(i) * fine.nPhi() + j] = v;
    }
  EXPECT_NEAR(fine.integrate(fg.data()), 1.0, 1e-12);
  // Something did happen: the director moved from 30° and the distribution changed.
  EXPECT_GT(std::abs(granlc::stats::nematicOrder(p.secondMoment(r.coeffs.data())).eta_deg - 30.0), 1.0);
}
