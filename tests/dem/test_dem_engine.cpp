// Tests of the DEM time stepper (dem/DemEngine, VelocityVerlet, SphereRotation,
// NeighborList, TimeStep; docs/model.md §3, docs/dem.md):
//   * the neighbour list equals a brute-force minimum-image search across a Lees–Edwards
//     boundary with a non-trivial offset, and stays complete while needsRebuild() is false
//     under random displacements, shear and an L_y remap;
//   * an elastic (e = 1), frictionless gas at φ ≈ 0.3 in a periodic box conserves
//     kinetic + Hertz energy to < 1e-4 over 1e5 steps at dt = 0.06 t_Rayleigh, and the error
//     shrinks as dt² (ratio for dt → dt/2 in [3, 5]);
//   * a grain crossing the Lees–Edwards boundary keeps its velocity relative to the local
//     streaming flow;
//   * a sphere's quaternion is rotated by exactly |ω| dt per step.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <utility>

#include "dem/DemEngine.hpp"
#include "dem/setup/GrainGenerator.hpp"
#include "dem/setup/Insertion.hpp"
#include "dem/contact/MaterialParams.hpp"
#include "dem/integrate/MomentumControl.hpp"
#include "dem/integrate/SphereRotation.hpp"
#include "dem/integrate/TimeStep.hpp"

using namespace granlc::dem;

namespace {

// One OpenMP thread: the machine's cores are shared, and spinning threads would only slow
// the tests down.
const int kOneThread = (omp_set_num_threads(1), 1);

HertzMindlinContact::Params contact(double e, double mu) {
  const MaterialParams m(std::pow(2150.0, 1.5), 0.3);
  return HertzMindlinContact::Params::fromMaterial(m, e, mu);
}

std::set<std::pair<std::uint32_t, std::uint32_t>> listed(const NeighborList& nl) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> s;
  for (std::uint32_t i = 0; i + 1 < nl.offsets().size(); ++i)
    for (std::uint32_t k = nl.offsets()[i]; k < nl.offsets()[i + 1]; ++k) {
      const std::uint32_t j = nl.neighbors()[k];
      EXPECT_TRUE(s.insert({std::min(i, j), std::max(i, j)}).second) << "pair listed twice";
    }
  return s;
}

// Pairs (i < j) within r_i + r_j + extra by brute force.
std::set<std::pair<std::uint32_t, std::uint32_t>> bruteForce(const Particles& p, const LeesEdwardsBox& box,
                                                             double extra) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> s;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j) {
      Vec3 d = p.x[j] - p.x[i];
      box.minimumImage(d);
      if (d.norm() < p.radius[i] + p.radius[j] + extra) s.insert({i, j});
    }
  return s;
}

}  // namespace

TEST(NeighborList, MatchesBruteForceAcrossTheLeesEdwardsBoundary) {
  std::mt19937_64 rng(7);
  Particles p = GrainGenerator(600, 0.2).generate(rng);
  const Vec3 L = Insertion::boxForPackingFraction(p, 0.5);
  for (double offset : {0.0, 0.37 * L.x(), 0.5 * L.x(), 0.93 * L.x()}) {
    LeesEdwardsBox box(L, 0.1, offset);
    Insertion::random(p, box, rng);
    NeighborList nl(0.3);
    nl.build(p, box);
    const auto want = bruteForce(p, box, 0.3);
    const auto got = listed(nl);
    std::size_t across = 0;
    for (const auto& [i, j] : want) across += std::abs(p.x[i].y() - p.x[j].y()) > 0.5 * L.y();
    std::printf("offset %.3f: %zu pairs (brute force %zu), %zu across the y boundary\n", offset, got.size(),
                want.size(), across);
    EXPECT_EQ(got, want);
    EXPECT_GT(across, 10u);
    // Rows sorted (deterministic order).
    for (std::uint32_t i = 0; i + 1 < nl.offsets().size(); ++i)
      EXPECT_TRUE(std::is_sorted(nl.neighbors().begin() + nl.offsets()[i], nl.neighbors().begin() + nl.offsets()[i + 1]));
  }
}

TEST(NeighborList, StaysCompleteUntilItAsksForARebuild) {
  std::mt19937_64 rng(11);
  Particles p = GrainGenerator(500, 0.2).generate(rng);
  LeesEdwardsBox box(Insertion::boxForPackingFraction(p, 0.45), 0.1, 1.3);
  Insertion::random(p, box, rng);
  NeighborList nl(0.3);
  nl.build(p, box);
  std::normal_distribution<double> g(0.0, 0.004);
  int checks = 0, rebuilds = 0;
  for (int it = 0; it < 400; ++it) {
    // Random peculiar moves, streaming with the shear (dt = 0.05), and a small L_y remap.
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.x[i] += Vec3(g(rng), g(rng), g(rng));
      p.v[i] = Vec3(box.streamingVelocity(p.x[i].y()), 0, 0);
      p.x[i].x() += 0.05 * p.v[i].x();
    }
    box.advance(0.05);
    box.wrapAll(p);
    box.remapHeight(box.lengths().y() * (1.0 + (it % 2 ? 1e-4 : -0.6e-4)), p);
    if (nl.needsRebuild(p, box)) {
      nl.build(p, box);
      ++rebuilds;
      continue;
    }
    const auto got = listed(nl);
    for (const auto& pr : bruteForce(p, box, 0.0)) ASSERT_TRUE(got.count(pr)) << "touching pair missing from list";
    ++checks;
  }
  std::printf("%d checks of a valid list, %d rebuilds\n", checks, rebuilds);
  EXPECT_GT(rebuilds, 2);
  EXPECT_GT(checks, 100);
}

TEST(NeighborList, RestoreReproducesTheBuild) {
  std::mt19937_64 rng(3);
  Particles p = GrainGenerator(300, 0.2).generate(rng);
  LeesEdwardsBox box(Insertion::boxForPackingFraction(p, 0.4), 0.1, 2.1);
  Insertion::random(p, box, rng);
  NeighborList a(0.3);
  a.build(p, box);
  const NeighborList::BuildState s = a.buildState();
  for (auto& x : p.x) x += Vec3(0.01, -0.02, 0.005);  // the grains moved since the build
  NeighborList b(0.3);
  b.restore(p, s);
  EXPECT_EQ(a.offsets(), b.offsets());
  EXPECT_EQ(a.neighbors(), b.neighbors());
  EXPECT_EQ(a.version(), b.version());
}

namespace {

struct GasRun {
  double maxError = 0.0;    // max |E(t) − E0| / E0
  double fluctuation = 0.0; // rms of the relative error about its mean over blocks of 0.5 time units
  double drift = 0.0;       // |mean error of the last block − of the first block|
  std::size_t contactsSeen = 0;
};

// An elastic frictionless gas; relative energy error over `steps` steps of dt.
GasRun runGas(double dtFraction, long steps, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Particles p = GrainGenerator(300, 0.2).generate(rng);
  LeesEdwardsBox box(Insertion::boxForPackingFraction(p, 0.3), 0.0);
  Insertion::sequential(p, box, rng);
  std::normal_distribution<double> g(0.0, 1.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.v[i] = Vec3(g(rng), g(rng), g(rng));
    p.omega[i] = Vec3(g(rng), g(rng), g(rng));
  }
  MomentumControl::removeDrift(p, box);
  const double rmin = *std::min_element(p.radius.begin(), p.radius.end());
  const double dt = dtFraction * TimeStep::rayleighTime(rmin, 1.0, std::pow(2150.0, 1.5), 0.3);
  DemEngine engine(p, box, contact(1.0, 0.0), DemEngine::Options{dt, 0.3, false, ShapeContactOptions{}});
  engine.initialize();
  const double e0 = engine.totalEnergy();
  GasRun r;
  const long block = std::lround(0.5 / dt);
  double sum = 0.0, sum2 = 0.0, firstMean = 0.0, lastMean = 0.0, fl2 = 0.0;
  long inBlock = 0, blocks = 0;
  for (long s = 0; s < steps; ++s) {
    engine.step();
    const double err = (engine.totalEnergy() - e0) / e0;
    r.maxError = std::max(r.maxError, std::abs(err));
    r.contactsSeen += engine.forces().statistics().contacts;
    sum += err;
    sum2 += err * err;
    if (++inBlock == block) {
      const double mean = sum / static_cast<double>(block);
      fl2 += sum2 / static_cast<double>(block) - mean * mean;
      if (blocks == 0) firstMean = mean;
      lastMean = mean;
      ++blocks;
      sum = sum2 = 0.0;
      inBlock = 0;
    }
  }
  r.fluctuation = std::sqrt(fl2 / static_cast<double>(blocks));
  r.drift = std::abs(lastMean - firstMean);
  std::printf("seed %llu, dt = %.3f t_R = %.3g: %ld steps, max |dE|/E = %.3g, fluctuation %.3g, drift %.3g, "
              "mean contacts %.1f, %llu builds\n",
              static_cast<unsigned long long>(seed), dtFraction, dt, steps, r.maxError, r.fluctuation, r.drift,
              static_cast<double>(r.contactsSeen) / static_cast<double>(steps),
              static_cast<unsigned long long>(engine.builds()));
  return r;
}

}  // namespace

TEST(DemEngine, ElasticGasConservesEnergyToSecondOrder) {
  double fa = 0.0, fb = 0.0, ma = 0.0, mb = 0.0, da = 0.0, db = 0.0;
  for (std::uint64_t seed : {2024u, 77u}) {
    const GasRun a = runGas(0.06, 100000, seed);
    const GasRun b = runGas(0.03, 200000, seed);
    EXPECT_LT(a.maxError, 1e-4);
    EXPECT_GT(a.contactsSeen, 100000u);  // collisional: on average > 1 contact in every step
    fa += a.fluctuation;
    fb += b.fluctuation;
    ma += a.maxError;
    mb += b.maxError;
    da += a.drift;
    db += b.drift;
  }
  std::printf("error ratio dt/(dt/2) over 2 gases: fluctuation %.2f, max %.2f, drift %.2f (dt^2: 4)\n", fa / fb,
              ma / mb, da / db);
  EXPECT_GT(fa / fb, 3.0);
  EXPECT_LT(fa / fb, 5.0);
}

TEST(DemEngine, GrainCrossingTheBoundaryKeepsItsPeculiarVelocity) {
  std::mt19937_64 rng(1);
  Particles p = GrainGenerator(2, 0.0).generate(rng);
  const Vec3 L(6.0, 8.0, 6.0);
  LeesEdwardsBox box(L, 0.5, 1.7);
  p.x[0] = Vec3(1.0, 7.6, 1.0);
  p.x[1] = Vec3(4.0, 3.0, 4.0);  // far away: no contact
  const Vec3 peculiar(0.3, 0.8, -0.2);
  for (std::size_t i = 0; i < 2; ++i) {
    p.v[i] = peculiar;
    p.v[i].x() += box.streamingVelocity(p.x[i].y());
  }
  DemEngine engine(p, box, contact(0.5, 0.5), DemEngine::Options{1e-3, 0.3, false, ShapeContactOptions{}});
  engine.initialize();
  const double dt = engine.dt();
  const double gammaDot = engine.box().shearRate(), jump = engine.box().velocityJump();
  bool crossed = false;
  Vec3 before = Vec3::Zero(), vLabBefore = Vec3::Zero();
  for (int s = 0; s < 2000 && !crossed; ++s) {
    const Particles& q = engine.particles();
    const double yBefore = q.x[0].y();
    vLabBefore = q.v[0];
    before = q.v[0];
    before.x() -= engine.box().streamingVelocity(yBefore);
    engine.step();
    crossed = engine.particles().x[0].y() < yBefore;
  }
  ASSERT_TRUE(crossed);
  const Particles& q = engine.particles();
  Vec3 after = q.v[0];
  after.x() -= engine.box().streamingVelocity(q.x[0].y());
  // In free flight the lab velocity is constant, so the peculiar velocity changes by
  // −γ̇ v_y dt per step in the bulk; across the boundary it must do exactly the same
  // (no jump), while the lab velocity jumps by −γ̇ L_y.
  const Vec3 expected = before - Vec3(gammaDot * vLabBefore.y() * dt, 0.0, 0.0);
  std::printf("crossing: y = %.4f, lab v_x %.6f -> %.6f (jump %.6f), peculiar v_x %.15g -> %.15g (expected %.15g)\n",
              q.x[0].y(), vLabBefore.x(), q.v[0].x(), jump, before.x(), after.x(), expected.x());
  EXPECT_NEAR(after.x(), expected.x(), 1e-12);
  EXPECT_NEAR(after.y(), expected.y(), 1e-12);
  EXPECT_NEAR(after.z(), expected.z(), 1e-12);
  EXPECT_NEAR(q.v[0].x(), vLabBefore.x() - jump, 1e-12);
}

TEST(SphereRotation, RotatesTheQuaternionByOmegaDt) {
  Particles p;
  p.resize(1);
  GrainGenerator::setSphere(p, 0, 0.5, 1.0);
  p.omega[0] = Vec3(0.3, -1.2, 2.0);
  const double dt = 0.01;
  const int steps = 500;
  SphereRotation rot;
  for (int s = 0; s < steps; ++s) rot.drift(p, dt);
  const double angle = p.omega[0].norm() * dt * steps;
  const Quat want(Eigen::AngleAxisd(angle, p.omega[0].normalized()));
  std::printf("angle %.6f rad: |q - q_exact| = %.3g\n", angle, (p.q[0].coeffs() - want.coeffs()).norm());
  EXPECT_LT((p.q[0].coeffs() - want.coeffs()).norm(), 1e-12);
  // The half kick is τ dt / (2 I).
  p.torque[0] = Vec3(1.0, 2.0, 3.0);
  const Vec3 w0 = p.omega[0];
  rot.halfKick(p, 0.1);
  EXPECT_LT((p.omega[0] - w0 - 0.05 / p.inertia[0].x() * p.torque[0]).norm(), 1e-14);
}

TEST(TimeStep, RayleighAndHertzTimes) {
  // t_R = π r √(ρ/G)/(0.1631 ν + 0.8766); G = E/(2(1+ν)).
  const double E = std::pow(2150.0, 1.5);
  const double tR = TimeStep::rayleighTime(0.4, 1.0, E, 0.3);
  EXPECT_NEAR(tR, M_PI * 0.4 * std::sqrt(2.6 / E) / (0.1631 * 0.3 + 0.8766), 1e-15);
  // Hertz time scales as v^(-1/5).
  const double t1 = TimeStep::hertzTime(0.4, 1.0, E, 0.3, 1.0), t32 = TimeStep::hertzTime(0.4, 1.0, E, 0.3, 32.0);
  EXPECT_NEAR(t1 / t32, 2.0, 1e-12);
  std::printf("r = 0.4, kappa = 2150: t_R = %.4g, t_H(v=1) = %.4g\n", tR, t1);
  EXPECT_DOUBLE_EQ(TimeStep::automatic(0.12, 0.4, 1.0, E, 0.3, 1.0), 0.12 * std::min(tR, t1));
}
