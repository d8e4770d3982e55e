// Superellipsoid: derivatives, volume, inertia, curvature, bounding volumes, support,
// each against an independent computation (GSL quadrature of the profile, Monte Carlo,
// finite differences, analytic spheroid formulas, dense sampling).
#include <gtest/gtest.h>
#include <gsl/gsl_integration.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "core/Error.hpp"
#include "dem/shape/Superellipsoid.hpp"

namespace {

using granlc::dem::Mat3;
using granlc::dem::Superellipsoid;
using granlc::dem::Vec3;
constexpr double kPi = std::numbers::pi;

// Independent inside–outside function (plain pow, docs/model.md §3 form).
double refF(const Vec3& X, double a, double c, double n1, double n2) {
  return std::pow((std::pow(std::abs(X.x()), n2) + std::pow(std::abs(X.y()), n2)) / std::pow(a, n2),
                  n1 / n2) +
         std::pow(std::abs(X.z() / c), n1) - 1.0;
}

Vec3 randomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  Vec3 v(g(rng), g(rng), g(rng));
  return v.normalized();
}

// GSL adaptive quadrature of f on [lo, hi].
template <class Fn>
double integrate(Fn f, double lo, double hi) {
  gsl_integration_workspace* w = gsl_integration_workspace_alloc(2000);
  gsl_function F;
  F.function = [](double x, void* p) { return (*static_cast<Fn*>(p))(x); };
  F.params = &f;
  double result = 0.0, err = 0.0;
  gsl_integration_qags(&F, lo, hi, 0.0, 1e-12, 2000, w, &result, &err);
  gsl_integration_workspace_free(w);
  return result;
}

TEST(Superellipsoid, SpheroidClosedFormsExact) {
  for (double alpha : {1.0, 1.5, 3.0, 5.0, 7.0}) {
    const double a = 0.37;
    const Superellipsoid s = Superellipsoid::spheroid(a, alpha);
    const double c = alpha * a;
    const double V = 4.0 / 3.0 * kPi * a * a * c;
    const double m = 2.5 * V;
    const Vec3 I = s.principalMoments(2.5);
    std::printf("spheroid alpha=%g: V=%.15g (exact %.15g) Ixx=%.15g (%.15g) Izz=%.15g (%.15g)\n",
                alpha, s.volume(), V, I.x(), m * (a * a + c * c) / 5.0, I.z(), 0.4 * m * a * a);
    EXPECT_NEAR(s.volume() / V, 1.0, 1e-13);
    EXPECT_NEAR(I.x() / (m * (a * a + c * c) / 5.0), 1.0, 1e-13);
    EXPECT_NEAR(I.y(), I.x(), 1e-15 * I.x());
    EXPECT_NEAR(I.z() / (0.4 * m * a * a), 1.0, 1e-13);
    EXPECT_NEAR(s.volumeEquivalentRadius(), std::cbrt(a * a * c), 1e-14);
    EXPECT_NEAR(s.boundingRadius(), std::max(a, c), 1e-10 * c);
  }
}

// Bodies of revolution (n2 = 2): V = ∫ πρ² dz, ∫x² = ∫ πρ⁴/4 dz, ∫z² = ∫ πρ² z² dz.
TEST(Superellipsoid, RodVolumeAndInertiaAgainstQuadrature) {
  for (double n1 : {2.0, 3.0, 5.0, 8.0}) {
    for (double alpha : {2.0, 3.3, 5.0}) {
      const double a = 0.3, c = alpha * a;
      const Superellipsoid s(a, c, n1, 2.0);
      auto rho = [&](double z) { return a * std::pow(1.0 - std::pow(std::abs(z / c), n1), 1.0 / n1); };
      const double V = integrate([&](double z) { return kPi * std::pow(rho(z), 2); }, -c, c);
      const double x2 = integrate([&](double z) { return 0.25 * kPi * std::pow(rho(z), 4); }, -c, c);
      const double z2 =
          integrate([&](double z) { return kPi * std::pow(rho(z), 2) * z * z; }, -c, c);
      const Vec3 I = s.principalMoments(1.0);
      std::printf("n1=%g alpha=%g: V=%.12g (quad %.12g)  Ixx=%.12g (%.12g)  Izz=%.12g (%.12g)\n", n1,
                  alpha, s.volume(), V, I.x(), x2 + z2, I.z(), 2 * x2);
      EXPECT_NEAR(s.volume() / V, 1.0, 1e-9);
      EXPECT_NEAR(I.x() / (x2 + z2), 1.0, 1e-9);
      EXPECT_NEAR(I.z() / (2.0 * x2), 1.0, 1e-9);
    }
  }
}

// A square-ish cross-section (n2 = 3, 4): Monte Carlo in the bounding box, 4σ.
TEST(Superellipsoid, GeneralVolumeAndInertiaAgainstMonteCarlo) {
  std::mt19937_64 rng(12345);
  for (auto [n1, n2] : {std::pair{5.0, 3.0}, std::pair{3.0, 4.0}}) {
    const double a = 0.5, c = 1.2;
    const Superellipsoid s(a, c, n1, n2);
    std::uniform_real_distribution<double> ux(-a, a), uz(-c, c);
    const int N = 2000000;
    double sv = 0, sxx = 0, szz = 0, sxx2 = 0, szz2 = 0;
    for (int k = 0; k < N; ++k) {
      const Vec3 X(ux(rng), ux(rng), uz(rng));
      if (refF(X, a, c, n1, n2) <= 0.0) {
        sv += 1;
        const double ixx = X.y() * X.y() + X.z() * X.z(), izz = X.x() * X.x() + X.y() * X.y();
        sxx += ixx;
        szz += izz;
        sxx2 += ixx * ixx;
        szz2 += izz * izz;
      }
    }
    const double box = 8 * a * a * c;
    const double V = box * sv / N, Vse = box * std::sqrt(sv / N * (1 - sv / N) / N);
    const double Ixx = box * sxx / N, Ixxse = box * std::sqrt((sxx2 / N - std::pow(sxx / N, 2)) / N);
    const double Izz = box * szz / N, Izzse = box * std::sqrt((szz2 / N - std::pow(szz / N, 2)) / N);
    const Vec3 I = s.principalMoments();
    std::printf("n1=%g n2=%g: V=%.6f MC %.6f±%.6f; Ixx=%.6f MC %.6f±%.6f; Izz=%.6f MC %.6f±%.6f\n",
                n1, n2, s.volume(), V, Vse, I.x(), Ixx, Ixxse, I.z(), Izz, Izzse);
    EXPECT_NEAR(s.volume(), V, 4 * Vse);
    EXPECT_NEAR(I.x(), Ixx, 4 * Ixxse);
    EXPECT_NEAR(I.z(), Izz, 4 * Izzse);
  }
}

TEST(Superellipsoid, GradientAndHessianMatchFiniteDifferences) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (auto [n1, n2] : {std::pair{2.0, 2.0}, std::pair{5.0, 2.0}, std::pair{3.5, 2.0},
                        std::pair{5.0, 3.0}, std::pair{4.0, 2.5}}) {
    const double a = 0.4, c = 1.3;
    const Superellipsoid s(a, c, n1, n2);
    double maxErrG = 0, maxErrH = 0;
    for (int k = 0; k < 200; ++k) {
      const Vec3 X(a * u(rng), a * u(rng), c * u(rng));
      Vec3 g, g2;
      Mat3 H;
      const double f = s.valueGradientHessian(X, g, H);
      EXPECT_NEAR(f, refF(X, a, c, n1, n2), 1e-12 * (1 + std::abs(f)));
      EXPECT_NEAR(s.valueGradient(X, g2), f, 1e-14 * (1 + std::abs(f)));
      EXPECT_LT((g2 - g).norm(), 1e-13 * (1 + g.norm()));
      const double h = 1e-6;
      for (int i = 0; i < 3; ++i) {
        Vec3 e = Vec3::Zero();
        e[i] = h;
        const double fd = (refF(X + e, a, c, n1, n2) - refF(X - e, a, c, n1, n2)) / (2 * h);
        maxErrG = std::max(maxErrG, std::abs(fd - g[i]) / (1 + g.norm()));
        Vec3 gp, gm;
        s.valueGradient(X + e, gp);
        s.valueGradient(X - e, gm);
        const Vec3 col = (gp - gm) / (2 * h);
        maxErrH = std::max(maxErrH, (col - H.col(i)).norm() / (1 + H.norm()));
      }
    }
    std::printf("n1=%g n2=%g: max rel FD error gradient %.2e, Hessian %.2e\n", n1, n2, maxErrG,
                maxErrH);
    EXPECT_LT(maxErrG, 1e-7);
    EXPECT_LT(maxErrH, 1e-6);
  }
}

TEST(Superellipsoid, SphereCurvatureIsOneOverRSquared) {
  std::mt19937_64 rng(3);
  const double R = 0.73;
  const Superellipsoid s = Superellipsoid::sphere(R);
  for (int k = 0; k < 100; ++k) {
    const Vec3 X = R * randomUnit(rng);
    const auto K = s.curvatures(X);
    EXPECT_NEAR(K.gaussian * R * R, 1.0, 1e-13);
    EXPECT_NEAR(K.mean * R, 1.0, 1e-13);
    EXPECT_NEAR(K.k1 * R, 1.0, 1e-6);
    EXPECT_NEAR(K.k2 * R, 1.0, 1e-6);
  }
}

TEST(Superellipsoid, SpheroidCurvatureAtPoleAndEquator) {
  for (double alpha : {1.5, 3.0, 5.0, 7.0}) {
    const double a = 0.3, c = alpha * a;
    const Superellipsoid s = Superellipsoid::spheroid(a, alpha);
    const auto pole = s.curvatures(Vec3(0, 0, c));
    const auto eq = s.curvatures(Vec3(a / std::sqrt(2.0), a / std::sqrt(2.0), 0));
    std::printf("alpha=%g: K_pole=%.12g (c^2/a^4=%.12g), K_eq=%.12g (1/c^2=%.12g), eq k1=%.10g (1/a) "
                "k2=%.10g (a/c^2=%.10g)\n",
                alpha, pole.gaussian, c * c / std::pow(a, 4), eq.gaussian, 1 / (c * c), eq.k1 * a,
                eq.k2, a / (c * c));
    EXPECT_NEAR(pole.gaussian / (c * c / std::pow(a, 4)), 1.0, 1e-12);
    EXPECT_NEAR(pole.mean / (c / (a * a)), 1.0, 1e-12);
    EXPECT_NEAR(eq.gaussian * c * c, 1.0, 1e-12);
    EXPECT_NEAR(eq.k1 * a, 1.0, 1e-10);
    EXPECT_NEAR(eq.k2 / (a / (c * c)), 1.0, 1e-8);
  }
}

// Bodies of revolution: meridian curvature |z''|/(1+z'²)^{3/2} and parallel curvature
// |z'|/(ρ√(1+z'²)) of the profile z(ρ), by finite differences.
TEST(Superellipsoid, RodCurvatureAgainstProfileFiniteDifferences) {
  const double a = 0.3, alpha = 3.3, c = alpha * a;
  for (double n1 : {2.0, 5.0}) {
    const Superellipsoid s(a, c, n1, 2.0);
    auto z = [&](double r) { return c * std::pow(1.0 - std::pow(r / a, n1), 1.0 / n1); };
    double maxErr = 0;
    for (double r : {0.05 * a, 0.3 * a, 0.6 * a, 0.9 * a, 0.97 * a}) {
      // fourth-order central differences
      const double h = 2e-4 * a;
      const double z1 = (z(r - 2 * h) - 8 * z(r - h) + 8 * z(r + h) - z(r + 2 * h)) / (12 * h);
      const double z2 =
          (-z(r - 2 * h) + 16 * z(r - h) - 30 * z(r) + 16 * z(r + h) - z(r + 2 * h)) / (12 * h * h);
      const double km = std::abs(z2) / std::pow(1 + z1 * z1, 1.5);
      const double kp = std::abs(z1) / (r * std::sqrt(1 + z1 * z1));
      const double phi = 0.7;
      const auto K = s.curvatures(Vec3(r * std::cos(phi), r * std::sin(phi), z(r)));
      const double err = std::abs(K.gaussian - km * kp) / (km * kp);
      const double errM = std::abs(K.mean - 0.5 * (km + kp)) / (0.5 * (km + kp));
      std::printf("n1=%g rho/a=%.2f: K=%.10g (FD %.10g) H=%.10g (FD %.10g)\n", n1, r / a,
                  K.gaussian, km * kp, K.mean, 0.5 * (km + kp));
      maxErr = std::max({maxErr, err, errM});
    }
    EXPECT_LT(maxErr, 1e-4);
  }
}

TEST(Superellipsoid, BoundingRadiusAndCapsuleContainSampledSurface) {
  std::mt19937_64 rng(11);
  for (auto [n1, n2, alpha] : {std::tuple{2.0, 2.0, 5.0}, std::tuple{5.0, 2.0, 2.0},
                               std::tuple{5.0, 2.0, 3.3}, std::tuple{5.0, 2.0, 5.0},
                               std::tuple{4.0, 3.0, 1.0}, std::tuple{2.0, 2.0, 1.0}}) {
    const double a = 0.4, c = alpha * a;
    const Superellipsoid s(a, c, n1, n2);
    double rmax = 0, capsuleExcess = -1e300;
    for (int k = 0; k < 60000; ++k) {
      const Vec3 e = randomUnit(rng);
      // independent ray–surface distance: bisection on refF
      double lo = 0, hi = 2 * std::max(a, c) * 2;
      for (int it = 0; it < 80; ++it) {
        const double mid = 0.5 * (lo + hi);
        (refF(mid * e, a, c, n1, n2) < 0 ? lo : hi) = mid;
      }
      const Vec3 X = lo * e;
      rmax = std::max(rmax, X.norm());
      const double zc = std::clamp(X.z(), -s.capsuleHalfLength(), s.capsuleHalfLength());
      capsuleExcess = std::max(capsuleExcess, (X - Vec3(0, 0, zc)).norm() - s.maxRadialExtent());
      if (k < 200) {
        EXPECT_NEAR(s.radialExtent(e), lo, 1e-12);
      }
    }
    std::printf("n1=%g n2=%g alpha=%g: bounding radius %.10f, sampled max %.10f; capsule h=%.6f "
                "r=%.6f, max excess %.3e\n",
                n1, n2, alpha, s.boundingRadius(), rmax, s.capsuleHalfLength(), s.maxRadialExtent(),
                capsuleExcess);
    EXPECT_GE(s.boundingRadius(), rmax);
    EXPECT_LT(s.boundingRadius() - rmax, 1e-3 * s.boundingRadius());  // tight
    EXPECT_LE(capsuleExcess, 1e-14 * a);  // round-off
    EXPECT_GT(capsuleExcess, -2e-2 * a);  // tight
  }
}

TEST(Superellipsoid, SupportPointMaximisesProjection) {
  std::mt19937_64 rng(5);
  for (auto [n1, n2] : {std::pair{2.0, 2.0}, std::pair{5.0, 2.0}, std::pair{5.0, 3.0}}) {
    const double a = 0.4, c = 1.5;
    const Superellipsoid s(a, c, n1, n2);
    for (int k = 0; k < 200; ++k) {
      const Vec3 n = randomUnit(rng);
      const Vec3 X = s.supportPoint(n);
      EXPECT_NEAR(refF(X, a, c, n1, n2), 0.0, 1e-11);
      Vec3 g;
      s.valueGradient(X, g);
      EXPECT_NEAR(g.normalized().dot(n), 1.0, 1e-11);
      for (int j = 0; j < 50; ++j) {
        const Vec3 e = randomUnit(rng);
        EXPECT_LE(n.dot(s.radialExtent(e) * e), n.dot(X) + 1e-12);
      }
    }
  }
}

// The support function's Hessian (radius-of-curvature tensor): finite differences of the
// support point (itself checked above against the shape function), null vector n, and for
// a spheroid the principal radii at the equator (c²/a along the axis, a around it).
TEST(Superellipsoid, SupportHessianMatchesFiniteDifferencesOfSupportPoint) {
  std::mt19937_64 rng(31);
  double worst = 0;
  for (auto [n1, n2] : {std::pair{2.0, 2.0}, std::pair{5.0, 2.0}, std::pair{3.0, 2.0}}) {
    const double a = 0.4, c = 1.5;
    const Superellipsoid s(a, c, n1, n2);
    for (int k = 0; k < 300; ++k) {
      Vec3 n = randomUnit(rng);
      if (std::abs(n.z()) < 0.05 || std::hypot(n.x(), n.y()) < 0.05) continue;  // singular (flat) directions
      const Mat3 W = s.supportHessian(n);
      const double h = 1e-6;
      Mat3 fd;
      for (int j = 0; j < 3; ++j) {
        Vec3 e = Vec3::Zero();
        e[j] = h;
        fd.col(j) = (s.supportPoint(n + e) - s.supportPoint(n - e)) / (2 * h);
      }
      const double rel = (W - fd).norm() / fd.norm();
      worst = std::max(worst, rel);
      EXPECT_LT(rel, 1e-6) << n1 << " " << n.transpose();
      EXPECT_LT((W * n).norm(), 1e-10 * W.norm());
      EXPECT_LT((W - W.transpose()).norm(), 1e-12 * W.norm());
    }
  }
  std::printf("support Hessian vs finite differences of the support point: worst relative %.2e\n", worst);
  const Superellipsoid sp = Superellipsoid::spheroid(0.3, 5.0);  // a = 0.3, c = 1.5
  const Mat3 W = sp.supportHessian(Vec3::UnitX());
  EXPECT_NEAR(W(2, 2), 1.5 * 1.5 / 0.3, 1e-12);
  EXPECT_NEAR(W(1, 1), 0.3, 1e-12);
  EXPECT_NEAR(W(0, 0), 0.0, 1e-12);
}

TEST(Superellipsoid, RayExitFromInsideAndMiss) {
  const Superellipsoid s(0.4, 1.5, 5.0, 2.0);
  double t = 0;
  ASSERT_TRUE(s.rayExit(Vec3::Zero(), Vec3::UnitZ(), t));
  EXPECT_NEAR(t, 1.5, 1e-13);
  ASSERT_TRUE(s.rayExit(Vec3(0, 0, -3.0), Vec3::UnitZ(), t));
  EXPECT_NEAR(t, 4.5, 1e-13);
  EXPECT_FALSE(s.rayExit(Vec3(0.5, 0, 0), Vec3::UnitZ(), t));
}

TEST(Superellipsoid, BadParametersAreParameterErrors) {
  EXPECT_THROW(Superellipsoid(0.0, 1.0), granlc::ParameterError);
  EXPECT_THROW(Superellipsoid(1.0, -1.0), granlc::ParameterError);
  EXPECT_THROW(Superellipsoid(1.0, 1.0, 1.5, 2.0), granlc::ParameterError);
  EXPECT_THROW(Superellipsoid(1.0, 1.0, 2.0, 1.0), granlc::ParameterError);
  EXPECT_THROW(Superellipsoid(1.0, std::nan(""), 2.0, 2.0), granlc::ParameterError);
  const Superellipsoid r = Superellipsoid::rod(1.0, 5.0).withVolumeEquivalentDiameter(1.0);
  EXPECT_NEAR(r.volumeEquivalentRadius(), 0.5, 1e-14);
  EXPECT_NEAR(r.aspectRatio(), 5.0, 1e-14);
}

}  // namespace
