// Verification of the drift term of the Smoluchowski operator against the exact Jeffery
// transport (docs/model.md §2.3, §4):
//   * without diffusion, the distribution is carried by the linear flow ṗ = M p projected on
//     the sphere (u = p/|p|), so that with B = expm(γ M) (det B = 1)
//         f(u, γ) = f0(B⁻¹u/|B⁻¹u|) |B⁻¹u|^(−3);
//     the formula is checked here against JefferyReference::evolve and by its normalisation,
//     then the spectral solution is compared with it on random points: the error falls
//     geometrically with L (spectral accuracy);
//   * with diffusion the dilute Jeffery problem has a steady state: it converges with L,
//     the director settles at Pe = 100, and at weak flow it matches the first-order
//     perturbation result ⟨u_x u_y⟩ = β/(30 D_r).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "solver/steady/CvodeIntegrator.hpp"
#include "solver/model/DrivingFlux.hpp"
#include "solver/model/ExcludedVolumeKernel.hpp"
#include "solver/model/InitialState.hpp"
#include "solver/reference/JefferyReference.hpp"
#include "stats/NematicTensor.hpp"
#include "solver/model/SmoluchowskiProblem.hpp"
#include "solver/basis/SphericalGrid.hpp"
#include "solver/steady/SteadyStateSolver.hpp"

using namespace granlc::solver;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kAlpha = 5.0;

// expm by scaling and squaring of a 30-term Taylor series (independent of the closed form
// used by JefferyReference).
Eigen::Matrix3d expm(const Eigen::Matrix3d& A) {
  const int s = 8;
  const Eigen::Matrix3d X = A / std::pow(2.0, s);
  Eigen::Matrix3d term = Eigen::Matrix3d::Identity(), sum = Eigen::Matrix3d::Identity();
  for (int k = 1; k <= 30; ++k) {
    term = term * X / k;
    sum += term;
  }
  for (int i = 0; i < s; ++i) sum = sum * sum;
  return sum;
}

// The smooth initial density f0 ∝ exp(κ (u·a)²), a in the flow–gradient plane at 20°.
struct Initial {
  double kappa = 2.0;
  Eigen::Vector3d a{std::cos(20.0 * kPi / 180.0), std::sin(20.0 * kPi / 180.0), 0.0};
  double norm = 1.0;  // 1/∫ exp(κ (u·a)²) dΩ = 1/(4π ∫_0^1 e^{κ t²} dt)
  Initial() {
    // ∫_0^1 e^{κ t²} dt by a composite Simpson rule (smooth integrand, error ~1e-15).
    const int n = 40000;
    double s = 0.0;
    for (int i = 0; i <= n; ++i) {
      const double t = static_cast<double>(i) / n;
      const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
      s += w * std::exp(kappa * t * t);
    }
    norm = 1.0 / (4.0 * kPi * s / (3.0 * n));
  }
  double operator()(const Eigen::Vector3d& u) const {
    const double x = u.dot(a);
    return norm * std::exp(kappa * x * x);
  }
};

// Exactly transported density at strain γ.
struct Transported {
  Initial f0;
  Eigen::Matrix3d Binv;
  explicit Transported(double gamma) : Binv(expm(gamma * DrivingFlux::jeffery(kAlpha).M()).inverse()) {}
  double operator()(const Eigen::Vector3d& u) const {
    const Eigen::Vector3d v = Binv * u;
    const double r = v.norm();
    return f0(v / r) / (r * r * r);
  }
};

double evalSpectral(const SphericalHarmonicBasis& b, const std::vector<double>& c, const Eigen::Vector3d& u,
                    std::vector<double>& work) {
  b.evaluate({u.x(), u.y(), u.z()}, work.data());
  double v = 0.0;
  for (std::size_t k = 0; k < c.size(); ++k) v += c[k] * work[k];
  return v;
}

std::vector<Eigen::Vector3d> randomPoints(int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d v(g(rng), g(rng), g(rng));
    pts.push_back(v.normalized());
  }
  return pts;
}

}  // namespace

// The transport formula itself: B u0/|B u0| is the exact Jeffery orbit map, B has unit
// determinant, and the transported density stays normalised.
TEST(SolverJeffery, TransportFormulaIsExact) {
  const double gamma = 1.0;
  const Eigen::Matrix3d B = expm(gamma * DrivingFlux::jeffery(kAlpha).M());
  EXPECT_NEAR(B.determinant(), 1.0, 1e-13);
  const JefferyReference ref(kAlpha);
  EXPECT_LE((ref.velocityGradient() - DrivingFlux::jeffery(kAlpha).M()).norm(), 1e-15);
  double worst = 0.0;
  for (const auto& u0 : randomPoints(200, 7)) {
    const Eigen::Vector3d u = (B * u0).normalized();
    worst = std::max(worst, (u - ref.evolve(u0, gamma)).norm());
  }
  EXPECT_LE(worst, 1e-12);
  // ∫ f(u, γ) dΩ = 1 on a fine Gauss–Legendre × uniform grid.
  for (double g : {0.0, 1.0, 3.0}) {
    const Transported f(g);
    const SphericalGrid grid(240, 480);
    std::vector<double> v(grid.size());
    for (int i = 0; i < grid.nTheta(); ++i)
      for (int j = 0; j < grid.nPhi(); ++j) {
        const auto p = grid.point(i, j);
        v[static_cast<std::size_t>(i) * grid.nPhi() + j] = f(Eigen::Vector3d(p[0], p[1], p[2]));
      }
    EXPECT_NEAR(grid.integrate(v.data()), 1.0, 1e-12) << "strain " << g;
  }
}

// Drift without diffusion over one strain unit against the exact transport: the maximum
// error on random points falls geometrically with L (by > 5× per 8 degrees; the factor
// |B⁻¹u|⁻³ limits the spectrum of the exact f to geometric decay, ~17× per 8 degrees here),
// to ≤ 1e-9 at L = 64, and stays within a small factor of the best approximation.
TEST(SolverJeffery, PureDriftMatchesExactTransportSpectrally) {
  const double gamma = 1.0;
  const Transported exact(gamma);
  const auto pts = randomPoints(1500, 11);
  double fmax = 0.0;
  for (const auto& u : pts) fmax = std::max(fmax, exact(u));
  std::vector<double> errors;
  const std::vector<int> Ls = {16, 24, 32, 40, 48, 56, 64};
  for (int L : Ls) {
    const auto t0 = std::chrono::steady_clock::now();
    SmoluchowskiModel m;
    m.drive = DrivingFlux::jeffery(kAlpha);
    m.diffusivity = RotationalDiffusivity::constant(0.0);
    SmoluchowskiProblem p(m, L, Symmetry::Reflection);
    const Initial f0;
    const auto y0 = projectFunction(p.transform(), [&](const std::array<double, 3>& u) {
      return f0(Eigen::Vector3d(u[0], u[1], u[2]));
    });
    CvodeOptions o;
    o.rtol = 1e-13;
    o.atol = 1e-16;
    o.linear_solver = CvodeOptions::LinearSolver::Gmres;
    CvodeIntegrator cv(p, 0.0, y0, o);
    std::vector<double> y;
    cv.advance(gamma, y);
    // The best this truncation can do: the projection of the exact f(u, γ) on degree ≤ L.
    const auto best = projectFunction(p.transform(), [&](const std::array<double, 3>& u) {
      return exact(Eigen::Vector3d(u[0], u[1], u[2]));
    });
    std::vector<double> work(p.size());
    double err = 0.0, errBest = 0.0;
    for (const auto& u : pts) {
      const double fe = exact(u);
      err = std::max(err, std::abs(evalSpectral(p.basis(), y, u, work) - fe));
      errBest = std::max(errBest, std::abs(evalSpectral(p.basis(), best, u, work) - fe));
    }
    errors.push_back(err / fmax);
    std::printf("[ jeffery ] pure drift, L = %2d: max error / max f = %.3e (projection of the exact f: %.3e; %ld steps, %.2f s)\n",
                L, err / fmax, errBest / fmax, cv.stats().steps,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    // Spectral accuracy of the Galerkin drift: within a small factor of the best approximation.
    EXPECT_LE(err, 10.0 * errBest + 1e-12 * fmax) << "L = " << L;
  }
  for (std::size_t i = 1; i < errors.size(); ++i) EXPECT_LT(errors[i], 0.2 * errors[i - 1]) << "L = " << Ls[i];
  EXPECT_LE(errors.back(), 1e-9);
}

// The steady state of the linear dilute problem (kernel none, constant D_r) solved
// directly: A f = 0 with the f_00 row replaced by the normalisation, A assembled column by
// column from rhs (rhs is linear in f here). Independent of CVODE and of KINSOL.
static std::vector<double> directSteadyState(SmoluchowskiProblem& p) {
  const std::size_t n = p.size();
  Eigen::MatrixXd A(n, n);
  std::vector<double> e(n, 0.0), col(n);
  for (std::size_t k = 0; k < n; ++k) {
    e[k] = 1.0;
    p.rhs(0.0, e.data(), col.data());
    e[k] = 0.0;
    for (std::size_t i = 0; i < n; ++i) A(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = col[i];
  }
  A.row(0).setZero();
  A(0, 0) = 1.0;
  Eigen::VectorXd b = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  b(0) = 0.5 / std::sqrt(kPi);
  const Eigen::VectorXd x = A.fullPivLu().solve(b);
  return std::vector<double>(x.data(), x.data() + n);
}

static SmoluchowskiModel diluteJeffery(double dr) {
  SmoluchowskiModel m;
  m.drive = DrivingFlux::jeffery(kAlpha);
  m.diffusivity = RotationalDiffusivity::constant(dr);
  return m;
}

// Dilute steady state with Jeffery drift and diffusion (kernel none), Pe = 1/D_r = 10 and
// 100: the steady S2 converges with L (successive differences fall, the last is < 1e-8;
// the coefficient vectors converge too), and it is flow-aligned (0 < η < 45°).
TEST(SolverJeffery, DiluteSteadyStateConvergesWithL) {
  struct Case {
    double dr;
    std::vector<int> Ls;
  };
  for (const Case& c : {Case{0.1, {8, 12, 16, 20, 24}}, Case{0.01, {16, 20, 24, 28, 32, 36}}}) {
    std::vector<double> S2, dS2, dc;
    std::vector<double> prev;
    std::unique_ptr<SphericalHarmonicBasis> prevBasis;
    double eta = 0.0;
    for (int L : c.Ls) {
      SmoluchowskiProblem p(diluteJeffery(c.dr), L, Symmetry::Reflection);
      const auto y = directSteadyState(p);
      const granlc::stats::NematicOrder q = granlc::stats::nematicOrder(p.secondMoment(y.data()));
      S2.push_back(q.S2);
      eta = q.eta_deg;
      if (prevBasis) {
        const auto up = SphericalHarmonicBasis::convert(*prevBasis, prev.data(), p.basis());
        double d = 0.0;
        for (std::size_t k = 0; k < up.size(); ++k) d = std::max(d, std::abs(up[k] - y[k]));
        dc.push_back(d / y[0]);
        dS2.push_back(std::abs(S2[S2.size() - 1] - S2[S2.size() - 2]));
      }
      std::printf("[ jeffery ] dilute Pe = %g, L = %2d: S2 = %.12f eta = %.8f deg, |dS2| = %.2e, max |dc|/f00 = %.2e\n",
                  1.0 / c.dr, L, q.S2, q.eta_deg, dS2.empty() ? 0.0 : dS2.back(), dc.empty() ? 0.0 : dc.back());
      prev = y;
      prevBasis = std::make_unique<SphericalHarmonicBasis>(p.basis());
    }
    for (std::size_t i = 1; i < dS2.size(); ++i) {
      EXPECT_LT(dS2[i], dS2[i - 1]) << "Pe = " << 1.0 / c.dr << ", L = " << c.Ls[i + 1];
      EXPECT_LT(dc[i], dc[i - 1]) << "Pe = " << 1.0 / c.dr << ", L = " << c.Ls[i + 1];
    }
    EXPECT_LT(dS2.back(), 1e-8) << "Pe = " << 1.0 / c.dr;
    EXPECT_GT(S2.back(), 0.1);
    EXPECT_GT(eta, 0.0);
    EXPECT_LT(eta, 45.0);
  }
}

// CVODE reaches the same steady state: the director settles (status steady, not tumbling
// or wagging) on the directly solved state.
TEST(SolverJeffery, DiluteCvodeSteadyStateMatchesDirectSolve) {
  struct Case {
    double dr;
    int L;
  };
  for (Case c : {Case{0.1, 20}, Case{0.01, 24}}) {
    const auto t0 = std::chrono::steady_clock::now();
    SmoluchowskiProblem p(diluteJeffery(c.dr), c.L, Symmetry::Reflection);
    const auto direct = directSteadyState(p);
    SteadyOptions o;
    o.steady_tol = 1e-8;
    o.rtol = 1e-10;
    o.atol = 1e-14;
    o.linear_solver = CvodeOptions::LinearSolver::Dense;
    const auto r = SteadyStateSolver(o).run(p, isotropicState(p.basis()));
    ASSERT_EQ(r.status, granlc::solver::SteadyStatus::Steady) << "Pe = " << 1.0 / c.dr;
    double d = 0.0;
    for (std::size_t k = 0; k < direct.size(); ++k) d = std::max(d, std::abs(direct[k] - r.coeffs[k]));
    const double S2c = granlc::stats::nematicOrder(p.secondMoment(r.coeffs.data())).S2;
    const double S2d = granlc::stats::nematicOrder(p.secondMoment(direct.data())).S2;
    std::printf("[ jeffery ] dilute Pe = %g, L = %d: CVODE steady at strain %.4g, S2 %.12f vs direct %.12f, max |dc|/f00 %.2e (%.2f s)\n",
                1.0 / c.dr, c.L, r.strain, S2c, S2d, d / direct[0],
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    EXPECT_NEAR(S2c, S2d, 1e-8);
    EXPECT_LE(d / direct[0], 1e-7);
    // The director settled at the steady angle: its distance from the final η shrinks from
    // one tenth of the history to the next (no sustained wagging), and it ends at the
    // direct solution's angle.
    const double etaDirect = granlc::stats::nematicOrder(p.secondMoment(direct.data())).eta_deg;
    EXPECT_NEAR(r.history_eta.back(), etaDirect, 1e-6);
    const auto& h = r.history_eta;
    ASSERT_GT(h.size(), 20u);
    auto spread = [&](std::size_t from, std::size_t to) {
      double s = 0.0;
      for (std::size_t i = from; i < to; ++i) s = std::max(s, std::abs(h[i] - etaDirect));
      return s;
    };
    const std::size_t n = h.size(), tenth = n / 10;
    EXPECT_LT(spread(n - tenth, n), spread(n - 2 * tenth, n - tenth));
    EXPECT_LT(spread(n - tenth, n), 1e-3);
  }
}

// Weak flow (D_r = 100): to first order in 1/D_r, D ∇²f1 = f0 ∇·J = −3β f0 u·Ẽu, so
// f1 = β u_x u_y/(8π D) and ⟨u_x u_y⟩ = β/(30 D) (1 + O(1/D²)). At second order the
// vorticity rotates that quadrupole (ȧ = b for the coefficients a, b of x² − y² and 2xy;
// the strain part cannot produce x² − y² by the x ↔ y symmetry of Ẽ), so 6D a = b and
// ⟨u_x²⟩ − ⟨u_y²⟩ = ⟨u_x u_y⟩/(3D) (1 + O(1/D²)): the director sits just below 45°.
TEST(SolverJeffery, WeakFlowFirstOrderPerturbation) {
  const double dr = 100.0, beta = brethertonBeta(kAlpha);
  SmoluchowskiModel m;
  m.drive = DrivingFlux::jeffery(kAlpha);
  m.diffusivity = RotationalDiffusivity::constant(dr);
  SmoluchowskiProblem p(m, 8, Symmetry::Reflection);
  SteadyOptions o;
  o.steady_tol = 1e-12;
  o.rtol = 1e-12;
  o.atol = 1e-16;
  const auto r = SteadyStateSolver(o).run(p, isotropicState(p.basis()));
  ASSERT_EQ(r.status, granlc::solver::SteadyStatus::Steady);
  const Eigen::Matrix3d uu = p.secondMoment(r.coeffs.data());
  const double first = beta / (30.0 * dr);
  EXPECT_NEAR(uu(0, 1) / first, 1.0, 1e-3);
  EXPECT_NEAR((uu(0, 0) - uu(1, 1)) / (uu(0, 1) / (3.0 * dr)), 1.0, 1e-3);
  std::printf("[ jeffery ] weak flow D = %g: <uxuy>/(beta/30D) - 1 = %.2e, (<ux2>-<uy2>)/(<uxuy>/3D) - 1 = %.2e\n", dr,
              uu(0, 1) / first - 1.0, (uu(0, 0) - uu(1, 1)) / (uu(0, 1) / (3.0 * dr)) - 1.0);
}
