// Spectral convergence of the steady Smoluchowski solution to the analytic Maier–Saupe /
// Parsons–Lee equilibrium (docs/model.md §2.1, §2.6), and the 2D projection of the solved f
// against direct sampling (docs/model.md §1).
//
//   * α = 5, φ = 0.6 spheroids (spheroid-bp kernel), J = 0, constant D_r: the relative L2
//     error ‖f − f_eq‖/‖f_eq‖ on the sphere (grid quadrature), with
//     f_eq(u) = exp(U2 S2 P2(u·n) + U4 S4 P4(u·n))/Z the global-minimum branch of
//     EquilibriumSolver, falls geometrically with L = 24 … 64 to ≤ 1e-10;
//   * Observables' g2d (θ_2d on [−90°, 90°]) agrees with a histogram of θ_2d from u sampled
//     (exact rejection sampling) from the spectral f itself, projected on the plane that
//     contains the director and the gradient axis.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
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

std::vector<double> spheroidStrengths() {
  return ExcludedVolumeKernel(KernelKind::SpheroidBernePechukas, 5.0, 8).stericStrengths(0.6);
}

SmoluchowskiModel equilibriumModel() {
  SmoluchowskiModel m;
  m.U = spheroidStrengths();
  m.drive = DrivingFlux::none();
  m.diffusivity = RotationalDiffusivity::constant(0.1);
  return m;
}

SteadyOptions tightOptions() {
  SteadyOptions o;
  o.steady_tol = 1e-12;
  o.rtol = 1e-12;
  o.atol = 1e-16;
  o.max_strain = 1e6;
  o.linear_solver = CvodeOptions::LinearSolver::Gmres;
  return o;
}

}  // namespace

TEST(SolverConvergence, SteadyStateConvergesGeometricallyToMaierSaupe) {
  const auto branches = EquilibriumSolver::solve(spheroidStrengths());
  const EquilibriumBranch& eq = branches[EquilibriumSolver::globalMinimum(branches)];
  ASSERT_EQ(eq.kind, "prolate");
  const MaierSaupeDistribution& ms = eq.distribution;
  const std::vector<int> Ls = {24, 32, 40, 48, 56, 64};
  std::vector<double> errors;
  std::vector<double> prev;
  std::unique_ptr<SphericalHarmonicBasis> prevBasis;
  for (int L : Ls) {
    const auto t0 = std::chrono::steady_clock::now();
    SmoluchowskiProblem p(equilibriumModel(), L, Symmetry::Reflection);
    // Nematic start along x at the first L, then continuation from the previous L.
    const auto y0 = prevBasis ? SphericalHarmonicBasis::convert(*prevBasis, prev.data(), p.basis())
                              : nematicState(p.transform(), 5.0, {1.0, 0.0, 0.0});
    const auto r = SteadyStateSolver(tightOptions()).run(p, y0);
    ASSERT_EQ(r.status, granlc::solver::SteadyStatus::Steady) << "L = " << L;
    const granlc::stats::NematicOrder q = granlc::stats::nematicOrder(p.secondMoment(r.coeffs.data()));
    ASSERT_GT(q.director.x(), 1.0 - 1e-12);  // the director stays along x (symmetry)
    auto& t = p.transform();
    std::vector<double> f(t.gridSize()), d2(t.gridSize()), e2(t.gridSize());
    t.synthesize(r.coeffs.data(), f.data());
    const int nPhi = t.nPhi();
    for (int ring = 0; ring < t.rings(); ++ring)
      for (int j = 0; j < nPhi; ++j) {
        const std::size_t k = static_cast<std::size_t>(ring) * nPhi + j;
        const double feq = ms.value(t.grid().point(ring, j)[0]);  // u·n with n = x
        d2[k] = (f[k] - feq) * (f[k] - feq);
        e2[k] = feq * feq;
      }
    const double err = std::sqrt(t.integrate(d2.data()) / t.integrate(e2.data()));
    errors.push_back(err);
    std::printf("[ converge] L = %2d (%4zu unknowns): rel. L2 error %.3e, S2 - S2eq = %+.2e, tail %.2e, %.2f s\n", L,
                p.size(), err, q.S2 - eq.S2(), degreeSpectrum(p.basis(), r.coeffs).back(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    prev = r.coeffs;
    prevBasis = std::make_unique<SphericalHarmonicBasis>(p.basis());
  }
  // Geometric decay until the floor: each error at most 0.3× the previous one while above
  // 1e-10, and the last ≤ 1e-10.
  for (std::size_t i = 1; i < errors.size(); ++i) {
    if (errors[i - 1] > 1e-10) {
      EXPECT_LE(errors[i], 0.3 * errors[i - 1]) << "L = " << Ls[i];
    }
  }
  EXPECT_LE(errors.back(), 1e-10);
  // Roughly linear log-error: the L = 24 … 48 slopes (decades per 8 degrees) stay within a
  // factor 2 of each other (the spectrum of f_eq decays like a Gaussian-tempered geometric
  // series, so the slope grows slowly).
  for (std::size_t i = 2; i < errors.size() && errors[i] > 1e-10; ++i) {
    const double s1 = std::log10(errors[i - 2] / errors[i - 1]), s2 = std::log10(errors[i - 1] / errors[i]);
    EXPECT_GT(s2, 0.5 * s1);
    EXPECT_LT(s2, 2.0 * s1);
  }
}

// g2d of Observables against a histogram of θ_2d of u sampled from the solved f.
TEST(SolverConvergence, ProjectionMatchesSampling) {
  const int L = 48;
  SmoluchowskiProblem p(equilibriumModel(), L, Symmetry::Reflection);
  SteadyOptions o;
  o.steady_tol = 1e-10;
  o.rtol = 1e-10;
  o.atol = 1e-14;
  o.linear_solver = CvodeOptions::LinearSolver::Gmres;
  const auto r = SteadyStateSolver(o).run(p, nematicState(p.transform(), 5.0, {1.0, 0.0, 0.0}));
  ASSERT_EQ(r.status, granlc::solver::SteadyStatus::Steady);
  const auto tSample = std::chrono::steady_clock::now();
  const Observables ob = computeObservables(p, r.coeffs, 90, 15);
  ASSERT_EQ(ob.theta2d_deg.size(), 180u);
  ASSERT_NEAR(ob.theta2d_deg.front(), -89.5, 1e-9);
  ASSERT_NEAR(ob.theta2d_deg.back(), 89.5, 1e-9);
  const double d1 = kPi / 180.0;  // 1° in radians
  double norm = 0.0;
  for (double g : ob.g2d) norm += g * d1;
  EXPECT_NEAR(norm, 1.0, 1e-4);

  // Exact rejection sampling from the spectral f. Proposal: piecewise constant in t = u·n
  // (nT bins on [0, 1], both signs), uniform azimuth about n; envelope e_i ≥ f on bin i,
  // from a fine scan with a safety factor; every accepted u would be wrong if f > e_i, so
  // such events are counted and must not occur.
  const auto& b = p.basis();
  const Eigen::Vector3d n = ob.order.director;
  const Eigen::Vector3d m = Eigen::Vector3d::UnitZ().cross(n).normalized();  // in the flow–gradient plane
  const Eigen::Vector3d k = n.cross(m);
  std::vector<double> work(b.size());
  auto fAt = [&](double t, double psi) {
    const double s = std::sqrt(std::max(0.0, 1.0 - t * t));
    const Eigen::Vector3d u = t * n + s * (std::cos(psi) * m + std::sin(psi) * k);
    b.evaluate({u.x(), u.y(), u.z()}, work.data());
    double v = 0.0;
    for (std::size_t i = 0; i < work.size(); ++i) v += work[i] * r.coeffs[i];
    return v;
  };
  const int nT = 200, nPsiScan = 24;
  std::vector<double> env(nT), cum(nT + 1, 0.0);
  for (int i = 0; i < nT; ++i) {
    double mx = 0.0;
    for (int a = 0; a <= 4; ++a) {
      const double t = (i + a / 4.0) / nT;
      for (int j = 0; j < nPsiScan; ++j) mx = std::max(mx, fAt(t, 2.0 * kPi * j / nPsiScan));
    }
    env[i] = 1.15 * mx;
    cum[i + 1] = cum[i] + env[i];
  }
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> U01(0.0, 1.0);
  const int N = 200000;
  const int nb = 60;  // 3° histogram bins on [−90°, 90°)
  std::vector<double> counts(nb, 0.0);
  long proposals = 0, violations = 0;
  for (int accepted = 0; accepted < N;) {
    ++proposals;
    const double c = U01(rng) * cum[nT];
    const int i = static_cast<int>(std::upper_bound(cum.begin(), cum.end(), c) - cum.begin()) - 1;
    const double t = (std::min(i, nT - 1) + U01(rng)) / nT * (U01(rng) < 0.5 ? -1.0 : 1.0);
    const double psi = 2.0 * kPi * U01(rng);
    const double fv = fAt(t, psi);
    const double e = env[std::min(i, nT - 1)];
    if (fv > e) ++violations;
    if (U01(rng) * e > fv) continue;
    ++accepted;
    const double s = std::sqrt(std::max(0.0, 1.0 - t * t));
    const Eigen::Vector3d u = t * n + s * (std::cos(psi) * m + std::sin(psi) * k);
    double th = std::atan2(u.dot(m), u.dot(n));  // angle of the projection on span(n, m)
    if (th >= 0.5 * kPi) th -= kPi;
    if (th < -0.5 * kPi) th += kPi;
    const int bin = std::min(nb - 1, static_cast<int>((th + 0.5 * kPi) / kPi * nb));
    counts[bin] += 1.0;
  }
  EXPECT_EQ(violations, 0) << "the envelope does not bound f";
  // Expected bin probabilities from g2d (three 1° midpoints per 3° bin).
  std::vector<double> pexp(nb, 0.0), pwrong(nb, 0.0);
  for (int i = 0; i < 180; ++i) pexp[i / 3] += ob.g2d[static_cast<std::size_t>(i)] * d1 / norm;
  // Negative control: the 3D polar pdf f̃(θ) used as if it were the 2D one (symmetrised).
  double wn = 0.0;
  for (int i = 0; i < 180; ++i) {
    const int j = i < 90 ? 89 - i : i - 90;  // |θ_2d| bin of f̃ on [0°, 90°]
    pwrong[i / 3] += ob.f_tilde[static_cast<std::size_t>(j)];
    wn += ob.f_tilde[static_cast<std::size_t>(j)];
  }
  for (double& v : pwrong) v /= wn;
  double chi2 = 0.0, chi2wrong = 0.0, worstSigma = 0.0;
  int dof = 0;
  double restObs = 0.0, restExp = 0.0, restWrong = 0.0;
  for (int i = 0; i < nb; ++i) {
    const double e = N * pexp[i];
    const double sigma = std::sqrt(e * (1.0 - pexp[i]));
    worstSigma = std::max(worstSigma, std::abs(counts[i] - e) / std::max(sigma, 1.0));
    EXPECT_LE(std::abs(counts[i] - e), 4.0 * std::max(sigma, 1.0))
        << "bin at " << -90.0 + 3.0 * (i + 0.5) << " deg: " << counts[i] << " vs " << e;
    if (e >= 10.0) {
      chi2 += (counts[i] - e) * (counts[i] - e) / e;
      chi2wrong += (counts[i] - N * pwrong[i]) * (counts[i] - N * pwrong[i]) / e;
      ++dof;
    } else {
      restObs += counts[i];
      restExp += e;
      restWrong += N * pwrong[i];
    }
  }
  if (restExp > 0.0) {
    chi2 += (restObs - restExp) * (restObs - restExp) / std::max(restExp, 1.0);
    chi2wrong += (restObs - restWrong) * (restObs - restWrong) / std::max(restExp, 1.0);
    ++dof;
  }
  dof -= 1;  // the total is fixed
  const double limit = dof + 4.0 * std::sqrt(2.0 * dof);
  std::printf("[ converge] projection: %d samples (%.0f%% accepted), chi2 = %.1f for %d dof (limit %.1f), worst bin %.2f sigma; "
              "negative control chi2 = %.3g\n",
              N, 100.0 * N / static_cast<double>(proposals), chi2, dof, limit, worstSigma, chi2wrong);
  EXPECT_LT(chi2, limit);
  EXPECT_GT(chi2wrong, 10.0 * limit);  // the test can tell a wrong distribution apart
  std::printf("[ converge] projection: observables + sampling %.2f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - tSample).count());
}

// An under-resolved truncation (L = 40 for α = 5, φ = 0.6: tail ~1e-6, f slightly negative
// near θ = 90° about n) is a resolution warning (docs/model.md §2.6), not a failure: the
// observables must still be computed, with f_min < 0 reported and a normalised g2d.
TEST(SolverConvergence, ObservablesOfUnderResolvedSolution) {
  SmoluchowskiProblem p(equilibriumModel(), 40, Symmetry::Reflection);
  SteadyOptions o;
  o.steady_tol = 1e-10;
  o.rtol = 1e-10;
  o.atol = 1e-14;
  o.linear_solver = CvodeOptions::LinearSolver::Gmres;
  const auto r = SteadyStateSolver(o).run(p, nematicState(p.transform(), 5.0, {1.0, 0.0, 0.0}));
  ASSERT_EQ(r.status, granlc::solver::SteadyStatus::Steady);
  Observables ob;
  ASSERT_NO_THROW(ob = computeObservables(p, r.coeffs, 90, 15));
  EXPECT_LT(ob.f_min, 0.0);
  EXPECT_GT(ob.tail, 1e-8);
  double norm = 0.0;
  for (double g : ob.g2d) norm += g * kPi / 180.0;
  EXPECT_NEAR(norm, 1.0, 1e-4);
}
