// Contact physics of the DEM for spheres: Hertz–Mindlin with calibrated damping,
// checked against analytic results and independent integrations. Each test prints the
// measured numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <gsl/gsl_sf_gamma.h>

#include "core/Error.hpp"
#include "dem/forces/SpherePairs.hpp"
#include "dem/contact/ContactHistory.hpp"
#include "dem/contact/ContactLaws.hpp"
#include "dem/LeesEdwardsBox.hpp"
#include "dem/contact/MaterialParams.hpp"
#include "dem/contact/NormalDamping.hpp"
#include "dem/Particles.hpp"
#include "dem/contact/SphereContact.hpp"

namespace {

using namespace granlc::dem;
constexpr double kPi = std::numbers::pi;

// ∫₀¹ (1 − u^{5/2})^{-1/2} du = (2/5) B(2/5, 1/2): the Hertz contact-time constant is twice it.
double hertzTimeConstant() { return 2.0 * 0.4 * std::exp(gsl_sf_lnbeta(0.4, 0.5)); }

// Two solid spheres (ρ = 1) in a big periodic box, integrated with velocity Verlet over the
// real ContactForceLoop (hand-made one-pair list).
struct TwoBody {
  Particles p;
  LeesEdwardsBox box{Vec3(50.0, 50.0, 50.0), 0.0};
  std::vector<std::uint32_t> offsets{0, 1, 1}, neighbors{1};
  ContactForceLoop loop;
  double dt;

  TwoBody(const HertzMindlinContact::Params& params, double ri, double rj, double dt_) : loop(params), dt(dt_) {
    p.resize(2);
    p.id = {7, 3};  // ids need not follow the index order
    p.radius = {ri, rj};
    for (std::size_t a = 0; a < 2; ++a) {
      const double r = p.radius[a];
      p.mass[a] = 4.0 / 3.0 * kPi * r * r * r;
      p.inertia[a] = Vec3::Constant(0.4 * p.mass[a] * r * r);
      p.semiAxes[a] = Vec3::Constant(r);
    }
  }
  void forces() { loop.compute(p, box, PairListView::of(offsets, neighbors, 1), dt); }
  void step() {
    for (std::size_t a = 0; a < 2; ++a) {
      p.v[a] += 0.5 * dt * p.force[a] / p.mass[a];
      p.omega[a] += 0.5 * dt * p.torque[a].cwiseQuotient(p.inertia[a]);
      p.x[a] += dt * p.v[a];
    }
    forces();
    for (std::size_t a = 0; a < 2; ++a) {
      p.v[a] += 0.5 * dt * p.force[a] / p.mass[a];
      p.omega[a] += 0.5 * dt * p.torque[a].cwiseQuotient(p.inertia[a]);
    }
  }
  double overlap() const { return p.radius[0] + p.radius[1] - (p.x[1] - p.x[0]).norm(); }
  Vec3 angularMomentum() const {
    Vec3 L = Vec3::Zero();
    for (std::size_t a = 0; a < 2; ++a)
      L += p.mass[a] * p.x[a].cross(p.v[a]) + p.inertia[a].cwiseProduct(p.omega[a]);
    return L;
  }
  Vec3 momentum() const { return p.mass[0] * p.v[0] + p.mass[1] * p.v[1]; }
};

const MaterialParams kMaterial = MaterialParams::fromKappa(2150.0);  // E = 2150^{3/2}, ν = 0.3

struct Impact {
  double restitution, duration, maxOverlap;
  int contactSteps, slidingSteps, tensileSteps;  // tensile: F_n < 0 (TensileMode::Keep, e < 1)
  double sumFn, sumFt;  // Σ F_n, Σ |F_t| over contact steps (force on j)
  double sumFnSliding, sumFtSliding;  // Σ max(F_n, 0), Σ |F_t| over the sliding steps
  Vec3 slipStart, slipEnd;  // contact-point tangential relative velocity (j − i)
  double maxAngularMomentumError, maxMomentumError;
};

// Sphere j (index 1) hits i from +x with normal speed vn and tangential (y) speed vt of the
// centres; no initial spin. dt = t_Hertz / stepsPerContact.
Impact collide(const HertzMindlinContact::Params& params, double vn, double vt, int stepsPerContact = 1000) {
  const double r = 0.5;
  const double m = 4.0 / 3.0 * kPi * r * r * r, mStar = 0.5 * m, Rstar = 0.5 * r;
  const double k = 4.0 / 3.0 * params.normal.effectiveYoungs * std::sqrt(Rstar);
  const double dmax = std::pow(5.0 * mStar * vn * vn / (4.0 * k), 0.4);
  const double tc = hertzTimeConstant() * dmax / vn;
  const double dt = tc / stepsPerContact;
  TwoBody s(params, r, r, dt);
  const double gap = 10.37 * vn * dt;
  s.p.x[0] = Vec3(10.0, 10.0, 10.0);
  s.p.x[1] = s.p.x[0] + Vec3(2 * r + gap, 0.0, 0.0);
  s.p.v[0] = Vec3(0.5 * vn, -0.5 * vt, 0.0);
  s.p.v[1] = Vec3(-0.5 * vn, 0.5 * vt, 0.0);
  s.forces();
  const Vec3 L0 = s.angularMomentum(), P0 = s.momentum();
  const double Lscale = m * s.p.x[1].norm() * (vn + vt), Pscale = m * (vn + vt);
  Impact out{};
  double tPrev = 0.0, dPrev = s.overlap(), tStart = -1.0, tEnd = -1.0;
  auto slip = [&]() {
    const Vec3 n = (s.p.x[1] - s.p.x[0]).normalized();
    const Vec3 vc = s.p.v[1] + s.p.omega[1].cross(-r * n) - s.p.v[0] - s.p.omega[0].cross(r * n);
    return Vec3(vc - vc.dot(n) * n);
  };
  out.slipStart = slip();
  for (int it = 0; it < 100 * stepsPerContact && tEnd < 0.0; ++it) {
    s.step();
    const double t = tPrev + dt, dnow = s.overlap();
    if (dPrev <= 0.0 && dnow > 0.0) tStart = tPrev + dt * (-dPrev) / (dnow - dPrev);
    if (dPrev > 0.0 && dnow <= 0.0) tEnd = tPrev + dt * dPrev / (dPrev - dnow);
    if (dnow > 0.0) {
      ++out.contactSteps;
      out.slidingSteps += static_cast<int>(s.loop.statistics().sliding);
      const Vec3 n = (s.p.x[1] - s.p.x[0]).normalized();
      const Vec3 F = s.p.force[1];
      out.sumFn += F.dot(n);
      out.sumFt += (F - F.dot(n) * n).norm();
      out.tensileSteps += F.dot(n) < 0.0 ? 1 : 0;
      if (s.loop.statistics().sliding == 1) {
        out.sumFnSliding += std::max(F.dot(n), 0.0);  // the Coulomb limit uses max(F_n, 0)
        out.sumFtSliding += (F - F.dot(n) * n).norm();
      }
      out.maxOverlap = std::max(out.maxOverlap, dnow);
    }
    out.maxAngularMomentumError = std::max(out.maxAngularMomentumError, (s.angularMomentum() - L0).norm() / Lscale);
    out.maxMomentumError = std::max(out.maxMomentumError, (s.momentum() - P0).norm() / Pscale);
    tPrev = t;
    dPrev = dnow;
  }
  EXPECT_GT(tStart, 0.0);
  EXPECT_GT(tEnd, 0.0);
  const Vec3 n = (s.p.x[1] - s.p.x[0]).normalized();
  out.restitution = (s.p.v[1] - s.p.v[0]).dot(n) / vn;
  out.duration = tEnd - tStart;
  out.slipEnd = slip();
  return out;
}

// Independent reference: the damped Hertz equation in physical units,
// m* δ'' = −F_n(δ, δ'), F_n = k√R* δ^{3/2} + C √(m* 2E*√(R*δ)) δ' (clamped ≥ 0 if asked),
// integrated by GSL odeiv2 (rkf45, different stepper and units from the calibration) in
// small output intervals with linear interpolation of the zero crossing of δ.
struct Reference {
  double restitution, duration;
};
struct RefParams {
  double mStar, k, Estar, Rstar, C;
  bool clamp;
};
int refRhs(double, const double y[], double f[], void* params) {
  const auto* p = static_cast<const RefParams*>(params);
  const double d = y[0] > 0.0 ? y[0] : 0.0;
  double F = p->k * std::pow(d, 1.5) + p->C * std::sqrt(p->mStar * 2.0 * p->Estar * std::sqrt(p->Rstar * d)) * y[1];
  if (p->clamp && F < 0.0) F = 0.0;
  f[0] = y[1];
  f[1] = -F / p->mStar;
  return GSL_SUCCESS;
}
Reference reference(double Estar, double C, bool clamp, double vn, double mStar, double Rstar) {
  RefParams rp{mStar, 4.0 / 3.0 * Estar * std::sqrt(Rstar), Estar, Rstar, C, clamp};
  gsl_odeiv2_system sys{refRhs, nullptr, 2, &rp};
  const double dmax = std::pow(5.0 * mStar * vn * vn / (4.0 * rp.k), 0.4);
  const double tc = hertzTimeConstant() * dmax / vn, h = tc / 20000.0;
  gsl_odeiv2_driver* drv = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rkf45, h * 1e-3, 1e-12, 1e-12);
  double y[2] = {0.0, vn}, t = 0.0;
  double yPrev = 0.0, tPrev = 0.0;
  Reference out{0.0, 0.0};
  for (int it = 1; it < 200000; ++it) {
    yPrev = y[0];
    tPrev = t;
    if (gsl_odeiv2_driver_apply(drv, &t, it * h, y) != GSL_SUCCESS) break;
    if (y[0] <= 0.0) {
      out.duration = tPrev + (t - tPrev) * yPrev / (yPrev - y[0]);
      out.restitution = -y[1] / vn;
      break;
    }
  }
  gsl_odeiv2_driver_free(drv);
  return out;
}

TEST(DemContact, HertzTimeConstantIsTwoPointNineFourThreeTwo) {
  std::printf("Hertz contact-time constant 2(2/5)B(2/5,1/2) = %.6f\n", hertzTimeConstant());
  EXPECT_NEAR(hertzTimeConstant(), 2.9432, 1e-4);
  // The calibration's own integrator at C = 0: τ_c = 2.9432 (5/4)^{2/5}, e = 1.
  const auto imp = NormalDamping::dimensionlessImpact(0.0, TensileMode::Keep);
  std::printf("dimensionless undamped impact: e = %.12f, tau_c = %.10f (analytic %.10f)\n", imp.restitution,
              imp.duration, hertzTimeConstant() * std::pow(1.25, 0.4));
  EXPECT_NEAR(imp.restitution, 1.0, 1e-9);
  EXPECT_NEAR(imp.duration, hertzTimeConstant() * std::pow(1.25, 0.4), 1e-8);
}

TEST(DemContact, ElasticHeadOnContactDuration) {
  const auto params = HertzMindlinContact::Params::fromMaterial(kMaterial, 1.0, 0.5);
  const double vn = 0.1, r = 0.5, m = 4.0 / 3.0 * kPi * r * r * r, mStar = 0.5 * m, Rstar = 0.25;
  const double k = 4.0 / 3.0 * params.normal.effectiveYoungs * std::sqrt(Rstar);
  const double dmax = std::pow(5.0 * mStar * vn * vn / (4.0 * k), 0.4);
  const double tc = 2.9432 * dmax / vn;
  for (int steps : {200, 1000}) {
    const Impact imp = collide(params, vn, 0.0, steps);
    std::printf("e = 1, dt = t_c/%d: restitution %.6f, duration %.6e (analytic %.6e, rel %.2e), max overlap %.6e "
                "(analytic %.6e)\n",
                steps, imp.restitution, imp.duration, tc, imp.duration / tc - 1.0, imp.maxOverlap, dmax);
    EXPECT_NEAR(imp.duration / tc, 1.0, 0.01);
    EXPECT_NEAR(imp.restitution, 1.0, 0.01);
    EXPECT_NEAR(imp.maxOverlap / dmax, 1.0, 0.01);
  }
}

TEST(DemContact, DampedHeadOnRestitutionAndDuration) {
  const double vn = 0.1, r = 0.5, m = 4.0 / 3.0 * kPi * r * r * r, mStar = 0.5 * m, Rstar = 0.25;
  for (TensileMode mode : {TensileMode::Keep, TensileMode::Clamp}) {
    for (double e : {0.1, 0.5, 0.9}) {
      const auto params = HertzMindlinContact::Params::fromMaterial(kMaterial, e, 0.5, mode);
      const HertzMindlinContact law(params);
      const Impact imp = collide(params, vn, 0.0, 1000);
      const Reference ref = reference(law.normal().effectiveYoungs(), law.damping().prefactor(),
                                      law.damping().clampsTensile(), vn, mStar, Rstar);
      std::printf("%s e = %.2f: C = %.8f (Tsuji %.8f); DEM e = %.5f (rel %+.2e), duration %.6e; reference ODE e = "
                  "%.6f, duration %.6e (rel %+.2e)\n",
                  mode == TensileMode::Keep ? "keep " : "clamp", e, law.damping().prefactor(),
                  NormalDamping::tsujiPrefactor(e), imp.restitution, imp.restitution / e - 1.0, imp.duration,
                  ref.restitution, ref.duration, imp.duration / ref.duration - 1.0);
      EXPECT_NEAR(imp.restitution / e, 1.0, 0.01);
      EXPECT_NEAR(ref.restitution / e, 1.0, 1e-6);  // the calibration itself, independently integrated
      EXPECT_NEAR(imp.duration / ref.duration, 1.0, 0.01);
      // Velocity independence of e (the reason for the Tsuji form): 10× faster impact.
      const Impact fast = collide(params, 10.0 * vn, 0.0, 400);
      EXPECT_NEAR(fast.restitution / e, 1.0, 0.01) << "v0 = " << 10 * vn;
    }
  }
}

TEST(DemContact, TsujiFormReturnsEOnlyWhenTensileForcesAreKept) {
  // docs/model.md §3: the LIGGGHTS/Tsuji coefficient C = −2√(5/6) ln e/√(ln²e + π²) gives the
  // requested e for a Hertz contact when tensile forces are kept, not when clamped. Checked
  // with the test's own physical-units integration (not the calibration's).
  const double Estar = kMaterial.effectiveYoungs(), r = 0.5, m = 4.0 / 3.0 * kPi * r * r * r;
  for (double e : {0.1, 0.3, 0.5, 0.9}) {
    const double C = NormalDamping::tsujiPrefactor(e);
    const Reference keep = reference(Estar, C, false, 0.1, 0.5 * m, 0.5 * r);
    const Reference clamp = reference(Estar, C, true, 0.1, 0.5 * m, 0.5 * r);
    std::printf("Tsuji C for e = %.2f: keep gives e = %.8f, clamp gives e = %.6f\n", e, keep.restitution,
                clamp.restitution);
    EXPECT_NEAR(keep.restitution, e, 1e-6);
    EXPECT_GT(clamp.restitution, e + 1e-3);  // clamping removes the end-of-contact pull: e rises
  }
}

// The normal force of the Coulomb limit (coulomb-normal) and the sliding statistic
// |F_t| ≥ (1 − 1e-6) μp |F_n|, on one contact with a tangential slip and a normal velocity
// that makes the damped force compressive (approach) or tensile (separation).
TEST(DemContact, CoulombNormalPositiveOrAbsoluteAndTheSlidingStatistic) {
  ContactGeometry g;
  g.touching = true;
  g.normal = Vec3::UnitX();
  g.overlap = 1e-3;
  g.armI = Vec3(0.5, 0, 0);
  g.armJ = Vec3(-0.5, 0, 0);
  g.effectiveRadius = 0.25;
  const double mu = 0.5, mStar = 0.26, dt = 1e-4;
  ContactInputs in{kMaterial, 0.1, mu};
  const HertzMindlinContact positive(HertzMindlinContact::Params::from(in));
  in.coulomb = CoulombNormal::Absolute;
  const HertzMindlinContact absolute(HertzMindlinContact::Params::from(in));
  for (const double vn : {-0.05, 2.0}) {  // approaching: F_n > 0; separating fast: F_n < 0 (damping)
    const Vec3 vRel(vn, 3.0, 0.0);
    Vec3 sp(0.0, 0.05, 0.0), sa = sp;  // a loaded spring: k_t |ξ| exceeds μ |F_n|
    const ContactForce p = positive.compute(g, vRel, Vec3::Zero(), Vec3::Zero(), mStar, sp, dt);
    const ContactForce a = absolute.compute(g, vRel, Vec3::Zero(), Vec3::Zero(), mStar, sa, dt);
    const double ftP = (p.forceJ - p.normalForce * g.normal).norm(), ftA = (a.forceJ - a.normalForce * g.normal).norm();
    EXPECT_EQ(p.normalForce, a.normalForce);
    if (vn < 0) {
      ASSERT_GT(p.normalForce, 0.0);
      EXPECT_NEAR(ftP, mu * p.normalForce, 1e-12 * p.normalForce);
      EXPECT_EQ(ftP, ftA);
      EXPECT_TRUE(p.sliding);
      EXPECT_TRUE(a.sliding);
    } else {
      ASSERT_LT(p.normalForce, 0.0);
      EXPECT_EQ(ftP, 0.0);  // no friction while tensile
      EXPECT_FALSE(p.sliding);  // |F_t| = 0 < μ |F_n|
      EXPECT_NEAR(ftA, mu * std::abs(a.normalForce), 1e-12 * std::abs(a.normalForce));
      EXPECT_TRUE(a.sliding);
    }
  }
  // a small slip sticks: F_t = −k_t ξ below the limit, not sliding
  Vec3 s = Vec3::Zero();
  const ContactForce stick = positive.compute(g, Vec3(-0.05, 1e-3, 0.0), Vec3::Zero(), Vec3::Zero(), mStar, s, dt);
  EXPECT_FALSE(stick.sliding);
  EXPECT_NEAR((stick.forceJ - stick.normalForce * g.normal).norm(), stick.tangentialStiffness * s.norm(), 1e-12);
}

TEST(DemContact, ObliqueGrossSlidingIsExactCoulomb) {
  // Every sliding step is at the Coulomb limit: Σ|F_t| = μ ΣF_n over those steps to
  // round-off. In gross sliding throughout (undamped, e = 1, ψ = w₀/(μ v_n) > ψ_c) the
  // contact-point slip of two equal free solid spheres changes by exactly
  // (1 + mR²/I) μ J_n (1/m_i + 1/m_j) = (7/2) μ (1 + e) v_n. With damping (e < 1) the first
  // instants always stick (the damping force makes μF_n/k_t ∝ δ^{-1/4} diverge at touch), so
  // there the formula is approached only for ψ ≫ ψ_c. The normal speed is small so that the
  // line of centres turns by only ~1e-3 rad during the contact (the formula assumes fixed n).
  // In TensileMode::Keep with e < 1 the normal force turns attractive near separation while
  // the Coulomb limit uses max(F_n, 0), so μ × (normal impulse) is not the tangential
  // impulse there: only the per-step identity is tested for that case (tolerance < 0). Those
  // tensile steps have F_t = 0 < μ|F_n| and do not count as sliding (|F_t| ≥ (1 − 1e-6) μ|F_n|):
  // every other step slides.
  const double vn = 1e-3, mu = 0.3;
  struct Case {
    double e;
    TensileMode mode;
    double psi;
    double tolerance;
  };
  for (const Case c : {Case{1.0, TensileMode::Keep, 10.0, 0.01}, Case{0.5, TensileMode::Clamp, 30.0, 0.01},
                       Case{0.5, TensileMode::Keep, 30.0, -1.0}}) {
    const auto params = HertzMindlinContact::Params::fromMaterial(kMaterial, c.e, mu, c.mode);
    const Impact imp = collide(params, vn, c.psi * mu * vn, 1000);
    const double dSlip = imp.slipStart.norm() - imp.slipEnd.y();
    const double analytic = 3.5 * mu * (1.0 + c.e) * vn;
    std::printf("e = %.1f %s psi = %.0f: sliding steps %d / %d, sliding sum|Ft|/(mu sumFn) - 1 = %.2e, slip change "
                "%.6e (analytic %.6e, rel %+.2e), |dL|/L %.1e, |dP|/P %.1e\n",
                c.e, c.mode == TensileMode::Keep ? "keep" : "clamp", c.psi, imp.slidingSteps, imp.contactSteps,
                imp.sumFtSliding / (mu * imp.sumFnSliding) - 1.0, dSlip, analytic, dSlip / analytic - 1.0,
                imp.maxAngularMomentumError, imp.maxMomentumError);
    if (c.e == 1.0) {
      EXPECT_EQ(imp.slidingSteps, imp.contactSteps);
    }
    EXPECT_GT(imp.slidingSteps + imp.tensileSteps, 0.95 * imp.contactSteps);
    if (c.mode == TensileMode::Clamp || c.e == 1.0) {
      EXPECT_EQ(imp.tensileSteps, 0);
    }
    EXPECT_NEAR(imp.sumFtSliding / (mu * imp.sumFnSliding), 1.0, 1e-12);
    if (c.tolerance > 0.0) {
      EXPECT_NEAR(dSlip / analytic, 1.0, c.tolerance);
    }
    EXPECT_LT(imp.maxAngularMomentumError, 1e-13);
    EXPECT_LT(imp.maxMomentumError, 1e-13);
  }
}

TEST(DemContact, ObliqueStickSlipTransitionAtAnalyticIncidence) {
  // e = 1, undamped. While sliding the spring sits at ξ = μF_n/k_t = (2μ/(3K)) δ with
  // K = k_t/S_n = 4G*/E* = 2(1 − ν)/(2 − ν); the contact keeps sliding while the slip rate w
  // exceeds dξ/dt = (2μ/(3K)) δ'. With gross sliding w = w₀ − (7/2)μ(v_n − δ'), the margin
  // is smallest at separation (δ' = −v_n), so sliding persists throughout iff
  //   ψ = w₀/(μ v_n) ≥ ψ_c = 7 − 2/(3K)   (= 6.1905 for ν = 0.3),
  // and a contact sticks from the first instant iff ψ < 2/(3K) (initial k_t ξ < μ F_n).
  const double vn = 1e-3, mu = 0.3, nu = kMaterial.poissonRatio;
  const double K = 2.0 * (1.0 - nu) / (2.0 - nu);
  const double psiC = 7.0 - 2.0 / (3.0 * K);
  const auto params = HertzMindlinContact::Params::fromMaterial(kMaterial, 1.0, mu);
  const HertzMindlinContact law(params);
  EXPECT_NEAR(params.tangential.effectiveShear * 4.0 / params.normal.effectiveYoungs, K, 1e-14);
  auto gross = [&](double psi) {
    const Impact imp = collide(params, vn, psi * mu * vn, 1000);
    return imp.slidingSteps == imp.contactSteps;
  };
  double lo = 4.0, hi = 8.0;
  ASSERT_FALSE(gross(lo));
  ASSERT_TRUE(gross(hi));
  for (int it = 0; it < 14; ++it) {
    const double mid = 0.5 * (lo + hi);
    (gross(mid) ? hi : lo) = mid;
  }
  std::printf("gross-sliding threshold: measured psi = %.4f, analytic psi_c = 7 - 2/(3K) = %.4f (rel %+.2e)\n",
              0.5 * (lo + hi), psiC, 0.5 * (lo + hi) / psiC - 1.0);
  EXPECT_NEAR(0.5 * (lo + hi) / psiC, 1.0, 0.01);
  // Below ψ_c the tangential impulse falls short of μ J_n; far below, the contact mostly sticks.
  const Impact below = collide(params, vn, 0.9 * psiC * mu * vn, 1000);
  EXPECT_LT(below.sumFt / (mu * below.sumFn), 1.0 - 1e-6);
  const double psiStick = 0.5 * 2.0 / (3.0 * K);
  const Impact stick = collide(params, vn, psiStick * mu * vn, 1000);
  std::printf("psi = %.3f: sliding steps %d / %d, tangential impulse / (mu J_n) = %.4f; psi = %.3f: %.6f\n",
              psiStick, stick.slidingSteps, stick.contactSteps, stick.sumFt / (mu * stick.sumFn), 0.9 * psiC,
              below.sumFt / (mu * below.sumFn));
  EXPECT_LT(stick.slidingSteps, stick.contactSteps / 2);
  EXPECT_LT(stick.maxAngularMomentumError, 1e-13);
}

TEST(DemContact, SphereGeometryConventions) {
  ContactGeometry g;
  const Vec3 d(0.3, 0.4, 0.0);  // |d| = 0.5
  ASSERT_TRUE(SphereContact::fromSeparation(d, 0.4, 0.2, g));
  EXPECT_NEAR(g.overlap, 0.1, 1e-15);
  EXPECT_NEAR((g.normal - Vec3(0.6, 0.8, 0.0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR(g.effectiveRadius, 0.08 / 0.6, 1e-15);
  EXPECT_NEAR((g.armI - g.armJ - d).norm(), 0.0, 1e-15);  // same contact point
  EXPECT_NEAR(g.armI.norm(), 0.4 - 0.05, 1e-15);
  EXPECT_FALSE(SphereContact::fromSeparation(Vec3(0.61, 0.0, 0.0), 0.4, 0.2, g));
}

TEST(DemContact, HistoryCreatedErasedAndCarriedOverByKey) {
  const auto params = HertzMindlinContact::Params::fromMaterial(kMaterial, 0.5, 0.5);
  ContactForceLoop loop(params);
  Particles p;
  p.resize(4);
  p.id = {10, 11, 12, 13};
  for (std::size_t a = 0; a < 4; ++a) {
    p.radius[a] = 0.5;
    p.mass[a] = 0.5;
    p.inertia[a] = Vec3::Constant(0.05);
  }
  // 0–1 touching and sliding past each other, 2–3 apart.
  p.x = {Vec3(5, 5, 5), Vec3(5.99, 5, 5), Vec3(5, 8, 5), Vec3(6.5, 8, 5)};
  p.v[1] = Vec3(0, 0.01, 0);
  LeesEdwardsBox box(Vec3(20, 20, 20), 0.0);
  std::vector<std::uint32_t> off{0, 2, 2, 3, 3}, nb{1, 2, 3};  // pairs (0,1), (0,2), (2,3)
  const double dt = 1e-4;
  loop.compute(p, box, PairListView::of(off, nb, 1), dt);
  EXPECT_EQ(loop.history().activeCount(), 1u);
  EXPECT_TRUE(loop.history().active(0));
  loop.compute(p, box, PairListView::of(off, nb, 1), dt);
  const Vec3 spring = loop.history().state(0).spring;
  EXPECT_GT(spring.y(), 0.0);  // j = 1 moved +y relative to i = 0
  // Rebuild: the grains are re-ordered (0 ↔ 1 swapped in the arrays) and the list changes.
  std::swap(p.x[0], p.x[1]);
  std::swap(p.v[0], p.v[1]);
  std::swap(p.id[0], p.id[1]);
  std::vector<std::uint32_t> off2{0, 1, 1, 2, 2}, nb2{1, 3};  // pairs (0,1) = ids (11,10), (2,3)
  loop.history().bind(p, PairListView::of(off2, nb2, 2));
  ASSERT_EQ(loop.history().activeCount(), 1u);
  EXPECT_TRUE(loop.history().active(0));
  EXPECT_NEAR((loop.history().state(0).spring + spring).norm(), 0.0, 1e-300);  // same spring, seen from the other grain
  const auto ex = loop.history().entries();
  ASSERT_EQ(ex.size(), 1u);
  EXPECT_EQ(ex[0].idI, 10u);
  EXPECT_EQ(ex[0].idJ, 11u);
  EXPECT_EQ(ex[0].state.spring, spring);
  // Separation erases the entry.
  p.x[1] = Vec3(4.0, 5, 5);
  loop.compute(p, box, PairListView::of(off2, nb2, 2), dt);
  EXPECT_EQ(loop.history().activeCount(), 0u);
  EXPECT_TRUE(loop.history().entries().empty());
  // Import (checkpoint): the entry reappears on the pair's slot at the next bind.
  ContactHistory h;
  h.insert({11, 10, ContactState{Vec3(0, -1, 0)}, true, ContactWarmStart{}, 0});
  h.bind(p, PairListView::of(off, nb, 5));
  ASSERT_TRUE(h.active(0));  // list (0,1) = ids (11, 10): spring of id 10 relative to 11
  EXPECT_EQ(h.state(0).spring, Vec3(0, -1, 0));
  EXPECT_EQ(h.entries()[0].state.spring, Vec3(0, 1, 0));
}

TEST(DemContact, BadParametersAreParameterErrors) {
  using granlc::ParameterError;
  EXPECT_THROW(NormalDamping({0.0, TensileMode::Keep}), ParameterError);
  EXPECT_THROW(NormalDamping({1.5, TensileMode::Clamp}), ParameterError);
  EXPECT_THROW(NormalDamping({std::nan(""), TensileMode::Clamp}), ParameterError);
  EXPECT_THROW(HertzMindlinContact::Params::fromMaterial(kMaterial, 0.5, -0.1), ParameterError);
  EXPECT_THROW(HertzMindlinContact::Params::fromMaterial(kMaterial, 0.5, 100.5), ParameterError);
  EXPECT_THROW(MaterialParams::fromKappa(1000.0), ParameterError);
  EXPECT_THROW(MaterialParams(1e5, 0.5), ParameterError);
  try {
    NormalDamping({2.0, TensileMode::Keep});
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.name(), "restitution");
    std::printf("message: %s\n", e.what());
  }
  // Very small e stays achievable (close to critical damping) and is calibrated.
  const NormalDamping tiny({0.01, TensileMode::Keep});
  EXPECT_NEAR(NormalDamping::dimensionlessImpact(tiny.prefactor(), TensileMode::Keep).restitution, 0.01, 1e-9);
}

}  // namespace
