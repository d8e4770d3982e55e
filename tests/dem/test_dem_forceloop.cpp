// The DEM contact force loop: Lees–Edwards invariance, thread determinism, the stress
// virial and the Hertz energy against independent computations, and history carry-over
// across real NeighborList rebuilds.
#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "core/Error.hpp"
#include "dem/forces/SpherePairs.hpp"
#include "dem/LeesEdwardsBox.hpp"
#include "dem/contact/MaterialParams.hpp"
#include "dem/forces/NeighborList.hpp"
#include "dem/Particles.hpp"

namespace {

using namespace granlc::dem;

const MaterialParams kMaterial = MaterialParams::fromKappa(2150.0);

void makeSphere(Particles& p, std::size_t a, std::uint64_t id, double r) {
  p.id[a] = id;
  p.radius[a] = r;
  p.mass[a] = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  p.inertia[a] = Vec3::Constant(0.4 * p.mass[a] * r * r);
  p.semiAxes[a] = Vec3::Constant(r);
}

double relDiff(const Vec3& a, const Vec3& b) { return (a - b).norm() / std::max(1e-300, b.norm()); }

// A pair whose contact crosses the top y face (the image of j above, displaced by the LE
// offset and moving with γ̇ Ly) against the same pair inside the box with the same relative
// position and relative velocity: same forces, torques, springs and virial.
TEST(DemForceLoop, LeesEdwardsContactEqualsBulkContact) {
  const Vec3 L(6.0, 8.0, 5.0);
  const double rate = 0.7, offset = 1.3;
  const LeesEdwardsBox box(L, rate, offset);
  const Vec3 d(0.31, 0.8, -0.2);  // |d| < r_i + r_j = 0.9 + ...
  const double ri = 0.5, rj = 0.45;
  ASSERT_LT(d.norm(), ri + rj);
  const Vec3 vi(0.2, -0.1, 0.05), vRelImage(-0.3, -0.4, 0.1);  // v of j's image − v_i
  const Vec3 wi(0.1, 0.2, -0.3), wj(-0.4, 0.05, 0.6);

  Particles le, bulk;
  le.resize(2);
  bulk.resize(2);
  for (Particles* p : {&le, &bulk}) {
    makeSphere(*p, 0, 4, ri);
    makeSphere(*p, 1, 9, rj);
    p->omega = {wi, wj};
  }
  // LE: i near the top face, j in the primary box = image − (offset, Ly, 0).
  le.x[0] = Vec3(2.0, 7.6, 2.5);
  le.x[1] = le.x[0] + d - Vec3(offset, L.y(), 0.0);
  le.v[0] = vi;
  le.v[1] = vi + vRelImage - Vec3(box.velocityJump(), 0.0, 0.0);
  // Bulk: the same pair in the middle of the box.
  bulk.x[0] = Vec3(2.0, 3.0, 2.5);
  bulk.x[1] = bulk.x[0] + d;
  bulk.v[0] = vi;
  bulk.v[1] = vi + vRelImage;
  {
    Vec3 dd = le.x[1] - le.x[0];
    ASSERT_EQ(box.minimumImage(dd), -1);  // the pair really is across the boundary
  }

  const auto params = HertzMindlinContact::Params::fromMaterial(kMaterial, 0.3, 0.4);
  ContactForceLoop loopLE(params), loopBulk(params);
  NeighborList nl(0.2);
  nl.build(le, box);
  ASSERT_EQ(nl.pairCount(), 1u);
  const std::vector<std::uint32_t> off{0, 1, 1}, nb{1};
  double worst = 0.0;
  for (int step = 0; step < 20; ++step) {
    loopLE.compute(le, box, nl, 1e-3);
    loopBulk.compute(bulk, box, PairListView::of(off, nb, 1), 1e-3);
    for (std::size_t a = 0; a < 2; ++a) {
      worst = std::max({worst, relDiff(le.force[a], bulk.force[a]), relDiff(le.torque[a], bulk.torque[a])});
    }
    worst = std::max(worst, relDiff(loopLE.history().state(0).spring, loopBulk.history().state(0).spring));
    worst = std::max(worst, (loopLE.statistics().virial - loopBulk.statistics().virial).norm() /
                                loopBulk.statistics().virial.norm());
  }
  std::printf("LE vs bulk: worst relative difference of force/torque/spring/virial over 20 steps: %.2e\n", worst);
  std::printf("|F_j| = %.4e, tangential spring |xi| = %.3e\n", bulk.force[1].norm(),
              loopBulk.history().state(0).spring.norm());
  EXPECT_GT(loopBulk.history().state(0).spring.norm(), 0.0);
  EXPECT_GT(le.force[1].norm(), 0.0);
  EXPECT_LT(worst, 1e-12);
}

// A dense random-ish packing (jittered lattice, polydisperse), sheared LE box.
struct Packing {
  Particles p;
  LeesEdwardsBox box{Vec3(1, 1, 1), 0.0};
};
Packing packing(std::size_t nx, std::size_t ny, std::size_t nz, double phi, std::uint64_t seed, double rate) {
  Packing pk;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const std::size_t n = nx * ny * nz;
  pk.p.resize(n);
  double vol = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    makeSphere(pk.p, i, 1000 + (i * 7919) % n, 0.4 + 0.2 * U(rng));
    vol += pk.p.mass[i];
  }
  const double a = std::cbrt(vol / phi / static_cast<double>(n));
  pk.box = LeesEdwardsBox(Vec3(a * static_cast<double>(nx), a * static_cast<double>(ny), a * static_cast<double>(nz)),
                          rate, 0.41 * a * static_cast<double>(nx));
  std::size_t i = 0;
  for (std::size_t ix = 0; ix < nx; ++ix)
    for (std::size_t iy = 0; iy < ny; ++iy)
      for (std::size_t iz = 0; iz < nz; ++iz, ++i) {
        pk.p.x[i] = a * Vec3(static_cast<double>(ix) + 0.5 + 0.1 * (U(rng) - 0.5),
                             static_cast<double>(iy) + 0.5 + 0.1 * (U(rng) - 0.5),
                             static_cast<double>(iz) + 0.5 + 0.1 * (U(rng) - 0.5));
        pk.p.v[i] = Vec3(pk.box.streamingVelocity(pk.p.x[i].y()), 0, 0) + 0.05 * Vec3(U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5);
        pk.p.omega[i] = 0.2 * Vec3(U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5);
      }
  return pk;
}

// Run a few force-loop steps (static positions, springs accumulating) with t threads.
struct Snapshot {
  std::vector<Vec3> force, torque;
  ContactStatistics stats;
};
Snapshot runSteps(Packing pk, int threads, int steps) {
  omp_set_num_threads(threads);
  const auto params = HertzMindlinContact::Params::fromMaterial(kMaterial, 0.1, 0.5);
  ContactForceLoop loop(params);
  NeighborList nl(0.3);
  nl.build(pk.p, pk.box);
  for (int s = 0; s < steps; ++s) loop.compute(pk.p, pk.box, nl, 2e-3);
  return {pk.p.force, pk.p.torque, loop.statistics()};
}

TEST(DemForceLoop, ThreadCountsAgreeAndRunsAreBitwiseReproducible) {
  const Packing pk = packing(6, 12, 6, 0.62, 5, 0.3);
  const Snapshot one = runSteps(pk, 1, 5), two = runSteps(pk, 2, 5), twoAgain = runSteps(pk, 2, 5);
  double worst = 0.0, fscale = 0.0;
  Vec3 total = Vec3::Zero();
  for (std::size_t i = 0; i < one.force.size(); ++i) fscale = std::max(fscale, one.force[i].norm());
  for (std::size_t i = 0; i < one.force.size(); ++i) {
    worst = std::max({worst, (one.force[i] - two.force[i]).norm() / fscale, (one.torque[i] - two.torque[i]).norm() / fscale});
    EXPECT_EQ(two.force[i], twoAgain.force[i]);
    EXPECT_EQ(two.torque[i], twoAgain.torque[i]);
    total += one.force[i];
  }
  std::printf("N = %zu, contacts %zu (sliding %zu), 1 vs 2 threads: max |dF|/Fmax = %.2e; |sum F|/Fmax = %.2e\n",
              one.force.size(), one.stats.contacts, one.stats.sliding, worst, total.norm() / fscale);
  EXPECT_GT(one.stats.contacts, one.force.size());  // dense: > 2 contacts per grain
  EXPECT_EQ(one.stats.contacts, two.stats.contacts);
  EXPECT_EQ(one.stats.sliding, two.stats.sliding);
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(total.norm() / fscale, 1e-12);  // Newton's third law
  EXPECT_LT((one.stats.virial - two.stats.virial).norm() / one.stats.virial.norm(), 1e-12);
  omp_set_num_threads(1);
}

// An isolated cluster in a big box (no images): Σ_pairs d ⊗ F_j = Σ_i x_i ⊗ F_i, and with
// e = 1, μp = 0 the force is −∇ of the reported Hertz energy (central differences).
TEST(DemForceLoop, VirialAndHertzEnergyMatchIndependentComputations) {
  Packing pk = packing(4, 4, 4, 0.64, 11, 0.0);
  pk.box = LeesEdwardsBox(Vec3(40, 40, 40), 0.0);
  for (auto& x : pk.p.x) x += Vec3(15, 15, 15);
  for (auto& v : pk.p.v) v.setZero();
  for (auto& w : pk.p.omega) w.setZero();
  const auto params = HertzMindlinContact::Params::fromMaterial(kMaterial, 1.0, 0.0);
  ContactForceLoop loop(params);
  NeighborList nl(0.3);
  nl.build(pk.p, pk.box);
  loop.compute(pk.p, pk.box, nl, 1e-3);
  Mat3 direct = Mat3::Zero();
  for (std::size_t i = 0; i < pk.p.size(); ++i) direct += pk.p.x[i] * pk.p.force[i].transpose();
  const Mat3 W = loop.statistics().virial;
  std::printf("virial trace %.6e, |W - sum x F|/|W| = %.2e, contacts %zu, max overlap %.3e\n", W.trace(),
              (W - direct).norm() / W.norm(), loop.statistics().contacts, loop.statistics().maxOverlap);
  EXPECT_LT((W - direct).norm() / W.norm(), 1e-10);
  EXPECT_GT(W.trace(), 0.0);  // repulsive contacts: compressive pressure positive
  // −∂U/∂x of grain 21 by central differences.
  const std::size_t g = 21;
  const Vec3 F = pk.p.force[g];
  ASSERT_GT(F.norm(), 0.0);
  const double h = 1e-6;
  Vec3 grad;
  for (int a = 0; a < 3; ++a) {
    Packing q = pk;
    q.p.x[g][a] += h;
    ContactForceLoop lp(params);
    lp.compute(q.p, q.box, nl, 1e-3);
    const double up = lp.statistics().normalEnergy;
    q.p.x[g][a] -= 2 * h;
    ContactForceLoop lm(params);
    lm.compute(q.p, q.box, nl, 1e-3);
    grad[a] = (up - lm.statistics().normalEnergy) / (2 * h);
  }
  std::printf("grain %zu: F = (%.8e %.8e %.8e), -dU/dx = (%.8e %.8e %.8e)\n", g, F.x(), F.y(), F.z(), -grad.x(),
              -grad.y(), -grad.z());
  EXPECT_LT(relDiff(-grad, F), 1e-6);
}

// Rebuilding the real neighbour list (new version, different skin, so different slots)
// carries the springs over: the forces after the rebuild equal those of an unrebuilt run.
TEST(DemForceLoop, HistorySurvivesNeighborListRebuild) {
  omp_set_num_threads(1);
  Packing a = packing(5, 10, 5, 0.62, 3, 0.2);
  Packing b = a;
  const auto params = HertzMindlinContact::Params::fromMaterial(kMaterial, 0.5, 0.5);
  ContactForceLoop la(params), lb(params);
  NeighborList na(0.3), nb(0.3);
  na.build(a.p, a.box);
  nb.build(b.p, b.box);
  for (int s = 0; s < 5; ++s) {
    la.compute(a.p, a.box, na, 2e-3);
    lb.compute(b.p, b.box, nb, 2e-3);
  }
  const std::size_t active = lb.history().activeCount();
  NeighborList nb2(0.15);
  nb2.build(b.p, b.box);
  ASSERT_NE(nb2.pairCount(), nb.pairCount());
  la.compute(a.p, a.box, na, 2e-3);
  lb.compute(b.p, b.box, nb2, 2e-3);
  EXPECT_EQ(lb.history().activeCount(), active);
  EXPECT_EQ(lb.history().droppedAtLastBind(), 0u);
  for (std::size_t i = 0; i < a.p.size(); ++i) {
    EXPECT_EQ(a.p.force[i], b.p.force[i]) << i;
    EXPECT_EQ(a.p.torque[i], b.p.torque[i]) << i;
  }
  EXPECT_EQ(la.history().entries().size(), lb.history().entries().size());
  std::printf("rebuild: %zu active contacts carried from %zu to %zu slots\n", active, nb.pairCount(), nb2.pairCount());
}

TEST(DemForceLoop, BadInputIsAnInputError) {
  Particles p;
  p.resize(2);
  makeSphere(p, 0, 1, 0.5);
  makeSphere(p, 1, 2, 0.5);
  p.x[1] = Vec3(0.9, 0, 0);
  const LeesEdwardsBox box(Vec3(10, 10, 10), 0.0);
  ContactForceLoop loop(HertzMindlinContact::Params::fromMaterial(kMaterial, 0.5, 0.5));
  const std::vector<std::uint32_t> off{0, 1, 1}, nb{1}, badNb{5}, badOff{0, 2, 1};
  EXPECT_THROW(loop.compute(p, box, PairListView::of(off, nb, 1), 0.0), granlc::ParameterError);
  EXPECT_THROW(loop.compute(p, box, PairListView::of(off, nb, 1), std::nan("")), granlc::ParameterError);
  EXPECT_THROW(loop.compute(p, box, PairListView::of(off, badNb, 2), 1e-3), granlc::InputError);
  EXPECT_THROW(loop.compute(p, box, PairListView::of(badOff, nb, 3), 1e-3), granlc::InputError);
  auto params = HertzMindlinContact::Params::fromMaterial(kMaterial, 0.5, 0.5);
  params.normal.effectiveYoungs = -1.0;
  EXPECT_THROW(HertzMindlinContact{params}, granlc::ParameterError);
  loop.compute(p, box, PairListView::of(off, nb, 4), 1e-3);  // still usable afterwards
  EXPECT_EQ(loop.statistics().contacts, 1u);
}

}  // namespace
