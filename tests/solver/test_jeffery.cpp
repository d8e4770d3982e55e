// Tests of the noise-free Jeffery reference against independent computations:
// a brute-force GSL RK8 integration of Jeffery's equation (implemented here, not the
// library's), closed-form results of docs/model.md §4, and the isotropic limit α = 1.
#include <gtest/gtest.h>

#include <array>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include "core/Error.hpp"
#include "core/ParameterSet.hpp"
#include "io/H5Input.hpp"
#include "solver/reference/JefferyConfig.hpp"
#include "solver/reference/JefferyReference.hpp"
#include "stats/NematicTensor.hpp"

namespace {

using granlc::solver::JefferyConfig;
using granlc::solver::JefferyReference;
constexpr double kPi = std::numbers::pi;

// State: u (3), then time integrals of u_x², u_y², u_z², u_x u_y, u_x⁴, u_y⁴, u_z⁴,
// (u × u̇)_z and the unwrapped azimuth ϑ (its rate (u × u̇)_z/(1 − u_z²)).
constexpr std::size_t kDim = 13;

struct JefferyOde {
  double beta;
  static int rhs(double /*t*/, const double y[], double f[], void* p) {
    const double beta = static_cast<JefferyOde*>(p)->beta;
    const double ux = y[0], uy = y[1], uz = y[2];
    // Simple shear v = y x̂: M = Ω + βE written out by hand.
    const double mx = 0.5 * (1.0 + beta) * uy;
    const double my = -0.5 * (1.0 - beta) * ux;
    const double umu = ux * mx + uy * my;
    f[0] = mx - umu * ux;
    f[1] = my - umu * uy;
    f[2] = -umu * uz;
    const double n = std::sqrt(ux * ux + uy * uy + uz * uz);
    const double x = ux / n, yy = uy / n, z = uz / n;
    f[3] = x * x;
    f[4] = yy * yy;
    f[5] = z * z;
    f[6] = x * yy;
    f[7] = x * x * x * x;
    f[8] = yy * yy * yy * yy;
    f[9] = z * z * z * z;
    const double wz = (ux * f[1] - uy * f[0]) / (n * n);
    f[10] = wz;
    f[11] = wz / (1.0 - z * z);
    f[12] = 0.0;
    return GSL_SUCCESS;
  }
};

// Integrates from u0 over [0, t1]; returns the final state.
std::array<double, kDim> integrate(double alpha, const Eigen::Vector3d& u0, double t1) {
  gsl_set_error_handler_off();
  JefferyOde ode{(alpha * alpha - 1.0) / (alpha * alpha + 1.0)};
  gsl_odeiv2_system sys{&JefferyOde::rhs, nullptr, kDim, &ode};
  gsl_odeiv2_driver* d =
      gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-3, 1e-12, 1e-12);
  std::array<double, kDim> y{};
  const Eigen::Vector3d u = u0.normalized();
  y[0] = u.x();
  y[1] = u.y();
  y[2] = u.z();
  double t = 0.0;
  const int status = gsl_odeiv2_driver_apply(d, &t, t1, y.data());
  gsl_odeiv2_driver_free(d);
  EXPECT_EQ(status, GSL_SUCCESS);
  return y;
}

Eigen::Vector3d uOf(const std::array<double, kDim>& y) {
  return Eigen::Vector3d(y[0], y[1], y[2]).normalized();
}

std::vector<Eigen::Vector3d> isotropicSample(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Eigen::Vector3d> out;
  out.reserve(n);
  while (out.size() < n) {
    const Eigen::Vector3d v(g(rng), g(rng), g(rng));
    if (v.norm() > 1e-8) out.push_back(v.normalized());
  }
  return out;
}

// Head–tail equivalent distance: min(|a − b|, |a + b|).
double axisDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::min((a - b).norm(), (a + b).norm());
}

TEST(Jeffery, PeriodFromNumericalIntegration) {
  for (const double alpha : {1.5, 5.0, 12.0}) {
    const JefferyReference ref(alpha);
    const double T = 2.0 * kPi * (alpha + 1.0 / alpha);
    EXPECT_NEAR(ref.period(), T, 1e-12 * T);
    for (const auto& u0 : isotropicSample(5, 11)) {
      EXPECT_LT((uOf(integrate(alpha, u0, T)) - u0).norm(), 1e-8) << "alpha " << alpha;
      // Head–tail: half a period returns the axis (reversed in x, y).
      const Eigen::Vector3d half = uOf(integrate(alpha, u0, 0.5 * T));
      EXPECT_LT((half - Eigen::Vector3d(-u0.x(), -u0.y(), u0.z())).norm(), 1e-8);
      // Not periodic earlier (generic orbit, away from log-rolling).
      if (std::abs(u0.z()) < 0.95) {
        EXPECT_GT(axisDistance(uOf(integrate(alpha, u0, 0.3 * T)), u0), 1e-3);
      }
    }
  }
}

TEST(Jeffery, ExactOrbitMapMatchesIntegration) {
  const double alpha = 5.0;
  const JefferyReference ref(alpha);
  const auto u0s = isotropicSample(8, 5);
  for (std::size_t i = 0; i < u0s.size(); ++i) {
    const double t = 3.1 + 7.7 * static_cast<double>(i);
    EXPECT_LT((ref.evolve(u0s[i], t) - uOf(integrate(alpha, u0s[i], t))).norm(), 1e-8);
  }
}

TEST(Jeffery, OrbitConstantConservedAndMatchesJefferyForm) {
  const double alpha = 4.0;
  const JefferyReference ref(alpha);
  for (const auto& u0 : isotropicSample(6, 17)) {
    const double c0 = ref.orbitConstant(u0);
    for (const double t : {2.0, 9.5, 21.0}) {
      const Eigen::Vector3d u = uOf(integrate(alpha, u0, t));
      EXPECT_NEAR(ref.orbitConstant(u), c0, 1e-7 * (1.0 + c0));
      // Jeffery's form: tan θ_z = C α / √(α² sin²ϑ + cos²ϑ).
      const double theta_z = std::acos(std::abs(u.z()));
      const double vt = std::atan2(u.y(), u.x());
      const double rhs = c0 * alpha /
                         std::sqrt(alpha * alpha * std::sin(vt) * std::sin(vt) +
                                   std::cos(vt) * std::cos(vt));
      EXPECT_NEAR(std::tan(theta_z), rhs, 1e-7 * (1.0 + rhs));
    }
  }
}

TEST(Jeffery, InPlaneRateMatchesDesignFormula) {
  for (const double alpha : {1.0, 3.0, 7.0}) {
    const JefferyReference ref(alpha);
    const double beta = (alpha * alpha - 1.0) / (alpha * alpha + 1.0);
    for (int k = 0; k < 12; ++k) {
      const double v0 = -kPi / 2.0 + kPi * (static_cast<double>(k) + 0.3) / 12.0;
      const Eigen::Vector3d u0(std::cos(v0), std::sin(v0), 0.0);
      const double h = 1e-5;
      const Eigen::Vector3d up = ref.evolve(u0, h);
      const Eigen::Vector3d um = ref.evolve(u0, -h);
      double dv = std::atan2(up.y(), up.x()) - std::atan2(um.y(), um.x());
      if (dv > kPi) dv -= 2.0 * kPi;
      if (dv < -kPi) dv += 2.0 * kPi;
      const double expected = -0.5 * (1.0 - beta * std::cos(2.0 * v0));
      EXPECT_NEAR(dv / (2.0 * h), expected, 1e-8);
      EXPECT_NEAR(JefferyReference::inPlaneRate(alpha, v0), expected, 1e-14);
    }
    // Orbit-averaged in-plane rate: ω̃ = −2 Δϑ/T = 2α/(α²+1), from the integration.
    const auto y = integrate(alpha, Eigen::Vector3d(1.0, 0.0, 0.0), ref.period());
    EXPECT_NEAR(y[11], -2.0 * kPi, 1e-7);
    EXPECT_NEAR(-2.0 * y[10] / ref.period(), 2.0 * alpha / (alpha * alpha + 1.0), 1e-8);
    EXPECT_NEAR(ref.inPlane().omega_tilde, 2.0 * alpha / (alpha * alpha + 1.0), 1e-14);
    // In-plane moments from the integration.
    const auto ip = ref.inPlane();
    const double T = ref.period();
    EXPECT_NEAR(ip.second_moment(0, 0), y[3] / T, 1e-8);
    EXPECT_NEAR(ip.second_moment(1, 1), y[4] / T, 1e-8);
    EXPECT_NEAR(ip.order_2d, (y[3] - y[4]) / T, 1e-8);
    const double s4 = (35.0 * y[7] / T - 30.0 * y[3] / T + 3.0) / 8.0;
    EXPECT_NEAR(ip.S4, s4, 1e-8);
  }
}

TEST(Jeffery, OrbitAverageMatchesTimeAverage) {
  for (const double alpha : {2.0, 5.0}) {
    const JefferyReference ref(alpha);
    const double T = ref.period();
    for (const auto& u0 : isotropicSample(12, 23)) {
      const auto y = integrate(alpha, u0, 3.0 * T);
      const auto m = ref.orbitAverage(u0);
      const double W = 3.0 * T;
      EXPECT_NEAR(m.second.x(), y[3] / W, 1e-8);
      EXPECT_NEAR(m.second.y(), y[4] / W, 1e-8);
      EXPECT_NEAR(m.second.z(), y[5] / W, 1e-8);
      EXPECT_NEAR(0.0, y[6] / W, 1e-8);  // off-diagonal orbit average vanishes
      EXPECT_NEAR(m.fourth.x(), y[7] / W, 1e-8);
      EXPECT_NEAR(m.fourth.y(), y[8] / W, 1e-8);
      EXPECT_NEAR(m.fourth.z(), y[9] / W, 1e-8);
      EXPECT_NEAR(m.omega_z, y[10] / W, 1e-8);
      // Spin about the axis adds −½ u_z² to ω_z.
      EXPECT_NEAR(m.omega_z_body, y[10] / W - 0.5 * y[5] / W, 1e-8);
    }
  }
}

// The quadrature orbit average against a brute-force time-averaged random ensemble.
TEST(Jeffery, SteadyMatchesBruteForceEnsemble) {
  const double alpha = 5.0;
  const JefferyReference ref(alpha);
  const auto st = ref.steady();
  const std::size_t n = 1500;
  const double W = 4.0 * ref.period();
  std::array<std::vector<double>, 5> x;  // xx, yy, zz, omega, xy
  for (const auto& u0 : isotropicSample(n, 2024)) {
    const auto y = integrate(alpha, u0, W);
    x[0].push_back(y[3] / W);
    x[1].push_back(y[4] / W);
    x[2].push_back(y[5] / W);
    x[3].push_back(-2.0 * y[10] / W);
    x[4].push_back(y[6] / W);
  }
  auto meanSigma = [n](const std::vector<double>& v) {
    double s = 0.0, s2 = 0.0;
    for (const double e : v) {
      s += e;
      s2 += e * e;
    }
    const double mean = s / static_cast<double>(n);
    const double var = s2 / static_cast<double>(n) - mean * mean;
    return std::pair<double, double>{mean, std::sqrt(var / static_cast<double>(n))};
  };
  const double expected[5] = {st.second_moment(0, 0), st.second_moment(1, 1),
                              st.second_moment(2, 2), st.omega_tilde, st.second_moment(0, 1)};
  for (int k = 0; k < 5; ++k) {
    const auto [mean, sigma] = meanSigma(x[k]);
    EXPECT_NEAR(mean, expected[k], 4.0 * sigma + 1e-12) << "component " << k;
  }
  EXPECT_NEAR(st.order.eta_deg, 0.0, 1e-12);
  EXPECT_NEAR(st.order.S2, 1.5 * (st.second_moment(0, 0) - 1.0 / 3.0), 1e-12);
  EXPECT_NEAR(st.order.r, std::abs(st.second_moment(1, 1) - st.second_moment(2, 2)), 1e-12);
  // Gross sanity: Jeffery alignment at α = 5 is weak but positive; ω̃ below the in-plane value.
  EXPECT_GT(st.order.S2, 0.1);
  EXPECT_LT(st.order.S2, 0.6);
  EXPECT_LT(st.omega_tilde, ref.inPlane().omega_tilde);
}

// The long-strain average equals the average of the exact transient over one period —
// an independent path (SVD + Carlson R_D of the angular central Gaussian).
TEST(Jeffery, SteadyEqualsPeriodAverageOfTransient) {
  for (const double alpha : {2.0, 5.0, 10.0}) {
    const JefferyReference ref(alpha);
    const auto st = ref.steady();
    const int m = 600;
    Eigen::Matrix3d avg = Eigen::Matrix3d::Zero();
    double omega = 0.0;
    for (int k = 0; k < m; ++k) {
      const auto tr = ref.transient(ref.period() * (static_cast<double>(k) + 0.5) / m);
      avg += tr.second_moment / m;
      omega += tr.omega_tilde / m;
    }
    EXPECT_LT((avg - st.second_moment).cwiseAbs().maxCoeff(), 1e-9) << "alpha " << alpha;
    EXPECT_NEAR(omega, st.omega_tilde, 1e-9);
  }
}

TEST(Jeffery, TransientMatchesBruteForceEnsemble) {
  const double alpha = 5.0;
  const JefferyReference ref(alpha);
  const std::size_t n = 1500;
  const auto u0s = isotropicSample(n, 99);
  for (const double gamma : {2.5, 8.0, 13.0}) {
    const auto tr = ref.transient(gamma);
    std::vector<Eigen::Vector3d> us;
    for (const auto& u0 : u0s) us.push_back(uOf(integrate(alpha, u0, gamma)));
    for (int i = 0; i < 3; ++i) {
      for (int j = i; j < 3; ++j) {
        double s = 0.0, s2 = 0.0;
        for (const auto& u : us) {
          s += u(i) * u(j);
          s2 += u(i) * u(j) * u(i) * u(j);
        }
        const double mean = s / static_cast<double>(n);
        const double sigma = std::sqrt((s2 / static_cast<double>(n) - mean * mean) / static_cast<double>(n));
        EXPECT_NEAR(mean, tr.second_moment(i, j), 4.0 * sigma) << gamma << " " << i << j;
      }
    }
    const double s4 = granlc::stats::orderParameterS4(us, tr.order.director);
    EXPECT_NEAR(s4, tr.S4, 0.03) << gamma;
  }
  // Half a period maps the isotropic state onto itself.
  const auto half = ref.transient(0.5 * ref.period());
  EXPECT_LT(half.order.S2, 1e-10);
  EXPECT_NEAR(ref.transient(0.0).S4, 0.0, 1e-10);
}

TEST(Jeffery, SphereLimitIsIsotropic) {
  const JefferyReference ref(1.0);
  const auto st = ref.steady();
  EXPECT_NEAR(st.order.S2, 0.0, 1e-12);
  EXPECT_NEAR(st.order.r, 0.0, 1e-12);
  EXPECT_NEAR(st.S4, 0.0, 1e-12);
  // Rigid rotation with the vorticity: the full angular velocity gives ω̃ = 1, the
  // in-plane particle ω̃ = 1; the axis rotation rate (u × u̇)_z of an isotropic ensemble
  // is −½ ⟨1 − u_z²⟩ = −1/3, i.e. ω̃ = 2/3.
  EXPECT_NEAR(st.omega_tilde_body, 1.0, 1e-12);
  EXPECT_NEAR(ref.inPlane().omega_tilde, 1.0, 1e-14);
  EXPECT_NEAR(st.omega_tilde, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(ref.transient(3.3).order.S2, 0.0, 1e-10);
}

TEST(Jeffery, QuadratureConverged) {
  for (const double alpha : {5.0, 20.0}) {
    const auto a = JefferyReference(alpha).steady();
    const auto b = JefferyReference(alpha, 2 * JefferyReference(alpha).quadNodes()).steady();
    EXPECT_NEAR(a.order.S2, b.order.S2, 1e-11);
    EXPECT_NEAR(a.order.r, b.order.r, 1e-11);
    EXPECT_NEAR(a.S4, b.S4, 1e-11);
    EXPECT_NEAR(a.omega_tilde, b.omega_tilde, 1e-11);
  }
}

TEST(Jeffery, ConfigValidation) {
  JefferyConfig cfg;
  EXPECT_NO_THROW(cfg.validate());
  EXPECT_EQ(cfg.resolvedQuadNodes(), 80);
  cfg.alpha = 0.5;
  EXPECT_THROW(cfg.validate(), granlc::ParameterError);
  cfg.alpha = 5.0;
  cfg.quad_nodes = -1;
  EXPECT_THROW(cfg.validate(), granlc::ParameterError);
  cfg.quad_nodes = 0;
  cfg.strains = {1.0, -2.0};
  EXPECT_THROW(cfg.validate(), granlc::ParameterError);
  EXPECT_THROW(JefferyReference(0.9), granlc::ParameterError);
  // The same limits through the ParameterSet (flags / TOML keys).
  JefferyConfig bound;
  granlc::ParameterSet ps("jeffery");
  bound.describe(ps);
  ASSERT_NE(ps.find("alpha"), nullptr);
  ASSERT_NE(ps.find("quad-nodes"), nullptr);
  ASSERT_NE(ps.find("strains"), nullptr);
  ps.set("alpha", "7");
  ps.set("strains", "[0, 2.5, 10]");
  EXPECT_DOUBLE_EQ(bound.alpha, 7.0);
  EXPECT_EQ(bound.strains.size(), 3u);
  EXPECT_THROW(ps.set("alpha", "0.5"), granlc::ParameterError);
  EXPECT_THROW(ps.set("quad-nodes", "-3"), granlc::InputError);
  EXPECT_THROW(ps.set("strains", "[1, -1]"), granlc::InputError);
  EXPECT_THROW(JefferyReference(5.0).transient(-1.0), granlc::ParameterError);
}

// The long-strain density: its moments against the orbit-average quadrature, and its
// polar histogram against exact samples of the time-averaged ensemble.
TEST(Jeffery, TimeAveragedDensity) {
  const double alpha = 5.0;
  const JefferyReference ref(alpha);
  const auto st = ref.steady();
  double m0 = 0.0, m2 = 0.0, m4 = 0.0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {  // midpoint rule in θ on [0, π/2] (f̄ is smooth in θ)
    const double th = 0.5 * kPi * (i + 0.5) / n;
    const double c = std::cos(th);
    const double f = ref.polarDensity(th) * std::sin(th) * 0.5 * kPi / n * 4.0 * kPi;
    m0 += f;
    m2 += f * 0.5 * (3.0 * c * c - 1.0);
    m4 += f * (35.0 * c * c * c * c - 30.0 * c * c + 3.0) / 8.0;
  }
  EXPECT_NEAR(m0, 1.0, 2e-6);
  EXPECT_NEAR(m2, st.order.S2, 2e-6);
  EXPECT_NEAR(m4, st.S4, 2e-6);
  EXPECT_NEAR(JefferyReference(1.0).polarDensity(0.7), 1.0 / (4.0 * kPi), 1e-13);

  const int bins = 30;
  const auto d = ref.polarDistribution(bins);
  EXPECT_NEAR(d.totalMass(), 1.0, 1e-12);
  std::mt19937_64 rng(4242);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const std::size_t samples = 200000;
  std::vector<double> counts(bins, 0.0);
  std::size_t k = 0;
  for (const auto& u0 : isotropicSample(samples, 31)) {
    const Eigen::Vector3d u = ref.evolve(u0, ref.period() * uni(rng));
    const double th = std::acos(std::min(1.0, std::abs(u.x())));
    counts[std::min<std::size_t>(bins - 1, static_cast<std::size_t>(th / (0.5 * kPi) * bins))] += 1.0;
    ++k;
  }
  for (int i = 0; i < bins; ++i) {
    const double p = d.masses()[static_cast<std::size_t>(i)];
    const double expected = p * static_cast<double>(samples);
    EXPECT_NEAR(counts[static_cast<std::size_t>(i)], expected, 4.0 * std::sqrt(expected * (1.0 - p)) + 1.0) << i;
  }
}

// End to end: `granlc jeffery` writes the documented datasets; checked against closed forms.
TEST(Jeffery, CommandLine) {
  const auto dir = std::filesystem::temp_directory_path() / "granlc_test_jeffery_cli";
  std::filesystem::create_directories(dir);
  const auto out = (dir / "j.h5").string();
  const std::string cmd = std::string(GRANLC_BINARY) +
                          " jeffery --quiet --alpha 1 --strains 0,2.5 --out " + out;
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const granlc::io::H5Input in(out);
  EXPECT_NEAR(in.readDouble("/jeffery/S2"), 0.0, 1e-12);
  EXPECT_NEAR(in.readDouble("/jeffery/omega_tilde"), 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(in.readDouble("/jeffery/omega_tilde_inplane"), 1.0, 1e-12);
  EXPECT_NEAR(in.readDouble("/jeffery/period"), 4.0 * kPi, 1e-12);
  EXPECT_EQ(in.dims("/jeffery/Q"), (std::vector<std::size_t>{3, 3}));
  EXPECT_EQ(in.readDoubles("/jeffery/eigenvalues").size(), 3u);
  EXPECT_EQ(in.readDoubles("/jeffery/transient/S2").size(), 2u);
  EXPECT_EQ(in.dims("/jeffery/transient/Q"), (std::vector<std::size_t>{2, 3, 3}));
  const auto f = in.readDoubles("/distribution/f_tilde");
  ASSERT_EQ(f.size(), 90u);
  EXPECT_NEAR(f[30], (std::cos(30.0 * kPi / 180.0) - std::cos(31.0 * kPi / 180.0)) / (kPi / 180.0), 1e-10);
  EXPECT_NEAR(in.readDoubles("/distribution/theta_deg")[30], 30.5, 1e-12);
  const std::string bad = std::string(GRANLC_BINARY) + " jeffery --quiet --alpha 0.5 --out " +
                          (dir / "bad.h5").string() + " 2>/dev/null";
  EXPECT_NE(std::system(bad.c_str()), 0);
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.h5"));
}

}  // namespace
