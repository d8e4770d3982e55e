// ShapeContact (common-normal penetration depth, midway-point start) and ShapePrefilter
// against independent computations:
//  * a brute-force common normal: δ = min_n h_A(n) + h_B(−n) − n·d with each support
//    function h(n) = max over the surface of n·X found by a GSL Nelder–Mead search over the
//    surface (points X(e) = e (F(e) + 1)^{−1/n1} of the test's own shape function), and the
//    outer minimum over n by Nelder–Mead, started from a brute-force midway point (the dual
//    of min_X max(F_I, F_J): bisection on λ of F_I − F_J at X(λ) = argmin λF_I + (1 − λ)F_J,
//    each by GSL BFGS with finite-difference gradients) — no code of dem/ is used;
//  * the sphere formulas; exchange symmetry; warm-start iteration counts; prefilter safety.
#include <gtest/gtest.h>
#include <gsl/gsl_multimin.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "core/Error.hpp"
#include "dem/shape/ShapeContact.hpp"
#include "dem/shape/ShapePrefilter.hpp"
#include "dem/shape/Superellipsoid.hpp"

namespace {

using namespace granlc::dem;

// ------------------------------------------------------------------------------------------
// independent reference geometry
struct RefShape {
  double a, c, n1, n2;
  Mat3 R;  // body → lab
  Vec3 x;  // centre
  double F(const Vec3& Xlab) const {
    const Vec3 X = R.transpose() * (Xlab - x);
    return std::pow((std::pow(std::abs(X.x()), n2) + std::pow(std::abs(X.y()), n2)) / std::pow(a, n2),
                    n1 / n2) +
           std::pow(std::abs(X.z() / c), n1) - 1.0;
  }
  // surface point (body frame) in the direction of the unit vector e (F + 1 is homogeneous
  // of degree n1)
  Vec3 surfaceBody(const Vec3& e) const {
    const double f = std::pow((std::pow(std::abs(e.x()), n2) + std::pow(std::abs(e.y()), n2)) / std::pow(a, n2),
                              n1 / n2) +
                     std::pow(std::abs(e.z() / c), n1);
    return e * std::pow(f, -1.0 / n1);
  }
  Vec3 grad(const Vec3& X) const {  // central differences
    const double h = 1e-7 * a;
    Vec3 g;
    for (int i = 0; i < 3; ++i) {
      Vec3 e = Vec3::Zero();
      e[i] = h;
      g[i] = (F(X + e) - F(X - e)) / (2 * h);
    }
    return g;
  }
};

RefShape refOf(const Superellipsoid& s, const Quat& q, const Vec3& x) {
  return {s.a(), s.c(), s.n1(), s.n2(), q.toRotationMatrix(), x};
}

// Nelder–Mead (GSL nmsimplex2) on a 2D tangent-plane parametrisation around the unit
// vector e0: u ↦ f(normalize(e0 + u1 t1 + u2 t2)); returns the best unit vector.
template <class Fn>
Vec3 simplexOnSphere(Fn f, const Vec3& e0, double initialStep, double sizeTol, double* best) {
  const Vec3 t1 = e0.unitOrthogonal(), t2 = e0.cross(t1);
  struct Ctx {
    Fn* f;
    Vec3 e0, t1, t2;
  } ctx{&f, e0, t1, t2};
  gsl_multimin_function fn;
  fn.n = 2;
  fn.params = &ctx;
  fn.f = [](const gsl_vector* v, void* p) {
    const auto* c = static_cast<const Ctx*>(p);
    const Vec3 e = (c->e0 + gsl_vector_get(v, 0) * c->t1 + gsl_vector_get(v, 1) * c->t2).normalized();
    return (*c->f)(e);
  };
  gsl_vector* x = gsl_vector_calloc(2);
  gsl_vector* st = gsl_vector_alloc(2);
  gsl_vector_set_all(st, initialStep);
  gsl_multimin_fminimizer* m = gsl_multimin_fminimizer_alloc(gsl_multimin_fminimizer_nmsimplex2, 2);
  gsl_multimin_fminimizer_set(m, &fn, x, st);
  for (int it = 0; it < 2000; ++it) {
    if (gsl_multimin_fminimizer_iterate(m)) break;
    if (gsl_multimin_test_size(gsl_multimin_fminimizer_size(m), sizeTol) == GSL_SUCCESS) break;
  }
  const Vec3 e = (e0 + gsl_vector_get(m->x, 0) * t1 + gsl_vector_get(m->x, 1) * t2).normalized();
  if (best) *best = m->fval;
  gsl_multimin_fminimizer_free(m);
  gsl_vector_free(x);
  gsl_vector_free(st);
  return e;
}

// h(n) = max over the surface of n·(X − x) (lab frame n), by Nelder–Mead over the surface
// directions, started from *start (updated to the maximiser); from a coarse scan of
// directions when *start is zero
double refSupport(const RefShape& S, const Vec3& nLab, Vec3* start) {
  const Vec3 n = S.R.transpose() * nLab;
  if (start->squaredNorm() == 0.0) {
    double best = -1e300;
    for (int i = 0; i < 12; ++i) {  // coarse scan on a latitude–longitude grid
      const double th = M_PI * (i + 0.5) / 12;
      for (int j = 0; j < 24; ++j) {
        const double ph = 2 * M_PI * j / 24;
        const Vec3 e(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
        const double v = n.dot(S.surfaceBody(e));
        if (v > best) best = v, *start = e;
      }
    }
  }
  // Nelder–Mead can stagnate on the nearly flat faces of rods: restarted from its result
  // with a fresh simplex until a restart no longer improves
  double fmin = 0;
  const auto f = [&](const Vec3& e) { return -n.dot(S.surfaceBody(e)); };
  *start = simplexOnSphere(f, *start, 0.02, 1e-9, &fmin);
  for (int restart = 0; restart < 10; ++restart) {
    double again = 0;
    const Vec3 e = simplexOnSphere(f, *start, 0.01, 1e-9, &again);
    if (!(again < fmin - 1e-15)) break;
    fmin = again;
    *start = e;
  }
  return -fmin;
}

struct DualParams {
  const RefShape* A;
  const RefShape* B;
  double lambda;
};

double dualF(const gsl_vector* v, void* p) {
  const auto* d = static_cast<const DualParams*>(p);
  const Vec3 X(gsl_vector_get(v, 0), gsl_vector_get(v, 1), gsl_vector_get(v, 2));
  return d->lambda * d->A->F(X) + (1 - d->lambda) * d->B->F(X);
}
void dualDf(const gsl_vector* v, void* p, gsl_vector* g) {
  const auto* d = static_cast<const DualParams*>(p);
  const Vec3 X(gsl_vector_get(v, 0), gsl_vector_get(v, 1), gsl_vector_get(v, 2));
  const Vec3 G = d->lambda * d->A->grad(X) + (1 - d->lambda) * d->B->grad(X);
  for (int i = 0; i < 3; ++i) gsl_vector_set(g, static_cast<size_t>(i), G[i]);
}
void dualFdf(const gsl_vector* v, void* p, double* f, gsl_vector* g) {
  *f = dualF(v, p);
  dualDf(v, p, g);
}

// argmin_X λF_A + (1 − λ)F_B from X0 (BFGS)
Vec3 innerMin(const RefShape& A, const RefShape& B, double lambda, const Vec3& X0) {
  DualParams par{&A, &B, lambda};
  gsl_multimin_function_fdf fn;
  fn.n = 3;
  fn.f = dualF;
  fn.df = dualDf;
  fn.fdf = dualFdf;
  fn.params = &par;
  gsl_vector* x = gsl_vector_alloc(3);
  for (int i = 0; i < 3; ++i) gsl_vector_set(x, static_cast<size_t>(i), X0[i]);
  gsl_multimin_fdfminimizer* m =
      gsl_multimin_fdfminimizer_alloc(gsl_multimin_fdfminimizer_vector_bfgs2, 3);
  gsl_multimin_fdfminimizer_set(m, &fn, x, 0.01 * A.a, 0.1);
  for (int it = 0; it < 500; ++it) {
    if (gsl_multimin_fdfminimizer_iterate(m)) break;
    if (gsl_multimin_test_gradient(m->gradient, 1e-11) == GSL_SUCCESS) break;
  }
  const Vec3 X(gsl_vector_get(m->x, 0), gsl_vector_get(m->x, 1), gsl_vector_get(m->x, 2));
  gsl_multimin_fdfminimizer_free(m);
  gsl_vector_free(x);
  return X;
}

struct RefContact {
  Vec3 X, n;
  double overlap;
};

RefContact bruteForce(const RefShape& A, const RefShape& B) {
  double lo = 1e-9, hi = 1 - 1e-9;
  Vec3 X = 0.5 * (A.x + B.x);
  for (int it = 0; it < 48; ++it) {
    const double lam = 0.5 * (lo + hi);
    X = innerMin(A, B, lam, X);
    (A.F(X) - B.F(X) > 0 ? lo : hi) = lam;  // F_A − F_B decreases with λ
  }
  RefContact r;
  r.X = X;
  const Vec3 n0 = A.grad(X).normalized();  // the midway normal: the start of the outer search
  const Vec3 d = B.x - A.x;
  double phi = 0;
  Vec3 startA = Vec3::Zero(), startB = Vec3::Zero();
  r.n = simplexOnSphere(
      [&](const Vec3& n) { return refSupport(A, n, &startA) + refSupport(B, -n, &startB) - n.dot(d); },
      n0, 0.01, 1e-8, &phi);
  r.overlap = phi;
  return r;
}

// ------------------------------------------------------------------------------------------
Vec3 randomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  return Vec3(g(rng), g(rng), g(rng)).normalized();
}
Quat randomQuat(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  return Quat(g(rng), g(rng), g(rng), g(rng)).normalized();
}

struct Pair {
  Superellipsoid A, B;
  Quat qA, qB;
  Vec3 d;
};

struct ShapeClass {
  const char* name;
  double alpha, n1;
};
const std::array<ShapeClass, 7> kClasses{{{"spheroid", 1.5, 2.0},
                                          {"spheroid", 3.0, 2.0},
                                          {"spheroid", 5.0, 2.0},
                                          {"spheroid", 7.0, 2.0},
                                          {"rod", 2.0, 5.0},
                                          {"rod", 3.3, 5.0},
                                          {"rod", 5.0, 5.0}}};

Superellipsoid makeShape(const ShapeClass& k, double size) {
  return Superellipsoid(1.0, k.alpha, k.n1, 2.0).withVolumeEquivalentDiameter(size);
}

// A random pair of one class at overlap ≈ target (bisection of the distance along a random
// direction, with the code's detection); counts the detection failures met on the way.
Pair makePair(const ShapeClass& k, std::mt19937_64& rng, const ShapeContact& sc, double target,
              long& failures, long& detections) {
  std::uniform_real_distribution<double> size(0.8, 1.2);
  Pair p{makeShape(k, size(rng)), makeShape(k, size(rng)), randomQuat(rng), randomQuat(rng),
         Vec3::Zero()};
  const Vec3 e = randomUnit(rng);
  const double rA = p.A.radialExtent(p.qA.conjugate() * e);
  const double rB = p.B.radialExtent(p.qB.conjugate() * (-e));
  double lo = 0.9 * (rA + rB), hi = p.A.boundingRadius() + p.B.boundingRadius();
  for (int it = 0; it < 45; ++it) {
    const double t = 0.5 * (lo + hi);
    const auto res = sc.detect(p.A, p.qA, p.B, p.qB, t * e);
    ++detections;
    if (isFailure(res.status)) {
      ++failures;
      std::printf("FAILURE during pair generation: %s alpha=%g t=%g status=%d\n", k.name, k.alpha,
                  t, static_cast<int>(res.status));
    }
    const double delta = res.status == ShapeContactStatus::Prefiltered ? -1.0 : res.separation;
    (delta > target ? lo : hi) = t;
  }
  p.d = lo * e;
  return p;
}

// ------------------------------------------------------------------------------------------
TEST(ShapeContact, SphereLimitReproducesSphereFormula) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> ur(0.3, 0.7), uf(0.0, 1.0);
  const ShapeContact sc;
  double maxDelta = 0, maxN = 0, maxR = 0, maxArm = 0;
  for (int k = 0; k < 10000; ++k) {
    const double r1 = ur(rng), r2 = ur(rng);
    const Vec3 e = randomUnit(rng);
    const double dist = (r1 + r2) * (1.0 - 0.05 * uf(rng));
    const Vec3 d = dist * e;
    const auto res = sc.detect(Superellipsoid::sphere(r1), randomQuat(rng),
                               Superellipsoid::sphere(r2), randomQuat(rng), d);
    ASSERT_EQ(res.status, ShapeContactStatus::Touching);
    maxDelta = std::max(maxDelta, std::abs(res.geometry.overlap - (r1 + r2 - dist)));
    maxN = std::max(maxN, (res.geometry.normal - e).norm());
    maxR = std::max(maxR, std::abs(res.geometry.effectiveRadius - r1 * r2 / (r1 + r2)));
    // contact point: the middle of the overlap segment, SphereContact's (r_i − δ/2) n
    maxArm = std::max(maxArm, (res.geometry.armI - e * (r1 - 0.5 * (r1 + r2 - dist))).norm());
  }
  std::printf("sphere limit, 10^4 pairs: max |delta - (r1+r2-|d|)| = %.2e, max |n - d/|d|| = %.2e, "
              "max |R* - r1r2/(r1+r2)| = %.2e, max |arm - (r1 - delta/2) n| = %.2e\n",
              maxDelta, maxN, maxR, maxArm);
  EXPECT_LT(maxDelta, 1e-12);
  EXPECT_LT(maxN, 1e-12);
  EXPECT_LT(maxR, 1e-12);
  EXPECT_LT(maxArm, 1e-12);
}

// 10^4 random overlapping pairs (all classes): symmetry under exchange and no failures;
// a subset (all with GRANLC_FULL_BRUTE_FORCE=1) against the brute force, with the default
// Newton tolerance τ = 1e-7 (what runs use). Exchange symmetry is checked twice: at τ to the
// bounds τ allows (normals 10 τ, δ 1e-3 relative, a tenth of the accuracy asked; measured
// 1.1 τ and 3e-5, the rods' flat flanks), and at τ = 1e-11 to round-off level (normals
// 1e-9, δ 1e-6), which shows the two orderings solve the same problem.
TEST(ShapeContact, RandomPairsAgainstBruteForceAndSymmetric) {
  std::mt19937_64 rng(2024);
  const ShapeContact sc;
  ShapeContactOptions strictOptions;
  strictOptions.tolerance = 1e-11;
  const ShapeContact strict(strictOptions);
  const double tau = sc.options().tolerance;
  double strictSymN = 0, strictSymD = 0;
  const int perClass = 1430;  // 7 classes → 10010 pairs
  // the brute force costs ≈ 0.15 s per pair: 30 per class in CI, all 10^4 with
  // GRANLC_FULL_BRUTE_FORCE=1 (docs/shapes.md gives that run's figures)
  const bool full = std::getenv("GRANLC_FULL_BRUTE_FORCE") != nullptr;
  const int bfPerClass = full ? perClass : 30;
  long failures = 0, detections = 0, bfCount = 0;
  double worstSymN = 0, worstSymD = 0;
  for (const auto& k : kClasses) {
    double worstRel = 0, worstAng = 0, sumRel = 0;
    int nbf = 0;
    for (int m = 0; m < perClass; ++m) {
      const double target = 1e-3 * std::exp(std::uniform_real_distribution<double>(-0.7, 0.7)(rng));
      const Pair p = makePair(k, rng, sc, target, failures, detections);
      const auto ab = sc.detect(p.A, p.qA, p.B, p.qB, p.d);
      const auto ba = sc.detect(p.B, p.qB, p.A, p.qA, -p.d);
      detections += 2;
      failures += isFailure(ab.status) + isFailure(ba.status);
      ASSERT_EQ(ab.status, ShapeContactStatus::Touching) << k.name << " " << k.alpha;
      ASSERT_EQ(ba.status, ShapeContactStatus::Touching);
      worstSymN = std::max(worstSymN, (ab.geometry.normal + ba.geometry.normal).norm());
      worstSymD = std::max(worstSymD, std::abs(ab.geometry.overlap - ba.geometry.overlap) /
                                          ab.geometry.overlap);
      {
        const auto sab = strict.detect(p.A, p.qA, p.B, p.qB, p.d);
        const auto sba = strict.detect(p.B, p.qB, p.A, p.qA, -p.d);
        failures += isFailure(sab.status) + isFailure(sba.status);
        strictSymN = std::max(strictSymN, (sab.geometry.normal + sba.geometry.normal).norm());
        strictSymD = std::max(strictSymD, std::abs(sab.geometry.overlap - sba.geometry.overlap) / sab.geometry.overlap);
        EXPECT_LT((sab.geometry.armI - sba.geometry.armJ).norm(), 1e-8);  // the bound before the default changed
      }
      // same contact point (midway) from both sides, to the lateral offset the Newton
      // tolerance τ allows (10 τ; measured ≤ 0.7 τ at τ = 1e-7)
      EXPECT_LT((ab.geometry.armI - (ba.geometry.armJ)).norm(), 10.0 * sc.options().tolerance);
      if (m < bfPerClass) {  // against the brute force
        const RefShape A = refOf(p.A, p.qA, Vec3::Zero()), B = refOf(p.B, p.qB, p.d);
        const RefContact ref = bruteForce(A, B);
        const double rel = std::abs(ab.geometry.overlap - ref.overlap) / ref.overlap;
        const double ang = std::acos(std::min(1.0, ab.geometry.normal.dot(ref.n)));
        worstRel = std::max(worstRel, rel);
        worstAng = std::max(worstAng, ang);
        sumRel += rel;
        ++nbf;
      }
    }
    bfCount += nbf;
    std::printf("%-8s alpha=%-4g: %d pairs, %d vs brute force: overlap rel. error max %.2e "
                "(mean %.2e), normal angle max %.2e rad\n",
                k.name, k.alpha, perClass, nbf, worstRel, sumRel / nbf, worstAng);
    EXPECT_LT(worstRel, 0.01);
    EXPECT_LT(worstAng, 1e-3);
  }
  std::printf("exchange symmetry at tau = %.0e: max |n_ij + n_ji| = %.2e, max rel |delta_ij - delta_ji| = %.2e; "
              "at tau = 1e-11: %.2e, %.2e\n",
              tau, worstSymN, worstSymD, strictSymN, strictSymD);
  std::printf("Newton failures: %ld of %ld detections (cold starts at random distances)\n",
              failures, detections);
  EXPECT_LT(worstSymN, 10.0 * tau);
  EXPECT_LT(worstSymD, 1e-3);
  EXPECT_LT(strictSymN, 1e-9);
  EXPECT_LT(strictSymD, 1e-6);
  EXPECT_EQ(failures, 0);
  EXPECT_GE(bfCount, full ? 10000 : 210);
}

// From the previous step's point, small relative motion: ≤ 3 Newton steps, same answer as
// a cold start. Both stop when the lateral offset is below the Newton tolerance τ
// (ShapeContactOptions::tolerance, default 1e-7), so the bounds on their difference are
// multiples of τ: every touching step within 100 τ, the worst within τ — checked at the
// default τ and at τ = 1e-11, where these are the bounds the test had before the default
// changed (measured worst: 1.8e-12 at τ = 1e-11; 2.2e-8 at τ = 1e-7, the rods).
TEST(ShapeContact, WarmStartConvergesInAtMostThreeIterations) {
  // at the default tolerance and at 1e-11 (the bounds scale with it)
  ShapeContactOptions strictOptions;
  strictOptions.tolerance = 1e-11;
  const ShapeContact detectors[2] = {ShapeContact(), ShapeContact(strictOptions)};
  for (const ShapeContact& sc : detectors) {
    SCOPED_TRACE("tolerance " + std::to_string(sc.options().tolerance));
    std::mt19937_64 rng(77);
    const double tau = sc.options().tolerance;
    long failures = 0, detections = 0;
    std::array<long, 8> hist{};
    long coldIt = 0, nCold = 0;
    double worstDiff = 0;
    for (const auto& k : kClasses) {
      int maxIt = 0;
      long over3 = 0, steps = 0, differ = 0;
      double classDiff = 0;
      for (int m = 0; m < 300; ++m) {
        const Pair p = makePair(k, rng, sc, 1e-3, failures, detections);
        auto res = sc.detect(p.A, p.qA, p.B, p.qB, p.d);
        coldIt += res.iterations;
        ++nCold;
        ASSERT_TRUE(res.warm.valid);
        Quat qA = p.qA, qB = p.qB;
        Vec3 d = p.d;
        for (int step = 0; step < 20; ++step) {  // a short trajectory
          qA = (Quat(Eigen::AngleAxisd(1e-3, randomUnit(rng))) * qA).normalized();
          qB = (Quat(Eigen::AngleAxisd(1e-3, randomUnit(rng))) * qB).normalized();
          d += 1e-4 * randomUnit(rng);
          const auto warm = sc.detect(p.A, qA, p.B, qB, d, res.warm);
          const auto cold = sc.detect(p.A, qA, p.B, qB, d);
          detections += 2;
          failures += isFailure(warm.status) + isFailure(cold.status);
          ASSERT_FALSE(warm.coldRestart);
          maxIt = std::max(maxIt, warm.iterations);
          ++steps;
          over3 += warm.iterations > 3;
          ++hist[static_cast<size_t>(std::min(warm.iterations, 7))];
          if (cold.status == ShapeContactStatus::Touching) {  // apart: a cold start only bounds the gap
            const double diff = std::abs(warm.separation - cold.separation);
            classDiff = std::max(classDiff, diff);
            differ += diff > 100.0 * tau;
            worstDiff = std::max(worstDiff, diff);
          }
          res = warm;
        }
      }
      EXPECT_EQ(differ, 0);
      std::printf("%-8s alpha=%-4g: max warm-start iterations %d, %ld of %ld steps need > 3; warm and cold "
                  "start differ (> 100 tau = %.0e) in %ld steps, by up to %.2e\n",
                  k.name, k.alpha, maxIt, over3, steps, 100.0 * tau, differ, classDiff);
      if (k.n1 == 2.0) {
        EXPECT_LE(maxIt, 3);
      } else {
        // rods: the surface-point Newton from the previous normal; near-parallel flanks are
        // flat along the axis (K → 0) and the support points move far for a small change of
        // n, so more steps are needed there (measured: 395, 531, 1163 of 6000 steps need
        // > 3 iterations, at most 10; bounds 25 % and 15)
        EXPECT_LE(over3, steps / 4);
        EXPECT_LE(maxIt, 15);
      }
    }
    std::printf("warm-start iteration histogram (0..7+):");
    for (long h : hist) std::printf(" %ld", h);
    std::printf("\nmean cold-start iterations %.2f; max |delta_warm - delta_cold| (touching) = %.2e; failures %ld "
                "of %ld\n",
                static_cast<double>(coldIt) / static_cast<double>(nCold), worstDiff, failures,
                detections);
    EXPECT_LT(worstDiff, tau);
    EXPECT_EQ(failures, 0);
  }
}

// The prefilter never rejects a touching pair, and the capsule test removes most of the
// bounding-sphere candidates for elongated grains.
// The separating-axis shortcut of warm starts (ShapeContact::detect: φ(n_prev) < 0 proves
// the pair apart without Newton) along trajectories that approach, touch and retreat: at
// every step the warm-started status equals the cold detection's, touching overlaps agree,
// and the shortcut is taken (0 Newton steps) for most separated steps.
TEST(ShapeContact, SeparatingAxisShortcutAgreesWithColdDetection) {
  // at the default tolerance and at 1e-11 (the bounds scale with it)
  ShapeContactOptions strictOptions;
  strictOptions.tolerance = 1e-11;
  const ShapeContact detectors[2] = {ShapeContact(), ShapeContact(strictOptions)};
  for (const ShapeContact& sc : detectors) {
    SCOPED_TRACE("tolerance " + std::to_string(sc.options().tolerance));
    std::mt19937_64 rng(23);
    const double tau = sc.options().tolerance;  // touching overlaps agree within 100 τ (see above)
    long steps = 0, shortcuts = 0, apart = 0, mismatches = 0, touching = 0;
    double worst = 0.0;
    for (const auto& k : kClasses) {
      for (int pair = 0; pair < 20; ++pair) {
        long fails = 0, dets = 0;
        Pair p = makePair(k, rng, sc, 1e-3, fails, dets);
        const Vec3 dir = p.d.normalized();
        const Vec3 d0 = p.d + 0.05 * dir;  // start apart, approach through contact, retreat
        Quat qA = p.qA, qB = p.qB;
        const Vec3 axA = randomUnit(rng), axB = randomUnit(rng);
        ContactWarmStart warm;
        for (int s = 0; s <= 400; ++s) {
          const double t = s <= 200 ? s / 200.0 : (400 - s) / 200.0;
          const Vec3 d = d0 - t * 0.06 * dir;
          qA = (Quat(Eigen::AngleAxisd(2e-4, axA)) * qA).normalized();
          qB = (Quat(Eigen::AngleAxisd(2e-4, axB)) * qB).normalized();
          const auto w = sc.detect(p.A, qA, p.B, qB, d, warm);
          const auto c = sc.detect(p.A, qA, p.B, qB, d);
          ++steps;
          const bool wt = w.status == ShapeContactStatus::Touching, ct = c.status == ShapeContactStatus::Touching;
          mismatches += wt != ct;
          if (wt && ct) {
            ++touching;
            worst = std::max(worst, std::abs(w.separation - c.separation));
          } else if (!ct && w.status != ShapeContactStatus::Prefiltered) {
            ++apart;
            shortcuts += w.status == ShapeContactStatus::Separated && w.iterations == 0 && warm.valid;
          }
          warm = w.status == ShapeContactStatus::Prefiltered ? ContactWarmStart{} : w.warm;
        }
      }
    }
    std::printf("separating-axis shortcut: %ld steps, %ld touching (max overlap difference %.2e), %ld apart past the prefilter, of which "
                "%ld by the shortcut, %ld status mismatches\n",
                steps, touching, worst, apart, shortcuts, mismatches);
    EXPECT_EQ(mismatches, 0);
    EXPECT_GT(touching, 1000);
    EXPECT_LT(worst, 100.0 * tau);
    EXPECT_GT(static_cast<double>(shortcuts), 0.8 * static_cast<double>(apart));
  }
}

TEST(ShapeContact, PrefilterIsSafeAndTight) {
  std::mt19937_64 rng(9);
  ShapeContactOptions noPre;
  noPre.usePrefilter = false;
  const ShapeContact full(noPre);
  for (double alpha : {1.5, 3.0, 7.0}) {
    const Superellipsoid s = Superellipsoid::spheroid(1.0, alpha).withVolumeEquivalentDiameter(1.0);
    long spheres = 0, capsules = 0, touching = 0, rejectedTouching = 0, failures = 0;
    const double box = 2.0 * s.boundingRadius();
    std::uniform_real_distribution<double> u(-box, box);
    for (int m = 0; m < 200000; ++m) {
      const Vec3 d(u(rng), u(rng), u(rng));
      const Quat qA = randomQuat(rng), qB = randomQuat(rng);
      const auto pre = ShapePrefilter::test(s, qA * Vec3::UnitZ(), s, qB * Vec3::UnitZ(), d);
      if (pre == ShapePrefilter::Result::FarBoundingSpheres) continue;
      ++spheres;
      const auto res = full.detect(s, qA, s, qB, d);
      failures += isFailure(res.status);
      const bool t = res.status == ShapeContactStatus::Touching;
      touching += t;
      if (pre == ShapePrefilter::Result::Candidate) {
        ++capsules;
      } else if (t) {
        ++rejectedTouching;
      }
    }
    std::printf("alpha=%g: bounding-sphere candidates %ld, capsule candidates %ld, touching %ld "
                "(sphere/touching %.2f, capsule/touching %.2f), touching rejected %ld, Newton "
                "failures %ld\n",
                alpha, spheres, capsules, touching, double(spheres) / double(touching),
                double(capsules) / double(touching), rejectedTouching, failures);
    EXPECT_EQ(rejectedTouching, 0);
    EXPECT_EQ(failures, 0);
    if (alpha >= 3) {
      EXPECT_LT(capsules, spheres / 2);
    }
  }
}

// The spheroid fast path (SpheroidCommonNormal: lab frame, closed-form radii of curvature)
// against the general body-frame solver of superellipsoids on the same spheroid pairs, at
// τ = 1e-11 so that both converge to round-off: touching, grazing and separated pairs, cold
// and along warm-started trajectories, every radius model. Same status, δ and gap, normal,
// contact point, R* and stored warm normal; the same Newton step counts within one.
TEST(ShapeContact, SpheroidLabFrameSolverEqualsBodyFrameSolver) {
  ShapeContactOptions fast, general;
  fast.tolerance = general.tolerance = 1e-11;
  general.spheroidLabFrame = false;
  std::mt19937_64 rng(31);
  long compared = 0, touching = 0, separated = 0, failures = 0, detections = 0;
  double dDelta = 0, dNormal = 0, dArm = 0, dRadius = 0, dWarm = 0;
  int dIter = 0;
  for (const EffectiveRadiusModel model : {EffectiveRadiusModel::GaussianCurvature,
                                           EffectiveRadiusModel::MeanCurvature,
                                           EffectiveRadiusModel::VolumeEquivalent}) {
    fast.radius = general.radius = model;
    const ShapeContact F(fast), G(general);
    for (const double alpha : {1.0, 1.5, 3.0, 5.0, 7.0}) {
      const ShapeClass k{"spheroid", alpha, 2.0};
      for (int m = 0; m < 60; ++m) {
        const double target = (m % 3 == 0 ? -1e-3 : m % 3 == 1 ? 1e-5 : 1e-2);
        Pair p = makePair(k, rng, G, target, failures, detections);
        ContactWarmStart wf, wg;
        for (int step = 0; step < 15; ++step) {
          const auto a = F.detect(p.A, p.qA, p.B, p.qB, p.d, wf);
          const auto b = G.detect(p.A, p.qA, p.B, p.qB, p.d, wg);
          failures += isFailure(a.status) + isFailure(b.status);
          ASSERT_EQ(a.status, b.status) << "alpha " << alpha << " pair " << m << " step " << step;
          ++compared;
          if (a.status == ShapeContactStatus::Touching) {
            ++touching;
            dDelta = std::max(dDelta, std::abs(a.geometry.overlap - b.geometry.overlap));
            dNormal = std::max(dNormal, (a.geometry.normal - b.geometry.normal).norm());
            dArm = std::max(dArm, (a.geometry.armI - b.geometry.armI).norm() +
                                      (a.geometry.armJ - b.geometry.armJ).norm());
            dRadius = std::max(dRadius, std::abs(a.geometry.effectiveRadius - b.geometry.effectiveRadius) /
                                            b.geometry.effectiveRadius);
            dIter = std::max(dIter, std::abs(a.iterations - b.iterations));
          } else if (a.status == ShapeContactStatus::Separated) {
            ++separated;
            dDelta = std::max(dDelta, std::abs(a.separation - b.separation));
          }
          if (a.warm.valid && b.warm.valid)
            dWarm = std::max(dWarm, (a.warm.normalInBodyI - b.warm.normalInBodyI).norm());
          wf = a.warm;
          wg = b.warm;
          // move on: small rotations and a drift of the centre line through contact
          p.qA = (Quat(Eigen::AngleAxisd(2e-3, randomUnit(rng))) * p.qA).normalized();
          p.qB = (Quat(Eigen::AngleAxisd(2e-3, randomUnit(rng))) * p.qB).normalized();
          p.d += 2e-4 * randomUnit(rng);
        }
      }
    }
  }
  std::printf("lab-frame vs body-frame spheroid solver, %ld detections (%ld touching, %ld separated): "
              "max |d delta| %.2e, |d n| %.2e, |d arms| %.2e, rel |d R*| %.2e, |d warm n| %.2e, "
              "|d Newton steps| %d\n",
              compared, touching, separated, dDelta, dNormal, dArm, dRadius, dWarm, dIter);
  EXPECT_EQ(failures, 0);
  EXPECT_GT(touching, compared / 3);
  EXPECT_GT(separated, compared / 10);
  EXPECT_LT(dDelta, 1e-12);
  EXPECT_LT(dNormal, 1e-9);
  EXPECT_LT(dArm, 1e-9);
  EXPECT_LT(dRadius, 1e-9);
  EXPECT_LT(dWarm, 1e-9);
  EXPECT_LE(dIter, 1);
}

TEST(ShapeContact, SegmentDistance) {
  EXPECT_NEAR(ShapePrefilter::segmentDistance(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, -1, 2),
                                              Vec3(0, 1, 2)),
              2.0, 1e-15);
  EXPECT_NEAR(ShapePrefilter::segmentDistance(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(3, 0, 0),
                                              Vec3(5, 0, 0)),
              2.0, 1e-15);
  EXPECT_NEAR(ShapePrefilter::segmentDistance(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0),
                                              Vec3(1, 1, 0)),
              1.0, 1e-15);  // parallel
  EXPECT_NEAR(ShapePrefilter::segmentDistance(Vec3(0, 0, 0), Vec3(0, 0, 0), Vec3(1, 1, 0),
                                              Vec3(1, 1, 0)),
              std::sqrt(2.0), 1e-15);
}

TEST(ShapeContact, EffectiveRadiusModelsAndCap) {
  // two parallel spheroids side by side: equator against equator, K = 1/c² each
  const double a = 0.3, alpha = 5.0, c = alpha * a;
  const Superellipsoid s = Superellipsoid::spheroid(a, alpha);
  const Quat q = Quat::Identity();
  const Vec3 d(2 * a - 1e-3, 0, 0);
  const auto gauss = ShapeContact().detect(s, q, s, q, d);
  ASSERT_EQ(gauss.status, ShapeContactStatus::Touching);
  EXPECT_NEAR(gauss.geometry.overlap, 1e-3, 1e-14);
  EXPECT_NEAR(gauss.radiusI, c, 1e-9);  // 1/√K = c, at the cap c exactly
  EXPECT_NEAR(gauss.geometry.effectiveRadius, 0.5 * c, 1e-9);
  ShapeContactOptions mo;
  mo.radius = EffectiveRadiusModel::MeanCurvature;
  const auto mean = ShapeContact(mo).detect(s, q, s, q, d);
  // H at the equator = (1/a + a/c²)/2
  EXPECT_NEAR(mean.radiusI, 2.0 / (1.0 / a + a / (c * c)), 1e-6);
  mo.radius = EffectiveRadiusModel::VolumeEquivalent;
  const auto veq = ShapeContact(mo).detect(s, q, s, q, d);
  EXPECT_NEAR(veq.geometry.effectiveRadius, 0.5 * s.volumeEquivalentRadius(), 1e-14);
  // tip against tip: K = c²/a⁴, R = a²/c
  const auto tips = ShapeContact().detect(s, q, s, q, Vec3(0, 0, 2 * c - 1e-4));
  ASSERT_EQ(tips.status, ShapeContactStatus::Touching);
  EXPECT_NEAR(tips.radiusI, a * a / c, 1e-6 * a);
  // rod flank (K → 0 along the axis): capped at max(a, c)
  const Superellipsoid r = Superellipsoid::rod(a, alpha);
  const auto flank = ShapeContact().detect(r, q, r, q, Vec3(2 * a - 1e-3, 0, 0));
  ASSERT_EQ(flank.status, ShapeContactStatus::Touching);
  EXPECT_NEAR(flank.radiusI, c, 1e-12);
  ShapeContactOptions bad;
  bad.radiusCap = 0.0;
  EXPECT_THROW(ShapeContact{bad}, granlc::ParameterError);
}

// The two rules of the curvature cap (dem/shape/RadiusCap.hpp). Spheroids: 1/√K lies in
// [a²/c, c], so granlc's per-grain cap (f · max(a, c) = c at f = 1) and LIGGGHTS's pair cap
// (100 · the volume-equivalent R*) give the same R* on random touching pairs — the cap rule is
// not a difference between the engines for spheroids. Rods: on the flank K → 0; the pair rule
// gives R* = f · R*_v there, the per-grain rule R* = c/2, and under the pair rule R* is
// 1/(√K_i + √K_j) wherever that is below the cap.
TEST(ShapeContact, RadiusCapRulesAgreeOnSpheroidsAndDifferOnRodFlanks) {
  ShapeContactOptions grain, pair;
  pair.capBasis = RadiusCapBasis::PairVolumeEquivalent;
  pair.radiusCap = 100.0;
  const ShapeContact G(grain), P(pair);
  std::mt19937_64 rng(77);
  long failures = 0, detections = 0, touching = 0;
  double worst = 0.0;
  for (const double alpha : {1.5, 3.0, 5.0, 9.0}) {
    const ShapeClass k{"spheroid", alpha, 2.0};
    for (int m = 0; m < 80; ++m) {
      Pair p = makePair(k, rng, G, 1e-3, failures, detections);
      const auto a = G.detect(p.A, p.qA, p.B, p.qB, p.d);
      const auto b = P.detect(p.A, p.qA, p.B, p.qB, p.d);
      ASSERT_EQ(a.status, b.status);
      if (a.status != ShapeContactStatus::Touching) continue;
      ++touching;
      // the local radii lie within [a²/c, c] of each grain
      EXPECT_GE(a.radiusI, p.A.a() * p.A.a() / p.A.c() * (1 - 1e-9));
      EXPECT_LE(a.radiusI, p.A.c() * (1 + 1e-9));
      worst = std::max(worst, std::abs(a.geometry.effectiveRadius / b.geometry.effectiveRadius - 1.0));
    }
  }
  EXPECT_EQ(failures, 0);
  EXPECT_GT(touching, 200);
  EXPECT_LT(worst, 1e-12);

  const double a = 0.3, alpha = 5.0, c = alpha * a;
  const Superellipsoid r = Superellipsoid::rod(a, alpha);
  const Quat q = Quat::Identity();
  const Vec3 side(2 * a - 1e-3, 0, 0);
  const double rv = r.volumeEquivalentRadius();
  for (const double f : {1.0, 3.0}) {
    pair.radiusCap = f;
    const auto flank = ShapeContact(pair).detect(r, q, r, q, side);
    ASSERT_EQ(flank.status, ShapeContactStatus::Touching);
    EXPECT_NEAR(flank.geometry.effectiveRadius, f * 0.5 * rv, 1e-12 * rv) << f;
  }
  EXPECT_NEAR(G.detect(r, q, r, q, side).geometry.effectiveRadius, 0.5 * c, 1e-12);
  // random rod pairs: the pair rule is min(1/(1/R_i + 1/R_j), f · R*_v) of the uncapped local
  // radii, and some pairs are below the cap (curved parts), some at it (flanks)
  pair.radiusCap = 3.0;
  const ShapeContact P3(pair);
  long below = 0, atCap = 0;
  for (int m = 0; m < 200; ++m) {
    Pair p = makePair({"rod", 3.3, 5.0}, rng, P3, 1e-3, failures, detections);
    const auto res = P3.detect(p.A, p.qA, p.B, p.qB, p.d);
    if (res.status != ShapeContactStatus::Touching) continue;
    const double vA = p.A.volumeEquivalentRadius(), vB = p.B.volumeEquivalentRadius();
    const double capR = 3.0 * vA * vB / (vA + vB), free = 1.0 / (1.0 / res.radiusI + 1.0 / res.radiusJ);
    EXPECT_NEAR(res.geometry.effectiveRadius, std::min(free, capR), 1e-12 * capR);
    (free < capR ? below : atCap) += 1;
  }
  EXPECT_GT(below, 10);
  EXPECT_GT(atCap, 10);
  EXPECT_EQ(failures, 0);
}

}  // namespace
