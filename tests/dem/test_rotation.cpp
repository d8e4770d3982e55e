// NoSquishRotation (dem/integrate/NoSquishRotation.hpp, docs/rotation.md) against analytic rigid-body
// motion: the free symmetric top (Euler: body-frame precession at Ω_p = (I3 − I1)/I1 ω3,
// lab-frame precession of the axis about L at |L|/I1), the free asymmetric top (Jacobi
// elliptic functions, Landau & Lifshitz §37, evaluated with GSL), the sphere (rotation by
// |ω| t about a fixed axis), a constant torque (L = L0 + τ t), a torque-driven top in an
// orienting potential (second order), time reversibility and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <gsl/gsl_sf_ellint.h>
#include <gsl/gsl_sf_elljac.h>
#include <gsl/gsl_errno.h>
#include <omp.h>

#include "core/Error.hpp"
#include "dem/integrate/NoSquishRotation.hpp"
#include "dem/LeesEdwardsBox.hpp"
#include "dem/Particles.hpp"
#include "dem/integrate/SphereRotation.hpp"
#include "dem/shape/Superellipsoid.hpp"
#include "dem/integrate/VelocityVerlet.hpp"

namespace {

using granlc::dem::NoSquishRotation;
using granlc::dem::Particles;
using granlc::dem::Quat;
using granlc::dem::Vec3;
using Splitting = NoSquishRotation::Splitting;
using TorqueFn = std::function<void(Particles&)>;

constexpr double kPi = std::numbers::pi;

// Round-off model for the "exact" claims: every step adds O(u) relative error (u = 2^-53)
// to the conserved quantities, and a relative error δ of a rate becomes a phase error δ·Θ
// after a total rotation angle Θ. Bound: 10 · n · u · (1 + Θ) after n steps.
double roundoff(long n, double theta = 0.0) {
  return 10.0 * static_cast<double>(n) * 0.5 * std::numeric_limits<double>::epsilon() *
         (1.0 + theta);
}

const char* name(Splitting s) { return s == Splitting::Spherical ? "spherical" : "classic"; }

// Closed-form spheroid moments (mass m, semi-axes a = b, c = α a): I_a = m (a² + c²)/5 about
// the short body axes x, y, I_c = 2 m a²/5 about the symmetry axis z.
Vec3 spheroidInertia(double alpha, double m = 1.0, double a = 1.0) {
  const double c = alpha * a;
  return {m * (a * a + c * c) / 5.0, m * (a * a + c * c) / 5.0, 2.0 * m * a * a / 5.0};
}

Particles oneGrain(const Vec3& inertia, const Quat& q, const Vec3& omegaLab) {
  Particles p;
  p.resize(1);
  p.id[0] = 7;
  p.mass[0] = 1.0;
  p.inertia[0] = inertia;
  p.q[0] = q;
  p.omega[0] = omegaLab;
  return p;
}

Quat someOrientation() {
  return Quat(Eigen::AngleAxisd(0.7, Vec3(0.3, -0.5, 0.8).normalized()));
}

void zeroTorque(Particles& p) {
  for (auto& t : p.torque) t.setZero();
}

// Kick–drift–kick, the calling pattern of the engine (torque from the previous call).
void step(Particles& p, const NoSquishRotation& rot, double h, const TorqueFn& torque) {
  rot.halfKick(p, h);
  rot.drift(p, h);
  torque(p);
  rot.halfKick(p, h);
}

double energy(const Particles& p) {
  return NoSquishRotation::kineticEnergy(p.q[0], p.inertia[0], p.omega[0]);
}
Vec3 labL(const Particles& p) {
  return NoSquishRotation::labAngularMomentum(p.q[0], p.inertia[0], p.omega[0]);
}
Vec3 bodyOmega(const Particles& p) { return p.q[0].conjugate() * p.omega[0]; }

struct Conservation {
  double energy = 0, momentum = 0, norm = 0;  // max relative deviations, max ||q| − 1|
};

// Runs n steps of free rotation, tracking the conservation errors; calls `observe` after
// every step with the step index (1 … n).
Conservation runFree(Particles& p, const NoSquishRotation& rot, double h, long n,
                     const std::function<void(long)>& observe = {}) {
  const double E0 = energy(p);
  const Vec3 L0 = labL(p);
  Conservation c;
  zeroTorque(p);
  for (long s = 1; s <= n; ++s) {
    step(p, rot, h, zeroTorque);
    c.energy = std::max(c.energy, std::abs(energy(p) - E0) / E0);
    c.momentum = std::max(c.momentum, (labL(p) - L0).norm() / L0.norm());
    c.norm = std::max(c.norm, std::abs(p.q[0].norm() - 1.0));
    if (observe) observe(s);
  }
  return c;
}

// ---------------------------------------------------------------------------------------
// Free symmetric top (spheroids α = 2, 5): conservation and Euler's precession frequency.
TEST(Rotation, FreeSymmetricTopConservesAndPrecessesAtEulerRate) {
  for (const double alpha : {2.0, 5.0}) {
    for (const Splitting s : {Splitting::Spherical, Splitting::Classic}) {
      const Vec3 I = spheroidInertia(alpha);
      const Quat q0 = someOrientation();
      const Vec3 wBody0(0.8, -0.3, 1.5);  // spin about the axis plus a tumble
      Particles p = oneGrain(I, q0, q0 * wBody0);
      const double Omega = wBody0.norm();
      const double h = 1e-4 / Omega;  // Ω·dt = 1e-4
      const long n = 100000;
      const double omegaP = (I.z() - I.x()) / I.x() * wBody0.z();  // Euler
      const double omegaL = labL(p).norm() / I.x();                 // u about L̂ in the lab
      const Vec3 Lhat = labL(p).normalized();

      // Unwrapped angles: body ω about e3 and lab u about L̂.
      auto bodyAngle = [&] { const Vec3 w = bodyOmega(p); return std::atan2(w.y(), w.x()); };
      auto labAngle = [&] {
        const Vec3 u = p.axis(0);
        const Vec3 e1 = (Vec3::UnitX() - Lhat.x() * Lhat).normalized();
        const Vec3 e2 = Lhat.cross(e1);
        return std::atan2(u.dot(e2), u.dot(e1));
      };
      double prevB = bodyAngle(), prevL = labAngle(), totB = 0, totL = 0;
      double maxW3 = 0, maxCone = 0;
      const double w30 = wBody0.z(), cone0 = p.axis(0).dot(Lhat);
      auto unwrap = [](double d) { return d - 2 * kPi * std::round(d / (2 * kPi)); };
      const Conservation c = runFree(p, NoSquishRotation(s), h, n, [&](long) {
        const double b = bodyAngle(), l = labAngle();
        totB += unwrap(b - prevB);
        totL += unwrap(l - prevL);
        prevB = b;
        prevL = l;
        maxW3 = std::max(maxW3, std::abs(bodyOmega(p).z() - w30));
        maxCone = std::max(maxCone, std::abs(p.axis(0).dot(Lhat) - cone0));
      });
      const double T = static_cast<double>(n) * h;
      const double relP = std::abs(totB / T - omegaP) / std::abs(omegaP);
      const double relL = std::abs(totL / T - omegaL) / omegaL;
      std::printf(
          "[free symmetric top] alpha=%g %-9s Omega*dt=1e-4 steps=%ld: |dE|/E=%.2e "
          "|dL|/|L|=%.2e max||q|-1|=%.2e | Omega_p Euler=%.10f measured=%.10f rel=%.2e | "
          "lab precession |L|/I1=%.10f rel=%.2e | max|dw3|=%.1e max|d(u.L)|=%.1e\n",
          alpha, name(s), n, c.energy, c.momentum, c.norm, omegaP, totB / T, relP, omegaL,
          relL, maxW3, maxCone);
      EXPECT_LT(c.energy, 1e-8);
      EXPECT_LT(c.momentum, 1e-8);
      EXPECT_LT(c.norm, 1e-15);  // renormalised each drift: a few ulp
      EXPECT_LT(relP, 1e-4);
      EXPECT_LT(relL, 1e-4);
      if (s == Splitting::Spherical) {
        // Exact for the symmetric top: errors are round-off only.
        EXPECT_LT(c.energy, roundoff(n));
        EXPECT_LT(c.momentum, roundoff(n));
        EXPECT_LT(relP, roundoff(n));
        EXPECT_LT(relL, roundoff(n));
      }
    }
  }
}

// The spherical splitting integrates the free symmetric top exactly at any step: compare
// with the closed-form solution at Ω·dt = 0.3 (body ω rotating about e3 at Ω_p, the body
// rotating about the fixed lab L at |L|/I1 and about its own axis at Ω_p … i.e.
// R(t) = Rot(L̂, |L| t / I1) R0 Rot(e3, −Ω_p t)).
TEST(Rotation, SphericalSplittingIsExactForSymmetricTopAtLargeStep) {
  for (const double alpha : {2.0, 5.0}) {
    const Vec3 I = spheroidInertia(alpha);
    const Quat q0 = someOrientation();
    const Vec3 wBody0(0.8, -0.3, 1.5);
    Particles p = oneGrain(I, q0, q0 * wBody0);
    const Vec3 L = labL(p);
    const double omegaP = (I.z() - I.x()) / I.x() * wBody0.z();
    const double h = 0.3 / wBody0.norm();
    const long n = 2000;
    Particles control = p;
    const Conservation c = runFree(p, NoSquishRotation(Splitting::Spherical), h, n);
    const Conservation cc = runFree(control, NoSquishRotation(Splitting::Classic), h, n);
    const double t = static_cast<double>(n) * h;
    const double theta = L.norm() * t / I.x() + std::abs(omegaP) * t;  // total angle
    const Quat exact = Quat(Eigen::AngleAxisd(L.norm() * t / I.x(), L.normalized())) * q0 *
                       Quat(Eigen::AngleAxisd(-omegaP * t, Vec3::UnitZ()));
    auto qDist = [](const Quat& a, const Quat& b) {
      return std::min((a.coeffs() - b.coeffs()).norm(), (a.coeffs() + b.coeffs()).norm());
    };
    const double qErr = qDist(p.q[0], exact), qErrClassic = qDist(control.q[0], exact);
    // exact body ω(t) = Rot(e3, Ω_p t) ω0; lab ω = R(t) ω_body(t).
    const Vec3 wLabExact = exact * (Quat(Eigen::AngleAxisd(omegaP * t, Vec3::UnitZ())) * wBody0);
    const double wLabErr = (p.omega[0] - wLabExact).norm() / wBody0.norm();
    std::printf(
        "[exact symmetric top] alpha=%g Omega*dt=0.3 steps=%ld t=%.1f angle=%.0f rad: spherical "
        "|q-q_exact|=%.2e |w-w_exact|/|w|=%.2e |dE|/E=%.2e |dL|/|L|=%.2e (round-off bound "
        "%.1e / %.1e) | classic (control) |q-q_exact|=%.2e |dE|/E=%.2e\n",
        alpha, n, t, theta, qErr, wLabErr, c.energy, c.momentum, roundoff(n, theta),
        roundoff(n), qErrClassic, cc.energy);
    EXPECT_LT(qErr, roundoff(n, theta));
    EXPECT_LT(wLabErr, roundoff(n, theta));
    EXPECT_LT(c.energy, roundoff(n));
    EXPECT_LT(c.momentum, roundoff(n));
    EXPECT_GT(qErrClassic, 1e3 * roundoff(n, theta));  // the test can tell exact from not
  }
}

// The shapes of the engine (dem/shape/Superellipsoid principal moments): a spheroid's moments
// are the closed form used above, and a rod (n1 = 5, α = 3.3) precesses at Euler's rate.
TEST(Rotation, SuperellipsoidGrainsPrecessAtEulerRate) {
  using granlc::dem::Superellipsoid;
  const Superellipsoid sph = Superellipsoid::spheroid(0.3, 5.0);
  const Vec3 Isph = sph.principalMoments();
  const Vec3 closed = spheroidInertia(5.0, sph.mass(), 0.3);
  EXPECT_LT((Isph - closed).norm() / closed.norm(), 1e-12) << Isph.transpose() << " vs "
                                                           << closed.transpose();
  for (const Superellipsoid& shape : {sph, Superellipsoid::rod(0.3, 3.3)}) {
    const Vec3 I = shape.principalMoments();
    const Quat q0 = someOrientation();
    const Vec3 w0(0.5, 0.2, 1.0);
    Particles p = oneGrain(I, q0, q0 * w0);
    NoSquishRotation::validate(p);
    const double omegaP = (I.z() - I.x()) / I.x() * w0.z();
    const double h = 1e-4 / w0.norm();
    const long n = 100000;
    double prev = std::atan2(w0.y(), w0.x()), total = 0;
    const Conservation c = runFree(p, NoSquishRotation(), h, n, [&](long) {
      const Vec3 w = bodyOmega(p);
      const double a = std::atan2(w.y(), w.x());
      total += a - prev - 2 * kPi * std::round((a - prev) / (2 * kPi));
      prev = a;
    });
    const double T = static_cast<double>(n) * h;
    const double rel = std::abs(total / T - omegaP) / std::abs(omegaP);
    std::printf("[superellipsoid n1=%g alpha=%.1f] I=(%.5f,%.5f,%.5f) Omega*dt=1e-4 steps=%ld: "
                "|dE|/E=%.2e |dL|/|L|=%.2e Omega_p Euler=%.8f measured=%.8f rel=%.2e\n",
                shape.n1(), shape.aspectRatio(), I.x(), I.y(), I.z(), n, c.energy, c.momentum,
                omegaP, total / T, rel);
    EXPECT_LT(c.energy, 1e-8);
    EXPECT_LT(c.momentum, 1e-8);
    EXPECT_LT(rel, 1e-4);
  }
}

// ---------------------------------------------------------------------------------------
// Free asymmetric top I = (1, 2, 3) against the Jacobi elliptic solution (Landau §37):
// with ω(0) = (ω10, 0, ω30) and M² > 2 E I2,
//   ω1 = ω10 cn τ, ω2 = A2 sn τ, ω3 = ω30 dn τ, τ = λ t,
//   λ² = (I3 − I2)(M² − 2E I1)/(I1 I2 I3), k² = (I2 − I1)(2E I3 − M²)/((I3 − I2)(M² − 2E I1)),
//   A2² = (2E I3 − M²)/(I2 (I3 − I2)); period of ω1, ω2: 4 K(k)/λ.
TEST(Rotation, FreeAsymmetricTopFollowsJacobiSolution) {
  gsl_set_error_handler_off();
  for (const Splitting s : {Splitting::Spherical, Splitting::Classic}) {
    const Vec3 I(1.0, 2.0, 3.0);
    const Quat q0 = someOrientation();
    const Vec3 w0(1.0, 0.0, 1.0);
    Particles p = oneGrain(I, q0, q0 * w0);
    const double M2 = (I.cwiseProduct(w0)).squaredNorm(), E2 = w0.dot(I.cwiseProduct(w0));
    ASSERT_GT(M2, E2 * I.y());
    const double lambda =
        std::sqrt((I.z() - I.y()) * (M2 - E2 * I.x()) / (I.x() * I.y() * I.z()));
    const double m = (I.y() - I.x()) * (E2 * I.z() - M2) / ((I.z() - I.y()) * (M2 - E2 * I.x()));
    const double A2 = std::sqrt((E2 * I.z() - M2) / (I.y() * (I.z() - I.y())));
    const double K = gsl_sf_ellint_Kcomp(std::sqrt(m), GSL_PREC_DOUBLE);
    const double period = 4.0 * K / lambda;

    const double Omega = w0.norm();
    const double h = 1e-4 / Omega;
    const long n = 100000;
    double maxDev = 0, prevW1 = w0.x();
    std::vector<double> downCross;  // times where ω1 crosses 0 going down (τ = K mod 4K)
    const Conservation c = runFree(p, NoSquishRotation(s), h, n, [&](long st) {
      const double t = static_cast<double>(st) * h;
      double sn, cn, dn;
      gsl_sf_elljac_e(lambda * t, m, &sn, &cn, &dn);
      const Vec3 exact(w0.x() * cn, A2 * sn, w0.z() * dn);
      const Vec3 w = bodyOmega(p);
      maxDev = std::max(maxDev, (w - exact).norm() / Omega);
      if (prevW1 > 0 && w.x() <= 0)
        downCross.push_back(t - h * w.x() / (w.x() - prevW1));  // linear interpolation
      prevW1 = w.x();
    });
    ASSERT_GE(downCross.size(), 1u);
    // First downward zero of ω1 (cn) at τ = K.
    const double relK = std::abs(downCross[0] - K / lambda) / (K / lambda);
    std::printf(
        "[free asymmetric top I=(1,2,3)] %-9s Omega*dt=1e-4 steps=%ld t=%.3f (period 4K/lambda=%.6f): "
        "|dE|/E=%.2e |dL|/|L|=%.2e max||q|-1|=%.2e | max|w-w_Jacobi|/|w|=%.2e | first zero "
        "of w1 at %.9f, K/lambda=%.9f rel=%.2e\n",
        name(s), n, static_cast<double>(n) * h, period, c.energy, c.momentum, c.norm, maxDev,
        downCross[0], K / lambda, relK);
    EXPECT_LT(c.energy, 1e-8);
    EXPECT_LT(c.momentum, 1e-8);
    EXPECT_LT(c.norm, 1e-15);  // renormalised each drift: a few ulp
    EXPECT_LT(maxDev, 1e-6);
    EXPECT_LT(relK, 1e-4);
  }
}

// Longer asymmetric-top run: the precession period (ω1's downward zeros, 4K/λ apart).
TEST(Rotation, AsymmetricTopPeriodOverManyPeriods) {
  gsl_set_error_handler_off();
  const Vec3 I(1.0, 2.0, 3.0);
  const Vec3 w0(1.0, 0.0, 1.0);
  const double M2 = (I.cwiseProduct(w0)).squaredNorm(), E2 = w0.dot(I.cwiseProduct(w0));
  const double lambda = std::sqrt((I.z() - I.y()) * (M2 - E2 * I.x()) / (I.x() * I.y() * I.z()));
  const double m = (I.y() - I.x()) * (E2 * I.z() - M2) / ((I.z() - I.y()) * (M2 - E2 * I.x()));
  const double period = 4.0 * gsl_sf_ellint_Kcomp(std::sqrt(m), GSL_PREC_DOUBLE) / lambda;
  for (const Splitting s : {Splitting::Spherical, Splitting::Classic}) {
    Particles p = oneGrain(I, someOrientation(), someOrientation() * w0);
    const double h = 1e-3 / w0.norm();
    const long n = static_cast<long>(10.5 * period / h);
    double prevW1 = w0.x();
    std::vector<double> downCross;
    const Conservation c = runFree(p, NoSquishRotation(s), h, n, [&](long st) {
      const double w1 = bodyOmega(p).x();
      if (prevW1 > 0 && w1 <= 0)
        downCross.push_back(static_cast<double>(st) * h - h * w1 / (w1 - prevW1));
      prevW1 = w1;
    });
    ASSERT_GE(downCross.size(), 10u);
    const double measured = (downCross.back() - downCross.front()) /
                            static_cast<double>(downCross.size() - 1);
    const double rel = std::abs(measured - period) / period;
    std::printf(
        "[asymmetric top period] %-9s Omega*dt=1e-3, %zu periods: measured %.9f analytic 4K/lambda "
        "%.9f rel=%.2e |dE|/E=%.2e\n",
        name(s), downCross.size() - 1, measured, period, rel, c.energy);
    EXPECT_LT(rel, 1e-4);
  }
}

// ---------------------------------------------------------------------------------------
// Second order. (a) Free asymmetric top; (b) a spheroid (α = 5) in the orienting potential
// U = −k (u·ẑ)², torque τ = −u × ∂U/∂u = 2k (u·ẑ) u × ẑ, total energy T + U.
double energyErrorFree(Splitting s, double h, double tEnd) {
  const Vec3 I(1.0, 2.0, 3.0);
  Particles p = oneGrain(I, someOrientation(), someOrientation() * Vec3(1.0, 0.0, 1.0));
  return runFree(p, NoSquishRotation(s), h, std::lround(tEnd / h)).energy;
}

double energyErrorPotential(Splitting s, const Vec3& I, double h, double tEnd, double* drift) {
  const double k = 2.0;
  const Quat q0(Eigen::AngleAxisd(1.0, Vec3(1, 0.3, 0).normalized()));
  Particles p = oneGrain(I, q0, q0 * Vec3(0.4, -0.2, 2.0));
  auto torque = [k](Particles& g) {
    const Vec3 u = g.axis(0);
    g.torque[0] = 2.0 * k * u.z() * u.cross(Vec3::UnitZ());
  };
  auto total = [k](const Particles& g) {
    const double uz = g.axis(0).z();
    return NoSquishRotation::kineticEnergy(g.q[0], g.inertia[0], g.omega[0]) - k * uz * uz;
  };
  torque(p);
  const NoSquishRotation rot(s);
  const double E0 = total(p);
  const double scale = NoSquishRotation::kineticEnergy(p.q[0], p.inertia[0], p.omega[0]) + k;
  const long n = std::lround(tEnd / h);
  double maxErr = 0, firstHalf = 0, secondHalf = 0;
  for (long st = 1; st <= n; ++st) {
    step(p, rot, h, torque);
    const double e = std::abs(total(p) - E0) / scale;
    maxErr = std::max(maxErr, e);
    (st <= n / 2 ? firstHalf : secondHalf) = std::max(st <= n / 2 ? firstHalf : secondHalf, e);
  }
  if (drift) *drift = secondHalf / firstHalf;
  return maxErr;
}

TEST(Rotation, EnergyErrorIsSecondOrder) {
  for (const Splitting s : {Splitting::Spherical, Splitting::Classic}) {
    const double tEnd = 40.0;
    const double e1 = energyErrorFree(s, 0.02, tEnd), e2 = energyErrorFree(s, 0.01, tEnd),
                 e3 = energyErrorFree(s, 0.005, tEnd);
    std::printf(
        "[order, free asymmetric top] %-9s dt=0.02,0.01,0.005 (|w0|=1.41): max|dE|/E = %.3e %.3e "
        "%.3e ratios %.3f %.3f\n",
        name(s), e1, e2, e3, e1 / e2, e2 / e3);
    EXPECT_NEAR(e1 / e2, 4.0, 0.4);
    EXPECT_NEAR(e2 / e3, 4.0, 0.4);
  }
  for (const Splitting s : {Splitting::Spherical, Splitting::Classic}) {
    for (const Vec3& I : {spheroidInertia(5.0), Vec3(1.0, 2.0, 3.0)}) {
      const double tEnd = 40.0;
      double d1 = 0, d2 = 0, d3 = 0;
      const double e1 = energyErrorPotential(s, I, 0.02, tEnd, &d1),
                   e2 = energyErrorPotential(s, I, 0.01, tEnd, &d2),
                   e3 = energyErrorPotential(s, I, 0.005, tEnd, &d3);
      std::printf(
          "[order, top in U=-k(u.z)^2] %-9s I=(%.2f,%.2f,%.2f) dt=0.02,0.01,0.005: "
          "max|dE|/(T0+k) = %.3e %.3e %.3e ratios %.3f %.3f | 2nd/1st half max error %.2f %.2f "
          "%.2f\n",
          name(s), I.x(), I.y(), I.z(), e1, e2, e3, e1 / e2, e2 / e3, d1, d2, d3);
      EXPECT_NEAR(e1 / e2, 4.0, 0.4);
      EXPECT_NEAR(e2 / e3, 4.0, 0.4);
      // Symplectic: bounded error, no secular growth from the first to the second half.
      EXPECT_LT(d3, 1.5);
    }
  }
}

// The kernel itself (no renormalisation) preserves |q|: over 10^5 steps the drift stays
// within the worst-case round-off bound n_steps · n_rotations · ε, and π keeps |π| (the
// free rotations are orthogonal maps of π).
TEST(Rotation, KernelPreservesQuaternionNorm) {
  for (const Splitting s : {Splitting::Spherical, Splitting::Classic}) {
    for (const Vec3& I : {spheroidInertia(5.0), Vec3(1.0, 2.0, 3.0)}) {
      Quat q = someOrientation();
      Vec3 pi = I.cwiseProduct(Vec3(0.8, -0.3, 1.5));
      const double pi0 = pi.norm();
      const long n = 100000;
      const double h = 1e-4;
      double maxNorm = 0, maxPi = 0;
      for (long st = 0; st < n; ++st) {
        NoSquishRotation::freeRotation(q, pi, I, h, s);
        maxNorm = std::max(maxNorm, std::abs(q.norm() - 1.0));
        maxPi = std::max(maxPi, std::abs(pi.norm() - pi0) / pi0);
      }
      const int rotations = s == Splitting::Classic ? 5 : 4;
      const double bound = static_cast<double>(n) * rotations * 1.1102230246251565e-16;
      std::printf("[kernel norm] %-9s I=(%.2f,%.2f,%.2f) %ld steps without renormalisation: "
                  "max||q|-1|=%.2e (bound n*rotations*eps=%.1e) max||pi|-|pi0||/|pi0|=%.2e\n",
                  name(s), I.x(), I.y(), I.z(), n, maxNorm, bound, maxPi);
      EXPECT_LT(maxNorm, bound);
      EXPECT_LT(maxPi, bound);
    }
  }
}

// The elementary rotations against Eigen's AngleAxis, for angles on both sides of the
// small-angle (Taylor) branch at |θ/2| = 0.1 and up to π: q ⊗ exp(θ e_k/2), π rotated by −θ.
TEST(Rotation, ElementaryRotationsMatchAngleAxis) {
  double worstQ = 0, worstPi = 0;
  for (const double theta : {0.0, 1e-9, 1e-4, 0.05, 0.1999, 0.2001, 0.7, 2.0, 3.1}) {
    for (int axis = 0; axis < 3; ++axis) {
      const Quat q0 = someOrientation();
      const Vec3 pi0(0.3, -1.1, 0.8);
      Quat q = q0;
      Vec3 pi = pi0;
      // rate · π_k · h = θ with h = 1.
      NoSquishRotation::rotateAboutBodyAxis(q, pi, axis, theta / pi0[axis], 1.0);
      const Vec3 e = Vec3::Unit(axis);
      const Quat qRef = q0 * Quat(Eigen::AngleAxisd(theta, e));
      const Vec3 piRef = Eigen::AngleAxisd(-theta, e) * pi0;
      worstQ = std::max(worstQ, (q.coeffs() - qRef.coeffs()).norm());
      worstPi = std::max(worstPi, (pi - piRef).norm() / pi0.norm());
      // Lab L unchanged.
      EXPECT_LT((q * pi - q0 * pi0).norm(), 1e-15 * 10);
    }
    // Spherical flow: rotation by |π| h / I about the body axis π̂.
    const Quat q0 = someOrientation();
    const Vec3 pi0(0.3, -1.1, 0.8);
    Quat q = q0;
    NoSquishRotation::rotateSpherical(q, pi0, theta / pi0.norm(), 1.0);
    const Quat qRef =
        theta == 0.0 ? q0 : Quat(q0 * Quat(Eigen::AngleAxisd(theta, pi0.normalized())));
    worstQ = std::max(worstQ, (q.coeffs() - qRef.coeffs()).norm());
  }
  std::printf("[elementary rotations] vs Eigen AngleAxis, theta in [0, 3.1]: max|q - q_ref|=%.2e "
              "max|pi - pi_ref|/|pi|=%.2e\n",
              worstQ, worstPi);
  EXPECT_LT(worstQ, 4 * std::numeric_limits<double>::epsilon());
  EXPECT_LT(worstPi, 4 * std::numeric_limits<double>::epsilon());
}

// Long run of a non-integrable case (asymmetric top in the orienting potential, 10^6 steps
// at dt = 0.02): a symplectic scheme keeps the energy error bounded — the mean and the
// spread of E − E0 over the last tenth of the run equal those over the first tenth.
TEST(Rotation, NoSecularEnergyDriftOverLongRun) {
  const double k = 2.0;
  auto torque = [k](Particles& g) {
    const Vec3 u = g.axis(0);
    g.torque[0] = 2.0 * k * u.z() * u.cross(Vec3::UnitZ());
  };
  auto total = [k](const Particles& g) {
    const double uz = g.axis(0).z();
    return NoSquishRotation::kineticEnergy(g.q[0], g.inertia[0], g.omega[0]) - k * uz * uz;
  };
  for (const Splitting s : {Splitting::Spherical, Splitting::Classic}) {
    const Quat q0(Eigen::AngleAxisd(1.0, Vec3(1, 0.3, 0).normalized()));
    Particles p = oneGrain(Vec3(1.0, 2.0, 3.0), q0, q0 * Vec3(0.4, -0.2, 2.0));
    torque(p);
    const NoSquishRotation rot(s);
    const double E0 = total(p);
    const double scale = energy(p) + k;
    const long n = 1000000, tenth = n / 10;
    double meanFirst = 0, meanLast = 0, maxFirst = 0, maxLast = 0, maxLz = 0;
    const double Lz0 = labL(p).z(), Lscale = labL(p).norm();
    for (long st = 1; st <= n; ++st) {
      step(p, rot, 0.02, torque);
      // τ_z = 0 for a potential of u_z alone: L_z is conserved exactly by kicks and drifts.
      maxLz = std::max(maxLz, std::abs(labL(p).z() - Lz0) / Lscale);
      const double d = (total(p) - E0) / scale;
      if (st <= tenth) {
        meanFirst += d / static_cast<double>(tenth);
        maxFirst = std::max(maxFirst, std::abs(d));
      } else if (st > n - tenth) {
        meanLast += d / static_cast<double>(tenth);
        maxLast = std::max(maxLast, std::abs(d));
      }
    }
    std::printf("[long run] %-9s I=(1,2,3) in U=-2(u.z)^2, 10^6 steps dt=0.02 (t=20000): "
                "(E-E0)/(T0+k) first tenth mean %.2e max %.2e | last tenth mean %.2e max %.2e | "
                "max|L_z - L_z0|/|L0| = %.2e (round-off bound %.1e)\n",
                name(s), meanFirst, maxFirst, meanLast, maxLast, maxLz, roundoff(n));
    EXPECT_LT(maxLz, roundoff(n));
    EXPECT_LT(maxLast, 1.5 * maxFirst);
    EXPECT_LT(std::abs(meanLast - meanFirst), 0.5 * maxFirst);
  }
}

// ---------------------------------------------------------------------------------------
// Spheres: I1 = I2 = I3 → rotation by |ω| t about the fixed axis ω.
TEST(Rotation, SphereRotatesExactlyAboutFixedAxis) {
  const double I0 = 0.4 * 0.25;  // 2/5 m r², m = 1, r = 1/2
  const Quat q0 = someOrientation();
  const Vec3 w(3.0, -1.0, 2.0);
  for (const Splitting s : {Splitting::Spherical, Splitting::Classic}) {
    for (const double wdt : {1e-4, 0.05}) {
      Particles p = oneGrain(Vec3::Constant(I0), q0, w);
      const double h = wdt / w.norm();
      const long n = 20000;
      runFree(p, NoSquishRotation(s), h, n);
      const double t = static_cast<double>(n) * h;
      const Quat exact = Quat(Eigen::AngleAxisd(w.norm() * t, w.normalized())) * q0;
      const double err = std::min((p.q[0].coeffs() - exact.coeffs()).norm(),
                                  (p.q[0].coeffs() + exact.coeffs()).norm());
      const double wErr = (p.omega[0] - w).norm() / w.norm();
      std::printf("[sphere] %-9s |w|dt=%g steps=%ld angle=%.1f rad: |q - q_exact|=%.2e "
                  "|w - w0|/|w0|=%.2e\n",
                  name(s), wdt, n, w.norm() * t, err, wErr);
      const double theta = w.norm() * t;
      if (s == Splitting::Spherical) {
        EXPECT_LT(err, roundoff(n, theta));
        EXPECT_LT(wErr, roundoff(n));
      } else if (wdt > 0.01) {
        EXPECT_GT(err, 1e3 * roundoff(n, theta));  // Classic is only second order
      }
    }
  }
}

// Constant lab torque: L(t) = L0 + τ t for any body; for a sphere with τ ∥ ω0 the rotation
// angle is ω0 t + ½ (τ/I) t² about the fixed axis (kick–drift–kick is exact for it).
TEST(Rotation, ConstantTorqueGivesLinearAngularMomentum) {
  const Vec3 tau(0.3, -0.2, 0.5);
  auto constTorque = [&tau](Particles& g) { g.torque[0] = tau; };
  for (const Vec3& I : {Vec3(Vec3::Constant(0.1)), spheroidInertia(5.0), Vec3(1.0, 2.0, 3.0)}) {
    const Quat q0 = someOrientation();
    Particles p = oneGrain(I, q0, Vec3(1.0, 0.5, -0.7));
    const Vec3 L0 = labL(p);
    constTorque(p);
    const NoSquishRotation rot;
    const double h = 1e-3;
    const long n = 20000;
    double maxErr = 0;
    for (long st = 1; st <= n; ++st) {
      step(p, rot, h, constTorque);
      const Vec3 Lexact = L0 + tau * (static_cast<double>(st) * h);
      maxErr = std::max(maxErr, (labL(p) - Lexact).norm() / Lexact.norm());
    }
    std::printf("[constant torque] I=(%.2f,%.2f,%.2f) steps=%ld: max|L - (L0 + tau t)|/|L| = %.2e\n",
                I.x(), I.y(), I.z(), n, maxErr);
    EXPECT_LT(maxErr, roundoff(n));
  }
  // Sphere, τ ∥ ω0: uniformly accelerated rotation about a fixed axis.
  const double I0 = 0.1;
  const Vec3 axis = Vec3(1, -2, 0.5).normalized();
  const Vec3 tauPar = 0.7 * axis;
  const Quat q0 = someOrientation();
  Particles p = oneGrain(Vec3::Constant(I0), q0, 2.0 * axis);
  auto parTorque = [&tauPar](Particles& g) { g.torque[0] = tauPar; };
  parTorque(p);
  const NoSquishRotation rot;
  const double h = 1e-3;
  const long n = 20000;
  for (long st = 1; st <= n; ++st) step(p, rot, h, parTorque);
  const double t = static_cast<double>(n) * h;
  const double angle = 2.0 * t + 0.5 * (0.7 / I0) * t * t;
  const Quat exact = Quat(Eigen::AngleAxisd(angle, axis)) * q0;
  const double err = std::min((p.q[0].coeffs() - exact.coeffs()).norm(),
                              (p.q[0].coeffs() + exact.coeffs()).norm());
  const double wErr = (p.omega[0] - (2.0 + 0.7 / I0 * t) * axis).norm() / p.omega[0].norm();
  std::printf("[constant torque, sphere, tau || w] t=%.0f angle=%.1f rad: |q - q_exact|=%.2e "
              "|w - w_exact|/|w|=%.2e\n",
              t, angle, err, wErr);
  EXPECT_LT(err, roundoff(n, angle));
  EXPECT_LT(wErr, roundoff(n));
}

// ---------------------------------------------------------------------------------------
// Time reversibility: n steps, flip ω, n steps, flip ω → the initial state.
TEST(Rotation, TimeReversible) {
  const double k = 2.0;
  auto torque = [k](Particles& g) {
    const Vec3 u = g.axis(0);
    g.torque[0] = 2.0 * k * u.z() * u.cross(Vec3::UnitZ());
  };
  for (const Splitting s : {Splitting::Spherical, Splitting::Classic}) {
    const Quat q0 = someOrientation();
    const Vec3 w0(0.4, -1.2, 2.0);
    Particles p = oneGrain(Vec3(1.0, 2.0, 3.0), q0, w0);
    torque(p);
    const NoSquishRotation rot(s);
    const double h = 0.01;
    for (int st = 0; st < 5000; ++st) step(p, rot, h, torque);
    const double moved = (p.q[0].coeffs() - q0.coeffs()).norm();
    p.omega[0] = -p.omega[0];
    for (int st = 0; st < 5000; ++st) step(p, rot, h, torque);
    p.omega[0] = -p.omega[0];
    const double qErr = std::min((p.q[0].coeffs() - q0.coeffs()).norm(),
                                 (p.q[0].coeffs() + q0.coeffs()).norm());
    const double wErr = (p.omega[0] - w0).norm() / w0.norm();
    std::printf("[reversibility] %-9s 5000 steps forth and back (|q - q0| mid-way %.2f): "
                "|q - q0|=%.2e |w - w0|/|w0|=%.2e\n",
                name(s), moved, qErr, wErr);
    // Round-off (≈ 1e-11 here, amplified by the dynamics) ≪ 1e-10 ≪ the O(h²) ≈ 1e-4 error
    // a non-palindromic step order would leave.
    EXPECT_GT(moved, 0.1);
    EXPECT_LT(qErr, 1e-10);
    EXPECT_LT(wErr, 1e-10);
  }
}

// Many grains: the loops give the per-grain kernels' result, independent of thread count.
TEST(Rotation, ManyGrainsMatchKernelAndAreThreadIndependent) {
  const std::size_t N = 5000;
  Particles p;
  p.resize(N);
  for (std::size_t i = 0; i < N; ++i) {
    const double x = static_cast<double>(i);
    p.id[i] = i;
    p.inertia[i] = spheroidInertia(1.0 + 0.001 * x);
    p.q[i] = Quat(Eigen::AngleAxisd(0.01 * x, Vec3(std::sin(x), std::cos(x), 0.5).normalized()));
    p.omega[i] = Vec3(std::sin(1.3 * x), std::cos(0.7 * x), 0.5);
    p.torque[i] = Vec3(0.1, -0.2 * std::sin(x), 0.3);
  }
  NoSquishRotation::validate(p);
  const NoSquishRotation rot;
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    Particles c = p;
    for (int st = 0; st < 10; ++st) {
      rot.halfKick(c, 1e-3);
      rot.drift(c, 1e-3);
      rot.halfKick(c, 1e-3);
    }
    return c;
  };
  const Particles a = run(1), b = run(2);
  // Kernel reference for grain 123.
  Quat q = p.q[123];
  Vec3 w = p.omega[123];
  const Vec3 I = p.inertia[123], tau = p.torque[123];
  for (int st = 0; st < 10; ++st) {
    Vec3 L = NoSquishRotation::labAngularMomentum(q, I, w) + 0.5e-3 * tau;
    Vec3 pi = q.conjugate() * L;
    NoSquishRotation::freeRotation(q, pi, I, 1e-3, Splitting::Spherical);
    q.normalize();
    L = q * pi + 0.5e-3 * tau;
    w = NoSquishRotation::labOmega(q, I, q.conjugate() * L);
  }
  bool identical = true;
  for (std::size_t i = 0; i < N; ++i)
    identical = identical && a.q[i].coeffs() == b.q[i].coeffs() && a.omega[i] == b.omega[i];
  EXPECT_TRUE(identical);
  EXPECT_LT((a.q[123].coeffs() - q.coeffs()).norm(), 1e-13);
  EXPECT_LT((a.omega[123] - w).norm(), 1e-12);
}

// In the engine: VelocityVerlet with NoSquishRotation as its RotationIntegrator gives the
// same rotation as the direct kick–drift–kick above, and for spheres the same as
// SphereRotation (both exact rotations by |ω| dt).
TEST(Rotation, PlugsIntoVelocityVerlet) {
  using granlc::dem::LeesEdwardsBox;
  using granlc::dem::SphereRotation;
  using granlc::dem::VelocityVerlet;
  const double k = 2.0;
  auto torque = [k](Particles& g) {
    const Vec3 u = g.axis(0);
    g.torque[0] = 2.0 * k * u.z() * u.cross(Vec3::UnitZ());
  };
  const NoSquishRotation rot;
  Particles a = oneGrain(spheroidInertia(5.0), someOrientation(), Vec3(0.4, -0.2, 2.0));
  a.x[0] = Vec3(5, 5, 5);
  a.v[0] = Vec3(0.01, 0.02, -0.01);
  Particles b = a;
  torque(a);
  torque(b);
  LeesEdwardsBox box(Vec3(10, 10, 10), 0.0);
  const VelocityVerlet vv(rot);
  const double h = 1e-3;
  for (int st = 0; st < 1000; ++st) {
    vv.firstHalf(a, box, h);
    torque(a);
    vv.secondHalf(a, h);
    step(b, rot, h, torque);
  }
  EXPECT_EQ(a.q[0].coeffs(), b.q[0].coeffs());
  EXPECT_EQ(a.omega[0], b.omega[0]);

  // Spheres under a constant torque: NoSquishRotation vs SphereRotation.
  const Vec3 tau(0.3, -0.2, 0.5);
  Particles s1 = oneGrain(Vec3::Constant(0.1), someOrientation(), Vec3(1.0, 0.5, -0.7));
  s1.torque[0] = tau;
  Particles s2 = s1;
  const SphereRotation sphere;
  for (int st = 0; st < 10000; ++st) {
    for (const granlc::dem::RotationIntegrator* r :
         {static_cast<const granlc::dem::RotationIntegrator*>(&rot),
          static_cast<const granlc::dem::RotationIntegrator*>(&sphere)}) {
      Particles& g = r == &rot ? s1 : s2;
      r->halfKick(g, h);
      r->drift(g, h);
      r->halfKick(g, h);
    }
  }
  const double dq = std::min((s1.q[0].coeffs() - s2.q[0].coeffs()).norm(),
                             (s1.q[0].coeffs() + s2.q[0].coeffs()).norm());
  const double dw = (s1.omega[0] - s2.omega[0]).norm() / s1.omega[0].norm();
  const double angle = 10000 * h * s1.omega[0].norm();
  std::printf("[vs SphereRotation] sphere, constant torque, 10^4 steps (~%.0f rad): |dq|=%.2e "
              "|dw|/|w|=%.2e\n",
              angle, dq, dw);
  EXPECT_LT(dq, roundoff(10000, angle));
  EXPECT_LT(dw, roundoff(10000));
}

// ---------------------------------------------------------------------------------------
TEST(Rotation, BadInputNamesParameter) {
  auto expectError = [](Particles p, const std::string& what) {
    try {
      NoSquishRotation::validate(p);
      ADD_FAILURE() << "no error for " << what;
    } catch (const granlc::ParameterError& e) {
      std::printf("[bad input] %s -> %s\n", what.c_str(), e.what());
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  const Quat q = someOrientation();
  expectError(oneGrain(Vec3(1, 0, 1), q, Vec3::Zero()), "inertia");
  expectError(oneGrain(Vec3(1, -1, 1), q, Vec3::Zero()), "inertia");
  expectError(oneGrain(Vec3(1, NAN, 1), q, Vec3::Zero()), "inertia");
  expectError(oneGrain(Vec3(1, 1, 3), q, Vec3::Zero()), "inertia");  // I3 > I1 + I2
  expectError(oneGrain(Vec3(1, 1, 1), Quat(1.1, 0, 0, 0), Vec3::Zero()), "orientation");
  Particles ok = oneGrain(Vec3(1, 2, 3), q, Vec3(1, 0, 0));
  EXPECT_NO_THROW(NoSquishRotation::validate(ok));
  const NoSquishRotation rot;
  EXPECT_THROW(rot.halfKick(ok, NAN), granlc::ParameterError);
  EXPECT_THROW(rot.drift(ok, INFINITY), granlc::ParameterError);
}

}  // namespace
