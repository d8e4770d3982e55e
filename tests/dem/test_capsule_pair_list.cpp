// The candidate list of the shape force loop (dem/forces/CapsulePairList.hpp):
//   * invariant, checked after every step of a hot, sheared, frictional spheroid gas with a
//     small margin (so it is rebuilt often, by translation and by rotation): every listed
//     pair that passes the exact bounding-sphere and capsule tests at the current positions
//     and orientations is a candidate;
//   * the trajectory does not depend on the margin, bit for bit (margins 0.02, 0.15 and 100:
//     the last keeps every listed pair, i.e. the loop without the candidate list);
//   * the list prunes (fewer candidates than listed pairs) and a bad margin is an error.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "core/Error.hpp"
#include "dem/forces/CapsulePairList.hpp"
#include "dem/DemEngine.hpp"
#include "dem/DemSimulation.hpp"
#include "dem/contact/MaterialParams.hpp"
#include "dem/shape/ShapePrefilter.hpp"

using namespace granlc::dem;

namespace {

// α = 3 spheroids at φ = 0.3 (the compression of DemSimulation), spinning.
Particles hotGas(Vec3& L, double& dt) {
  DemConfig c;
  c.shape = "spheroid";
  c.alpha = 3.0;
  c.grains = 200;
  c.polydispersity = 0.0;
  c.skin = 0.2;
  c.mode = "volume";
  c.phi = 0.3;
  c.compress_rate = 0.2;
  c.shear_steps = 1;
  c.snapshots = 0;
  DemSimulation sim(c);
  while (sim.stage() == DemStage::Compress) sim.advance();
  Particles p = sim.engine().particles();
  L = sim.engine().box().lengths();
  dt = sim.dt();
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    // slow centres, fast spins: the rebuilds must come from the rotation term too
    p.v[i] = 0.1 * Vec3(g(rng), g(rng), g(rng)) / std::sqrt(p.mass[i]);
    p.omega[i] = 3.0 * Vec3(g(rng), g(rng), g(rng)) / std::sqrt(p.inertia[i].x());
  }
  return p;
}

DemEngine makeEngine(const Particles& p, const Vec3& L, double dt, double margin) {
  DemEngine::Options opt;
  opt.dt = dt;
  opt.skin = 0.2;
  opt.momentumRemoval = false;
  opt.candidateMargin = margin;
  const MaterialParams m(std::pow(2150.0, 1.5), 0.3);
  return DemEngine(p, LeesEdwardsBox(L, 0.5), HertzMindlinContact::Params::fromMaterial(m, 0.5, 0.5, TensileMode::Keep),
                   opt);
}

// Listed pairs that pass the exact per-step tests but are not candidates.
std::size_t missedPairs(const DemEngine& e, std::size_t& exactPairs) {
  const Particles& p = e.particles();
  const NeighborList& list = e.neighbors();
  const CapsulePairList& cand = e.shapeForces()->candidates();
  std::vector<char> isCandidate(list.pairCount(), 0);
  for (std::uint32_t k : cand.slots()) isCandidate[k] = 1;
  std::size_t missed = 0;
  exactPairs = 0;
  for (std::size_t i = 0; i + 1 < list.offsets().size(); ++i) {
    for (std::uint32_t k = list.offsets()[i]; k < list.offsets()[i + 1]; ++k) {
      const std::size_t j = list.neighbors()[k];
      Vec3 d = p.x[j] - p.x[i];
      e.box().minimumImage(d);
      const double rs = p.radius[i] + p.radius[j];
      if (!(d.squaredNorm() < rs * rs)) continue;
      if (ShapePrefilter::capsulesApart(p.shape[i], p.q[i] * Vec3::UnitZ(), p.shape[j], p.q[j] * Vec3::UnitZ(), d))
        continue;
      ++exactPairs;
      missed += isCandidate[k] ? 0u : 1u;
    }
  }
  return missed;
}

bool sameState(const Particles& a, const Particles& b) {
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a.x[i] != b.x[i] || a.v[i] != b.v[i] || a.omega[i] != b.omega[i] || a.q[i].coeffs() != b.q[i].coeffs() ||
        a.force[i] != b.force[i] || a.torque[i] != b.torque[i])
      return false;
  return true;
}

}  // namespace

TEST(CapsulePairList, NoMissedPairsAndMarginIndependentTrajectory) {
  omp_set_num_threads(1);
  Vec3 L;
  double dt = 0.0;
  const Particles p0 = hotGas(L, dt);
  DemEngine small = makeEngine(p0, L, dt, 0.02);
  DemEngine normal = makeEngine(p0, L, dt, CapsulePairList::kDefaultMargin);
  DemEngine all = makeEngine(p0, L, dt, 100.0);
  small.initialize();
  normal.initialize();
  all.initialize();
  const int steps = 3000;
  std::size_t missed = 0, exact = 0, exactMax = 0, contacts = 0;
  for (int s = 0; s < steps; ++s) {
    small.step();
    normal.step();
    all.step();
    std::size_t ex = 0;
    missed += missedPairs(small, ex);
    exact += ex;
    exactMax = std::max(exactMax, ex);
    contacts += small.contactStatistics().contacts;
  }
  const CapsulePairList& cs = small.shapeForces()->candidates();
  const CapsulePairList& cn = normal.shapeForces()->candidates();
  const CapsulePairList& ca = all.shapeForces()->candidates();
  std::printf("hot sheared alpha 3 gas, N 200, %d steps: %zu contact-steps, %zu exact-test pairs (max %zu per step); "
              "margin 0.02: %zu builds, %zu candidates; margin %.2f: %zu builds, %zu candidates; margin 100: %zu "
              "builds, %zu candidates (listed pairs %zu, neighbour builds %zu); missed %zu\n",
              steps, contacts, exact, exactMax, cs.builds(), cs.size(), CapsulePairList::kDefaultMargin,
              cn.builds(), cn.size(), ca.builds(), ca.size(), all.neighbors().pairCount(),
              static_cast<std::size_t>(all.builds()), missed);
  EXPECT_GT(contacts, 1000u);                 // a real test: many contacts ...
  EXPECT_GT(cs.builds(), 100u);               // ... and many rebuilds of the small-margin list
  EXPECT_GT(cs.builds(), 3 * static_cast<std::size_t>(small.builds()));  // beyond those forced by the parent
  EXPECT_EQ(missed, 0u);
  EXPECT_EQ(ca.size(), all.neighbors().pairCount());  // margin 100 keeps every listed pair
  EXPECT_LT(cn.size(), all.neighbors().pairCount() / 2);
  EXPECT_TRUE(sameState(small.particles(), all.particles())) << "margin 0.02 differs from the full list";
  EXPECT_TRUE(sameState(normal.particles(), all.particles())) << "default margin differs from the full list";
}

TEST(CapsulePairList, RejectsBadMargin) {
  EXPECT_THROW(CapsulePairList(0.0), granlc::ParameterError);
  EXPECT_THROW(CapsulePairList(-1.0), granlc::ParameterError);
  EXPECT_THROW(CapsulePairList(std::nan("")), granlc::ParameterError);
}
