// The two stability checks of a stationary state (solver/steady/StabilityCheck.hpp): the
// Cayley power iteration and shift-invert Arnoldi on the factorisation Newton holds.
//   * isotropic state, no drive, constant D̃_r, pure P2 potential: the l = 2 perturbations
//     grow at exactly λ = 6 D̃_r (U2/5 − 1) (docs/model.md §4.4); Arnoldi's rightmost Ritz
//     value equals it to 1e-9 and its verdict flips at U2 = 5 (the Cayley power iteration
//     agrees away from U2 = 5 and misses the weak growth at 5.1);
//   * a saddle and an attractor of the screened-Jeffery drive (Newton from −8° and +9°): the
//     rightmost Ritz value equals the rightmost eigenvalue of the dense difference-quotient
//     Jacobian (tests/support/DenseSpectrum.hpp), and both checks agree on the verdict and
//     on the growth to 1e-3.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "solver/SolveConfig.hpp"
#include "solver/model/InitialState.hpp"
#include "solver/model/SmoluchowskiProblem.hpp"
#include "solver/steady/SparsePreconditioner.hpp"
#include "solver/steady/StabilityCheck.hpp"
#include "solver/steady/SteadyStateSolver.hpp"
#include "stats/NematicTensor.hpp"
#include "tests/support/DenseSpectrum.hpp"

using namespace granlc::solver;

namespace {

StabilityReport arnoldiAt(SmoluchowskiProblem& p, const std::vector<double>& y) {
  SmoluchowskiPreconditioner pc(p);
  pc.setupSteady(y.data(), {});
  return arnoldiStability([&pc](const double* r, double* z) { pc.solve(r, z); }, y.size());
}

TEST(StabilityCheck, IsotropicStateGrowsAtTheAnalyticRate) {
  const double D = 0.1;
  for (const double U2 : {3.0, 4.9, 5.1, 10.0}) {
    SCOPED_TRACE(U2);
    SmoluchowskiModel m;
    m.U = {0.0, 0.0, U2};
    m.drive = DrivingFlux::none();
    m.diffusivity = RotationalDiffusivity::constant(D);
    SmoluchowskiProblem p(m, 16, Symmetry::Reflection);
    const auto y = isotropicState(p.basis());
    const StabilityReport a = arnoldiAt(p, y);
    ASSERT_GT(a.converged, 0);
    const double expected = 6.0 * D * (U2 / 5.0 - 1.0);
    EXPECT_NEAR(a.rate, expected, 1e-9);
    EXPECT_EQ(a.stable, U2 < 5.0);
    EXPECT_EQ(checkStability(p, y).stable, U2 < 5.0);
    // The Cayley power iteration decides the clear cases; next to U2 = 5 it is too slow.
    if (std::abs(U2 - 5.0) > 1.0) {
      EXPECT_EQ(cayleyPowerIteration(p, y).stable, U2 < 5.0);
    }
  }
}

TEST(StabilityCheck, ArnoldiAgreesWithTheDenseSpectrumAtASaddleAndAnAttractor) {
  SolveConfig c;  // screened Jeffery (η0 = 12°), α = 5, φ = 0.6
  c.diffusivity = "constant";
  c.dr = 0.1;
  const int L = 20;
  int saddles = 0, attractors = 0;
  for (const double start : {-8.0, 9.0}) {
    SCOPED_TRACE(start);
    SmoluchowskiProblem p(c.model(L), L, c.resolvedSymmetry());
    const double a = start * std::numbers::pi / 180.0;
    std::vector<double> y = nematicState(p.transform(), 5.0, {std::cos(a), std::sin(a), 0.0});
    SteadyOptions so;
    so.method = SteadyOptions::Method::Kinsol;
    so.check_stability = false;
    SteadyResult out;
    ASSERT_TRUE(SteadyStateSolver(so).newton(p, y, out));
    const double dense = granlc::testsupport::rightmostEigenvalue(p, y);
    const StabilityReport ar = arnoldiAt(p, y);
    const StabilityReport pw = cayleyPowerIteration(p, y);
    ASSERT_GT(ar.converged, 0);
    std::printf("[ stability ] start %+.0f deg: eta %.3f, dense %.6e, Arnoldi rate %.6e growth %.5f, power growth %.5f\n",
                start, granlc::stats::nematicOrder(p.secondMoment(y.data())).eta_deg, dense, ar.rate, ar.growth, pw.growth);
    EXPECT_NEAR(ar.rate, dense, 1e-5);
    EXPECT_EQ(ar.stable, dense < 0.0);
    EXPECT_EQ(pw.stable, ar.stable);
    if (!ar.stable) {
      EXPECT_NEAR(ar.growth, pw.growth, 1e-3);
    }
    EXPECT_EQ(checkStability(p, y).stable, ar.stable);
    (ar.stable ? attractors : saddles)++;
  }
  EXPECT_EQ(saddles, 1);
  EXPECT_EQ(attractors, 1);
}

}  // namespace
