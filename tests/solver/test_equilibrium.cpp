// Tests of the Maier–Saupe / Parsons–Lee equilibrium (solver/equilibrium/EquilibriumSolver,
// solver/equilibrium/MaierSaupeDistribution, solver/equilibrium/EquilibriumConfig). docs/model.md §2.1, §4.
//
// Every reference is independent of the implementation:
//  * docs/model.md §4 numbers (transition, fold, worked numbers, isotropic stability);
//  * pure P2 in closed form with the Dawson function: for exp(a x²) on [0, 1],
//    ∫_0^1 e^{a x²} dx = e^a D(√a)/√a and ⟨x²⟩ = (√a/D(√a) − 1)/(2a);
//  * adaptive GSL quadrature (qag) of integrals of exp(Σ h_l P_l) written in the test;
//  * 40-digit mpmath quadratures (values quoted).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <unistd.h>
#include <filesystem>
#include <functional>
#include <string>
#include <numbers>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_min.h>
#include <gsl/gsl_roots.h>
#include <gsl/gsl_sf_dawson.h>
#include <gsl/gsl_sf_legendre.h>
#include <nlohmann/json.hpp>

#include "core/Error.hpp"
#include "core/ParameterSet.hpp"
#include "io/H5Input.hpp"
#include "solver/equilibrium/EquilibriumConfig.hpp"
#include "solver/equilibrium/EquilibriumSolver.hpp"
#include "solver/equilibrium/MaierSaupeDistribution.hpp"

using granlc::solver::EquilibriumBranch;
using granlc::solver::EquilibriumSolver;
using granlc::solver::MaierSaupeDistribution;

namespace {

// ---- pure P2 in closed form: field h, exponent h P2(x) = (3h/2) x² − h/2 ----
// a = 3h/2 > 0: Z_a = ∫_0^1 e^{a x²} = e^a D(√a)/√a, ⟨x²⟩ = (e^a/Z_a − 1)/(2a);
// a = −b < 0:  Z_a = √π erf(√b)/(2√b),           ⟨x²⟩ = (1 − e^{−b}/Z_a)/(2b).
double x2Average(double a) {
  if (a > 0.0) {
    const double r = std::sqrt(a);
    return (r / gsl_sf_dawson(r) - 1.0) / (2.0 * a);
  }
  const double b = -a;
  const double r = std::sqrt(b);
  const double z = std::sqrt(std::numbers::pi) * std::erf(r) / (2.0 * r);
  return (1.0 - std::exp(-b) / z) / (2.0 * b);
}
double p2Average(double h) { return 1.5 * x2Average(1.5 * h) - 0.5; }
double p2LogZ(double h) {
  const double a = 1.5 * h;
  const double r = std::sqrt(a);
  return -0.5 * h + a + std::log(gsl_sf_dawson(r) / r);
}

double brent(const std::function<double(double)>& f, double lo, double hi, double tol = 1e-15) {
  gsl_function fn;
  fn.function = [](double x, void* p) { return (*static_cast<const std::function<double(double)>*>(p))(x); };
  fn.params = const_cast<std::function<double(double)>*>(&f);
  gsl_root_fsolver* s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  EXPECT_EQ(gsl_root_fsolver_set(s, &fn, lo, hi), GSL_SUCCESS);
  for (int i = 0; i < 200; ++i) {
    gsl_root_fsolver_iterate(s);
    if (gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s), tol, tol) == GSL_SUCCESS) break;
  }
  const double r = gsl_root_fsolver_root(s);
  gsl_root_fsolver_free(s);
  return r;
}

// Self-consistent prolate S2 of pure P2 at U above the fold (stable root).
double p2StableS(double U) {
  return brent([U](double s) { return p2Average(U * s) - s; }, 0.3299, 1.0 - 1e-12);
}

// Adaptive quadrature of g(x) over [0, 1].
double qag(const std::function<double(double)>& g) {
  gsl_function fn;
  fn.function = [](double x, void* p) { return (*static_cast<const std::function<double(double)>*>(p))(x); };
  fn.params = const_cast<std::function<double(double)>*>(&g);
  gsl_integration_workspace* w = gsl_integration_workspace_alloc(2000);
  double result = 0.0;
  double err = 0.0;
  const int status = gsl_integration_qag(&fn, 0.0, 1.0, 1e-15, 1e-13, 2000, GSL_INTEG_GAUSS61, w, &result, &err);
  gsl_integration_workspace_free(w);
  EXPECT_TRUE(status == GSL_SUCCESS || status == GSL_EROUND) << gsl_strerror(status);
  return result;
}

// exp(Σ U_l S_l P_l(x) − shift), written independently with gsl_sf_legendre_Pl.
std::function<double(double)> boltzmann(const std::vector<double>& U, const std::vector<double>& S, double shift) {
  return [U, S, shift](double x) {
    double e = 0.0;
    for (std::size_t l = 2; l < U.size() && l < S.size(); l += 2) e += U[l] * S[l] * gsl_sf_legendre_Pl(static_cast<int>(l), x);
    return std::exp(e - shift);
  };
}

// ⟨P_l⟩ by adaptive quadrature.
double averagePl(const std::vector<double>& U, const std::vector<double>& S, int l) {
  double shift = 0.0;
  for (std::size_t k = 2; k < U.size() && k < S.size(); k += 2) shift += std::fabs(U[k] * S[k]);
  const auto f = boltzmann(U, S, shift);
  const double z = qag(f);
  return qag([&](double x) { return f(x) * gsl_sf_legendre_Pl(l, x); }) / z;
}

std::size_t countKind(const std::vector<EquilibriumBranch>& b, const std::string& kind) {
  std::size_t n = 0;
  for (const auto& x : b) n += x.kind == kind ? 1 : 0;
  return n;
}

const EquilibriumBranch& globalBranch(const std::vector<EquilibriumBranch>& b) {
  return b[EquilibriumSolver::globalMinimum(b)];
}

}  // namespace

class Equilibrium : public ::testing::Test {
 protected:
  void SetUp() override { gsl_set_error_handler_off(); }
};

// docs/model.md §4: transition U = 4.5415, S2 = 0.4290; and against the Dawson closed form
// (F = h S/2 − ln Z(h) = 0 on the nematic side of the fold, U = h/S).
TEST_F(Equilibrium, PureP2Transition) {
  const auto t = EquilibriumSolver::transitionPoint({0.0, 0.0, 1.0});
  EXPECT_NEAR(t.scale, 4.5415, 1e-4);
  EXPECT_NEAR(t.ordered.S2(), 0.4290, 1e-4);
  EXPECT_EQ(t.ordered.kind, "prolate");
  EXPECT_TRUE(t.ordered.stable);
  EXPECT_NEAR(t.ordered.freeEnergy, 0.0, 1e-12);
  const double h = brent([](double hh) { return 0.5 * hh * p2Average(hh) - p2LogZ(hh); }, 1.6, 10.0);
  EXPECT_NEAR(t.scale, h / p2Average(h), 1e-10);
  EXPECT_NEAR(t.ordered.S2(), p2Average(h), 1e-9);
}

// docs/model.md §4: fold U ≈ 4.4877, S2 ≈ 0.3236 — the minimum of U(h) = h/⟨P2⟩_h.
TEST_F(Equilibrium, PureP2Fold) {
  gsl_function fn;
  fn.function = [](double h, void*) { return h / p2Average(h); };
  fn.params = nullptr;
  gsl_min_fminimizer* m = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
  ASSERT_EQ(gsl_min_fminimizer_set(m, &fn, 1.45, 0.5, 4.0), GSL_SUCCESS);
  for (int i = 0; i < 200; ++i) {
    gsl_min_fminimizer_iterate(m);
    if (gsl_min_test_interval(gsl_min_fminimizer_x_lower(m), gsl_min_fminimizer_x_upper(m), 1e-10, 0.0) == GSL_SUCCESS) break;
  }
  const double hf = gsl_min_fminimizer_x_minimum(m);
  const double Uf = gsl_min_fminimizer_f_minimum(m);
  gsl_min_fminimizer_free(m);
  EXPECT_NEAR(Uf, 4.4877, 1e-4);
  EXPECT_NEAR(p2Average(hf), 0.3236, 1e-4);

  const auto below = EquilibriumSolver::solve({0, 0, Uf - 1e-4});
  ASSERT_EQ(below.size(), 1u);
  EXPECT_EQ(below[0].kind, "isotropic");
  const auto above = EquilibriumSolver::solve({0, 0, Uf + 1e-4});
  ASSERT_EQ(above.size(), 3u);
  ASSERT_EQ(countKind(above, "prolate"), 2u);
  // Ordered by decreasing S2: the upper root is stable, the lower one unstable.
  EXPECT_TRUE(above[1].stable);
  EXPECT_FALSE(above[2].stable);
  EXPECT_NEAR(above[1].S2(), 0.3236, 0.01);
  EXPECT_NEAR(above[2].S2(), 0.3236, 0.01);
  EXPECT_TRUE(above[0].stable);  // isotropic still metastable, and the global minimum
  EXPECT_TRUE(above[0].globalMinimum);
}

// Branch structure, free energies and stability of pure P2 against the closed form.
TEST_F(Equilibrium, PureP2BranchesAndFreeEnergy) {
  const double U = 4.6;  // between the transition and the isotropic spinodal
  const auto b = EquilibriumSolver::solve({0, 0, U});
  ASSERT_EQ(b.size(), 3u);
  EXPECT_EQ(b[0].kind, "isotropic");
  EXPECT_TRUE(b[0].stable);
  EXPECT_FALSE(b[0].globalMinimum);
  EXPECT_TRUE(b[1].globalMinimum);
  EXPECT_TRUE(b[1].stable);
  EXPECT_FALSE(b[2].stable);
  for (std::size_t i = 1; i < 3; ++i) {
    const double s = b[i].S2();
    EXPECT_NEAR(p2Average(U * s), s, 1e-13);
    EXPECT_NEAR(b[i].freeEnergy, 0.5 * U * s * s - p2LogZ(U * s), 1e-12);
    // m = 0 block is 1×1: 1 − U Var(P2); m = 2 block: 1 − (3U/8)⟨(1−x²)²⟩ (c_2^2 = 3(1−x²)/√24).
    const auto f = boltzmann({0, 0, U}, b[i].S, 0.0);
    const double z = qag(f);
    const double p2sq = qag([&](double x) { const double p = 1.5 * x * x - 0.5; return f(x) * p * p; }) / z;
    const double q = qag([&](double x) { return f(x) * (1 - x * x) * (1 - x * x); }) / z;
    const double uni = 1.0 - U * (p2sq - s * s);
    EXPECT_NEAR(b[i].uniaxialMargin, uni, 1e-10);
    EXPECT_NEAR(b[i].stabilityMargin, std::min(uni, 1.0 - 3.0 * U / 8.0 * q), 1e-10);
    EXPECT_NEAR(b[i].goldstone, 0.0, 1e-10);
  }
  EXPECT_LT(b[1].freeEnergy, 0.0);
  EXPECT_GT(b[2].freeEnergy, 0.0);
}

// Isotropic stable iff U_l < 2l + 1 (docs/model.md §4: decay rate ∝ 1 − U_l/(2l+1)).
TEST_F(Equilibrium, IsotropicLinearStability) {
  EXPECT_TRUE(EquilibriumSolver::solve({0, 0, 4.99})[0].stable);
  const auto above = EquilibriumSolver::solve({0, 0, 5.01});
  EXPECT_FALSE(above[0].stable);
  EXPECT_EQ(countKind(above, "prolate"), 1u);
  EXPECT_EQ(countKind(above, "oblate"), 1u);
  EXPECT_NEAR(above[0].stabilityMargin, 1.0 - 5.01 / 5.0, 1e-15);
  EXPECT_TRUE(EquilibriumSolver::solve({0, 0, 0, 0, 8.99})[0].stable);
  EXPECT_FALSE(EquilibriumSolver::solve({0, 0, 0, 0, 9.01})[0].stable);
  EXPECT_FALSE(EquilibriumSolver::solve({0, 0, 4.0, 0, 9.01})[0].stable);
  EXPECT_DOUBLE_EQ(EquilibriumSolver::isotropicMargin({0, 0, 4.0, 0, 4.5}), 0.2);
}

// The oblate branch is a minimum among uniaxial states but a biaxial saddle.
TEST_F(Equilibrium, OblateIsBiaxiallyUnstable) {
  const auto b = EquilibriumSolver::solve({0, 0, 6.0});
  ASSERT_EQ(countKind(b, "oblate"), 1u);
  const auto& ob = b.back();
  EXPECT_EQ(ob.kind, "oblate");
  EXPECT_LT(ob.S2(), 0.0);
  EXPECT_NEAR(p2Average(6.0 * ob.S2()), ob.S2(), 1e-13);  // closed form (erf branch)
  EXPECT_GT(ob.uniaxialMargin, 0.0);
  EXPECT_FALSE(ob.stable);
  EXPECT_TRUE(b[1].stable);
  EXPECT_TRUE(b[1].globalMinimum);
}

// Sharp distributions: S2 to 1e-13 against the closed form for U up to 1000.
TEST_F(Equilibrium, SharpPureP2) {
  for (const double U : {10.0, 40.0, 200.0, 1000.0}) {
    const auto b = EquilibriumSolver::solve({0, 0, U});
    const auto& g = globalBranch(b);
    ASSERT_EQ(g.kind, "prolate");
    const double s = p2StableS(U);
    EXPECT_NEAR(g.S2(), s, 1e-13) << U;
    EXPECT_NEAR(g.freeEnergy, 0.5 * U * s * s - p2LogZ(U * s), 1e-11 * std::max(1.0, U)) << U;
    // S4 = ⟨P4⟩ with P4 = (35x⁴ − 30x² + 3)/8 and ⟨x⁴⟩ = (e^a/Z − 3⟨x²⟩)/(2a).
    const double a = 1.5 * U * s;
    const double ez = std::sqrt(a) / gsl_sf_dawson(std::sqrt(a));
    const double x2 = (ez - 1.0) / (2.0 * a);
    const double x4 = (ez - 3.0 * x2) / (2.0 * a);
    EXPECT_NEAR(g.S4(), (35.0 * x4 - 30.0 * x2 + 3.0) / 8.0, 1e-12) << U;
  }
}

// docs/model.md §2.1 worked numbers (derived in §4.1, §4.3) through the configuration (α = 5, φ = 0.6).
TEST_F(Equilibrium, WorkedNumbersSpheroids) {
  granlc::solver::EquilibriumConfig cfg;
  const std::vector<double> U = cfg.stericStrengths();
  EXPECT_NEAR(U[2], 14.4094, 5e-5);
  EXPECT_NEAR(U[4], 0.889899, 5e-7);
  const auto b = EquilibriumSolver::solve(U);
  const auto& g = globalBranch(b);
  EXPECT_EQ(g.kind, "prolate");
  EXPECT_TRUE(g.stable);
  EXPECT_NEAR(g.S2(), 0.933671, 1e-6);
  EXPECT_NEAR(g.S4(), 0.796261, 1e-6);
  // 40-digit mpmath solution at the rounded U = (14.4094, 0.889899).
  const auto r = EquilibriumSolver::solve({0, 0, 14.4094, 0, 0.889899});
  const auto& gr = globalBranch(r);
  EXPECT_NEAR(gr.S2(), 0.9336711558987420281, 1e-13);
  EXPECT_NEAR(gr.S4(), 0.7962617544819798417, 1e-13);
}

TEST_F(Equilibrium, LowAspectRatioIsIsotropic) {
  granlc::solver::EquilibriumConfig cfg;
  cfg.alpha = 2.0;
  const std::vector<double> U = cfg.stericStrengths();
  EXPECT_NEAR(U[2], 2.66593, 5e-6);
  const auto b = EquilibriumSolver::solve(U);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].kind, "isotropic");
  EXPECT_TRUE(b[0].stable);
  EXPECT_TRUE(b[0].globalMinimum);
  EXPECT_EQ(b[0].freeEnergy, 0.0);
}

TEST_F(Equilibrium, RodsAreNematic) {
  granlc::solver::EquilibriumConfig cfg;
  cfg.shape = "rod";
  cfg.alpha = 5.0;
  cfg.phi = 0.55;
  EXPECT_EQ(cfg.resolvedKernel(), granlc::solver::KernelKind::RodOnsager);
  const std::vector<double> U = cfg.stericStrengths();
  const auto b = EquilibriumSolver::solve(U);
  const auto& g = globalBranch(b);
  EXPECT_EQ(g.kind, "prolate");
  EXPECT_TRUE(g.stable);
  EXPECT_LT(g.freeEnergy, 0.0);
  EXPECT_NEAR(averagePl(U, g.S, 2), g.S2(), 1e-12);
  EXPECT_NEAR(averagePl(U, g.S, 4), g.S4(), 1e-12);
}

// Every branch of general (P2 + P4, P4 only, many-l Gaussian kernel) problems is
// self-consistent by independent quadrature, and the free energy is (1/2)ΣU S² − ln Z.
TEST_F(Equilibrium, GeneralKernelsSelfConsistent) {
  granlc::solver::EquilibriumConfig go;
  go.kernel = "gaussian-overlap";
  go.alpha = 3.0;
  go.lmax = 16;
  const std::vector<std::vector<double>> cases = {
      {0, 0, 6.0, 0, -3.0}, {0, 0, 0, 0, 12.0}, {0, 0, 4.0, 0, 4.0}, go.stericStrengths()};
  for (const auto& U : cases) {
    const auto b = EquilibriumSolver::solve(U);
    EXPECT_GE(b.size(), 2u);
    std::size_t nGlobal = 0;
    for (const auto& br : b) {
      nGlobal += br.globalMinimum ? 1 : 0;
      if (br.kind == "isotropic") continue;
      double energy = 0.0;
      double shift = 0.0;
      for (std::size_t l = 2; l < U.size(); l += 2) {
        if (U[l] != 0.0) {
          EXPECT_NEAR(averagePl(U, br.S, static_cast<int>(l)), br.S[l], 1e-12) << l;
        }
        energy += 0.5 * U[l] * br.S[l] * br.S[l];
        shift += std::fabs(U[l] * br.S[l]);
      }
      const double logZ = shift + std::log(qag(boltzmann(U, br.S, shift)));
      EXPECT_NEAR(br.freeEnergy, energy - logZ, 1e-11);
      EXPECT_NEAR(br.goldstone, 0.0, 1e-9);
      EXPECT_LT(br.residual, 1e-14);
    }
    EXPECT_EQ(nGlobal, 1u);
    EXPECT_TRUE(globalBranch(b).stable);
  }
}

// Legendre coefficients of f_eq: 40-digit mpmath values of a_l/a_0 = (2l+1)⟨P_l⟩ for the
// field h2 = 13.45, h4 = 0.7, required to 1e-14 relative to a_0.
TEST_F(Equilibrium, LegendreCoefficientsHighPrecision) {
  const auto d = MaierSaupeDistribution::fromField({0, 0, 13.45, 0, 0.7});
  const auto a = d.legendreCoefficients(120);
  const double a0 = 1.0 / (4.0 * std::numbers::pi);
  EXPECT_NEAR(a[0], a0, 1e-17);
  const std::pair<int, double> ref[] = {
      {2, 4.667727377746599710476},      {4, 7.163160784065945258533},
      {10, 6.165105262880409315148},     {32, 0.002653026205913446743692},
      {40, 0.00003021877462475037962151}, {48, 1.877907282607882359397e-7},
      {56, 7.025999394084812615283e-10}, {80, 3.353812693820090346937e-18},
      {120, 1.488217500066967734144e-34}};
  for (const auto& [l, v] : ref) EXPECT_NEAR(a[static_cast<std::size_t>(l)] / a0, v, 1e-14) << l;
  for (int l = 1; l <= 120; l += 2) EXPECT_EQ(a[static_cast<std::size_t>(l)], 0.0);
}

// ... and against direct adaptive quadrature of (2l+1)/(4π) ∫ f P_l, for a sharp branch.
TEST_F(Equilibrium, LegendreCoefficientsDirectQuadrature) {
  const std::vector<double> U = {0, 0, 25.0, 0, 2.0};
  const auto branches = EquilibriumSolver::solve(U);
  const auto& g = globalBranch(branches);
  const auto a = g.distribution.legendreCoefficients(120);
  const double shift = 25.0 * g.S2() + 2.0 * g.S4();
  const auto f = boltzmann(U, g.S, shift);
  const double z = qag(f);
  for (int l = 0; l <= 120; l += 8) {
    const double direct = qag([&](double x) { return f(x) * gsl_sf_legendre_Pl(l, x); }) / z;
    EXPECT_NEAR(a[static_cast<std::size_t>(l)] / a[0], (2 * l + 1) * direct, 2e-12) << l;
  }
  // value() is the same function, normalised per solid angle.
  for (const double x : {0.0, 0.3, 0.9, 0.999, 1.0, -0.7})
    EXPECT_NEAR(g.distribution.value(x), f(std::fabs(x)) / (4 * std::numbers::pi * z), 1e-12 * g.distribution.value(1.0));
}

TEST_F(Equilibrium, DistributionNormalisationAndPolarProfiles) {
  const auto branches = EquilibriumSolver::solve({0, 0, 14.4094, 0, 0.889899});
  const auto& g = globalBranch(branches);
  const auto& d = g.distribution;
  // ∫ f dΩ = 4π ∫_0^1 f dx = 1.
  EXPECT_NEAR(4 * std::numbers::pi * qag([&](double x) { return d.value(x); }), 1.0, 1e-13);
  // ∫_0^{π/2} f̃ dθ = 1, f̃ = 4π f̄ sin θ.
  const double halfPi = std::numbers::pi / 2;
  EXPECT_NEAR(halfPi * qag([&](double t) { return d.fTilde({halfPi * t})[0]; }), 1.0, 1e-12);
  const std::vector<double> th = {0.0, 0.1, 0.5, 1.2, halfPi, std::numbers::pi - 0.1};
  const auto fb = d.fBar(th);
  const auto ft = d.fTilde(th);
  for (std::size_t i = 0; i < th.size(); ++i) {
    EXPECT_NEAR(fb[i], d.value(std::fabs(std::cos(th[i]))), 1e-15 * fb[0]);
    EXPECT_NEAR(ft[i], 4 * std::numbers::pi * fb[i] * std::fabs(std::sin(th[i])), 1e-14 * (1 + ft[i]));
  }
  EXPECT_NEAR(fb[5], fb[1], 1e-14 * fb[1]);  // head–tail folding
  // Bins: probabilities sum to 1 and are the exact integral of f̃ over each bin.
  const int bins = 90;
  const auto p = d.binProbabilities(bins);
  double sum = 0.0;
  for (const double v : p) sum += v;
  EXPECT_NEAR(sum, 1.0, 1e-13);
  const double dth = halfPi / bins;
  for (const int i : {0, 5, 20, 60, 89}) {
    const double exact = dth * qag([&](double t) { return d.fTilde({dth * (i + t)})[0]; });
    EXPECT_NEAR(p[static_cast<std::size_t>(i)], exact, 1e-13) << i;
  }
  const auto bt = d.binnedFTilde(bins);
  const auto bb = d.binnedFBar(bins);
  const auto c = MaierSaupeDistribution::binCentresDeg(bins);
  EXPECT_DOUBLE_EQ(c[0], 0.5);
  EXPECT_DOUBLE_EQ(c[89], 89.5);
  for (int i = 0; i < bins; ++i) {
    const double ta = i * dth;
    const double tb = (i + 1) * dth;
    EXPECT_NEAR(bt[static_cast<std::size_t>(i)], p[static_cast<std::size_t>(i)] / dth, 1e-13 * (1 + bt[static_cast<std::size_t>(i)]));
    EXPECT_NEAR(bb[static_cast<std::size_t>(i)], p[static_cast<std::size_t>(i)] / (4 * std::numbers::pi * (std::cos(ta) - std::cos(tb))),
                1e-11 * bb[static_cast<std::size_t>(i)]);
  }
  // Isotropic: f = 1/(4π), f̃ = sin θ.
  const MaierSaupeDistribution iso;
  EXPECT_NEAR(iso.value(0.3), 1.0 / (4 * std::numbers::pi), 1e-17);
  EXPECT_NEAR(iso.fTilde({0.4})[0], std::sin(0.4), 1e-15);
}

TEST_F(Equilibrium, BadStrengthsAreRejected) {
  EXPECT_THROW(EquilibriumSolver::solve({0, 0.1, 5.0}), granlc::InputError);
  EXPECT_THROW(EquilibriumSolver::solve({0, 0, std::nan("")}), granlc::InputError);
  EXPECT_THROW(EquilibriumSolver::transitionPoint({0, 0, -1.0}), granlc::NumericalError);
  // No coupling at all: only the isotropic state.
  const auto b = EquilibriumSolver::solve({});
  ASSERT_EQ(b.size(), 1u);
  EXPECT_TRUE(b[0].stable);
  EXPECT_EQ(b[0].S.size(), 5u);
}

TEST(EquilibriumConfig, DescribeAndValidate) {
  granlc::solver::EquilibriumConfig cfg;
  granlc::ParameterSet ps("equilibrium");
  cfg.describe(ps);
  for (const char* key : {"shape", "kernel", "alpha", "phi", "u", "lmax", "bins"}) EXPECT_NE(ps.find(key), nullptr) << key;
  EXPECT_NO_THROW(ps.checkAll());
  ps.set("alpha", "3");
  EXPECT_EQ(cfg.alpha, 3.0);
  EXPECT_THROW(ps.set("alpha", "0.5"), granlc::ParameterError);
  EXPECT_THROW(ps.set("phi", "1"), granlc::ParameterError);
  EXPECT_THROW(ps.set("kernel", "foo"), granlc::ParameterError);
  EXPECT_THROW(ps.set("lmax", "7"), granlc::ParameterError);
  ps.set("u", "4.6");
  ASSERT_TRUE(cfg.directStrengths());
  const auto U = cfg.stericStrengths();
  ASSERT_EQ(U.size(), 3u);
  EXPECT_EQ(U[2], 4.6);
  ps.set("u", "6,0.5");
  EXPECT_EQ(cfg.stericStrengths()[4], 0.5);

  granlc::solver::EquilibriumConfig bad;
  bad.shape = "rod";
  bad.kernel = "spheroid-bp";
  EXPECT_THROW(bad.validate(), granlc::ParameterError);
  bad.u = {5.0};  // direct strengths: the kernel is ignored
  EXPECT_NO_THROW(bad.validate());
  granlc::solver::EquilibriumConfig bad2;
  bad2.kernel = "rod-onsager";
  EXPECT_THROW(bad2.validate(), granlc::ParameterError);
  bad2.kernel = "auto";
  bad2.phi = 1.0;
  EXPECT_THROW(bad2.validate(), granlc::ParameterError);
}

#ifdef GRANLC_BINARY
// `granlc equilibrium` end to end: the docs/model.md §2.1 worked numbers (derived in §4.1, §4.3) in the JSON summary
// and in the HDF5 file, and a normalised polar distribution.
TEST(EquilibriumCommand, WorkedNumbersEndToEnd) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("granlc-test-equilibrium-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string out = (dir / "eq.h5").string();
  const std::string cmd = std::string(GRANLC_BINARY) + " equilibrium --json --quiet --bins 45 --out " + out;
  FILE* p = ::popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string text;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p) != nullptr) text += buf;
  ASSERT_EQ(::pclose(p), 0) << text;
  const auto j = nlohmann::json::parse(text);
  EXPECT_NEAR(j.at("U2").get<double>(), 14.4094, 5e-5);
  EXPECT_NEAR(j.at("U4").get<double>(), 0.889899, 5e-7);
  EXPECT_NEAR(j.at("F").get<double>(), 2.0625, 1e-14);
  const auto gi = j.at("global").get<std::size_t>();
  const auto& gb = j.at("branches").at(gi);
  EXPECT_EQ(gb.at("kind"), "prolate");
  EXPECT_TRUE(gb.at("stable").get<bool>());
  EXPECT_NEAR(gb.at("S2").get<double>(), 0.933671, 1e-6);
  EXPECT_NEAR(gb.at("S4").get<double>(), 0.796261, 1e-6);
  EXPECT_EQ(j.at("branches").at(0).at("kind"), "isotropic");

  granlc::io::H5Input h5(out);
  EXPECT_NEAR(h5.readDoubles("/equilibrium/U").at(2), 14.4094, 5e-5);
  const std::string g = "/branches/" + std::to_string(gi);
  EXPECT_NEAR(h5.attributeDouble(g, "S2"), 0.933671, 1e-6);
  EXPECT_EQ(h5.attributeString(g, "kind"), "prolate");
  EXPECT_EQ(h5.attributeInt(g, "stable"), 1);
  EXPECT_NEAR(h5.readDoubles(g + "/S").at(4), 0.796261, 1e-6);
  const auto theta = h5.readDoubles("/distribution/theta_deg");
  const auto ft = h5.readDoubles("/distribution/f_tilde");
  ASSERT_EQ(theta.size(), 45u);
  ASSERT_EQ(ft.size(), 45u);
  EXPECT_DOUBLE_EQ(theta.front(), 1.0);
  double sum = 0.0;
  for (const double v : ft) sum += v * (std::numbers::pi / 2 / 45);
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_EQ(h5.readDoubles("/distribution/f_bar").size(), 45u);
  std::filesystem::remove_all(dir);
}
#endif
