// Small periodic boxes (docs/dem.md "Small boxes"): a box length between one and two
// neighbour cutoffs, where a pair can touch through more than one periodic image.
//   * forces, torques and the virial of the force loop against a brute-force sum over every
//     image of every pair (spheres, with the contact law called pair by pair);
//   * the same system replicated 2 × 2 × 2 into a box twice as large (where every pair has
//     one image and the minimum-image path applies): forces on every grain and then whole
//     sheared trajectories — wraps, Lees–Edwards turns of the offset, list rebuilds and the
//     contact history keyed by image — agree with the original grains' (spheres and
//     spheroids);
//   * a box below one cutoff is refused.
#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "core/Error.hpp"
#include "dem/DemEngine.hpp"
#include "dem/LeesEdwardsBox.hpp"
#include "dem/Particles.hpp"
#include "dem/contact/MaterialParams.hpp"
#include "dem/contact/SphereContact.hpp"
#include "dem/forces/NeighborList.hpp"

namespace {

using namespace granlc::dem;

const MaterialParams kMaterial = MaterialParams::fromKappa(2150.0);
const auto kParams = HertzMindlinContact::Params::fromMaterial(kMaterial, 0.3, 0.5);

// Grains with semi-axes (a, a, c) at random positions and orientations in the box, no pair
// (by the lattice sums over images) closer than `minGap` × (sum of bounding radii).
Particles randomGrains(std::size_t n, const Vec3& L, double a, double c, double spread, std::mt19937_64& rng,
                       double minGap) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Particles p;
  p.resize(n);
  std::size_t placed = 0;
  for (int attempt = 0; placed < n && attempt < 200000; ++attempt) {
    const double s = 1.0 + spread * (2.0 * u(rng) - 1.0);
    const Vec3 x(u(rng) * L.x(), u(rng) * L.y(), u(rng) * L.z());
    const double r = std::max(a, c) * s;
    bool ok = true;
    for (std::size_t j = 0; j < placed && ok; ++j)
      for (int mx = -1; mx <= 1 && ok; ++mx)
        for (int my = -1; my <= 1 && ok; ++my)
          for (int mz = -1; mz <= 1 && ok; ++mz)
            ok = (p.x[j] + Vec3(mx * L.x(), my * L.y(), mz * L.z()) - x).norm() > minGap * (r + p.radius[j]);
    if (!ok) continue;
    const std::size_t i = placed++;
    p.id[i] = i + 1;
    p.x[i] = x;
    p.semiAxes[i] = Vec3(a * s, a * s, c * s);
    p.radius[i] = r;
    p.mass[i] = 4.0 / 3.0 * std::numbers::pi * a * a * c * s * s * s;
    const double aa = a * s, cc = c * s;
    p.inertia[i] = p.mass[i] / 5.0 * Vec3(aa * aa + cc * cc, aa * aa + cc * cc, 2.0 * aa * aa);
    p.q[i] = Quat(Eigen::AngleAxisd(2.0 * std::numbers::pi * u(rng), Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized()));
    p.v[i] = Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
    p.omega[i] = Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
  }
  EXPECT_EQ(placed, n) << "could not place the grains";
  p.resize(placed);
  return p;
}

DemEngine::Options options(double dt) {
  DemEngine::Options o;
  o.dt = dt;
  o.skin = 0.2;
  o.momentumRemoval = false;
  // The common-normal Newton to near round-off: the two systems warm-start their pairs
  // differently (their lists orient pairs differently), so at the default tolerance (1e-7)
  // their detections — and trajectories — differ at that level.
  o.shapeContact.tolerance = 1e-11;
  return o;
}

// Copy (a, b, c) ∈ {0, 1}³ of every grain at x + (a Lx + b offset, b Ly, c Lz) in the box 2L
// (offset 2 offset); the copy b = 1 moves with the flow of the image above (+γ̇ Ly in x).
Particles replicate(const Particles& p, const LeesEdwardsBox& box) {
  const Vec3& L = box.lengths();
  const std::size_t n = p.size();
  Particles big;
  big.resize(8 * n);
  if (p.shaped()) big.shape.resize(8 * n, Superellipsoid::sphere(1.0));
  std::size_t k = 0;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int c = 0; c < 2; ++c)
        for (std::size_t i = 0; i < n; ++i, ++k) {
          big.id[k] = p.id[i] + 1000u * static_cast<std::uint64_t>(4 * a + 2 * b + c);
          big.x[k] = p.x[i] + Vec3(a * L.x() + b * box.offset(), b * L.y(), c * L.z());
          big.v[k] = p.v[i] + Vec3(b * box.velocityJump(), 0.0, 0.0);
          big.omega[k] = p.omega[i];
          big.q[k] = p.q[i];
          big.semiAxes[k] = p.semiAxes[i];
          big.radius[k] = p.radius[i];
          big.mass[k] = p.mass[i];
          big.inertia[k] = p.inertia[i];
          if (p.shaped()) big.shape[k] = p.shape[i];
        }
  return big;
}

LeesEdwardsBox doubled(const LeesEdwardsBox& box) {
  return LeesEdwardsBox(2.0 * box.lengths(), box.shearRate(), 2.0 * box.offset());
}

// The force loop on a small box against every image of every pair, each contact through the
// law directly (fresh springs: the first force evaluation).
TEST(SmallBox, SphereForcesEqualTheSumOverAllImages) {
  std::mt19937_64 rng(7);
  const Vec3 L(2.3, 2.9, 1.7);
  const LeesEdwardsBox box(L, 0.4, 0.9);
  Particles p = randomGrains(14, L, 0.5, 0.5, 0.25, rng, 0.8);
  DemEngine engine(p, box, kParams, options(1e-4));
  engine.initialize();
  ASSERT_TRUE(engine.neighbors().explicitImages());

  const HertzMindlinContact law(kParams);
  const std::size_t n = p.size();
  std::vector<Vec3> F(n, Vec3::Zero()), T(n, Vec3::Zero());
  Mat3 W = Mat3::Zero();
  std::size_t contacts = 0, pairsInContact = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      int images = 0;
      for (int mx = -2; mx <= 2; ++mx)
        for (int my = -2; my <= 2; ++my)
          for (int mz = -2; mz <= 2; ++mz) {
            const Vec3 d = p.x[j] - p.x[i] + Vec3(mx * L.x() + my * box.offset(), my * L.y(), mz * L.z());
            ContactGeometry g;
            if (!SphereContact::fromSeparation(d, p.radius[i], p.radius[j], g)) continue;
            ++images;
            const Vec3 vRel = p.v[j] - p.v[i] + Vec3(my * box.velocityJump(), 0.0, 0.0);
            Vec3 spring = Vec3::Zero();
            const double mStar = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
            const ContactForce c = law.compute(g, vRel, p.omega[i], p.omega[j], mStar, spring, 1e-4);
            F[j] += c.forceJ;
            F[i] -= c.forceJ;
            T[i] += c.torqueI;
            T[j] += c.torqueJ;
            W += d * c.forceJ.transpose();
          }
      contacts += static_cast<std::size_t>(images);
      pairsInContact += images > 0 ? 1u : 0u;
    }
  ASSERT_GT(contacts, pairsInContact) << "no pair touches through two images: the test would not test them";
  EXPECT_EQ(engine.contactStatistics().contacts, contacts);
  double fScale = 0.0;
  for (const Vec3& f : F) fScale = std::max(fScale, f.norm());
  ASSERT_GT(fScale, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_LT((engine.particles().force[i] - F[i]).norm(), 1e-11 * fScale) << "grain " << i;
    EXPECT_LT((engine.particles().torque[i] - T[i]).norm(), 1e-11 * fScale) << "grain " << i;
  }
  EXPECT_LT((engine.contactStatistics().virial - W).norm(), 1e-11 * fScale * L.norm());
}

// Replicated system: the same physics through the minimum-image path.

double worstPositionGap(const DemEngine& small, const DemEngine& big) {
  const std::size_t n = small.particles().size();
  double worst = 0.0;
  for (std::size_t k = 0; k < 8 * n; ++k) {
    const std::size_t i = k % n;
    Vec3 d = big.particles().x[k] - small.particles().x[i];  // a lattice vector of the small box
    small.box().minimumImage(d);
    worst = std::max(worst, d.norm());
  }
  return worst;
}

void expectReplicaForcesEqual(const DemEngine& small, const DemEngine& big, double tol) {
  const std::size_t n = small.particles().size();
  double fScale = 0.0;
  for (const Vec3& f : small.particles().force) fScale = std::max(fScale, f.norm());
  ASSERT_GT(fScale, 0.0);
  for (std::size_t k = 0; k < 8 * n; ++k) {
    const std::size_t i = k % n;
    ASSERT_LT((big.particles().force[k] - small.particles().force[i]).norm(), tol * fScale) << "copy " << k;
    ASSERT_LT((big.particles().torque[k] - small.particles().torque[i]).norm(), tol * fScale) << "copy " << k;
  }
}

void runReplicaComparison(Particles p, const LeesEdwardsBox& box, double dt, int steps) {
  omp_set_num_threads(1);  // a few grains: threads would only cost (and the result is per thread count)
  if (p.shaped()) p.setShapes(2.0, 2.0);
  const Particles bigP = replicate(p, box);
  DemEngine small(p, box, kParams, options(dt));
  DemEngine big(bigP, doubled(box), kParams, options(dt));
  small.initialize();
  big.initialize();
  ASSERT_TRUE(small.neighbors().explicitImages());
  ASSERT_FALSE(big.neighbors().explicitImages());
  ASSERT_EQ(8 * small.contactStatistics().contacts, big.contactStatistics().contacts);
  expectReplicaForcesEqual(small, big, 1e-10);

  const double offset0 = small.box().offset();
  bool turned = false, touching = false, multiImage = false;
  std::uint64_t builds0 = small.neighbors().version();
  for (int s = 0; s < steps; ++s) {
    small.step();
    big.step();
    turned = turned || small.box().offset() < offset0;
    ASSERT_EQ(8 * small.contactStatistics().contacts, big.contactStatistics().contacts) << "step " << s;
    touching = touching || small.history().activeCount() > 0;
    const auto entries = small.history().entries();  // sorted by pair, then image
    for (std::size_t e = 1; e < entries.size(); ++e)
      multiImage = multiImage || (entries[e].active && entries[e - 1].active && entries[e].idI == entries[e - 1].idI &&
                                  entries[e].idJ == entries[e - 1].idJ);
  }
  EXPECT_TRUE(turned) << "the offset never turned: the test would not test it";
  EXPECT_GT(small.neighbors().version(), builds0 + 2) << "too few rebuilds to test them";
  EXPECT_TRUE(touching);
  EXPECT_TRUE(multiImage) << "no pair touched through two images at once: the test would not test them";
  EXPECT_LT(worstPositionGap(small, big), 1e-9);
  expectReplicaForcesEqual(small, big, 1e-7);
  // springs too: the 8 copies of every contact carry the same spring magnitude
  double springSmall = 0.0, springBig = 0.0;
  for (const auto& e : small.history().entries()) springSmall += e.state.spring.norm();
  for (const auto& e : big.history().entries()) springBig += e.state.spring.norm();
  ASSERT_GT(springSmall, 0.0);
  EXPECT_NEAR(springBig, 8.0 * springSmall, 1e-8 * springBig);
}

TEST(SmallBox, ShearedSpheresEqualTheirReplicaInABoxTwiceAsLarge) {
  std::mt19937_64 rng(11);
  const Vec3 L(2.3, 2.9, 1.7);
  const LeesEdwardsBox box(L, 3.0, L.x() - 0.1);  // the offset turns within the run
  runReplicaComparison(randomGrains(14, L, 0.5, 0.5, 0.25, rng, 0.85), box, 2e-4, 600);
}

TEST(SmallBox, ShearedSpheroidsEqualTheirReplicaInABoxTwiceAsLarge) {
  std::mt19937_64 rng(5);
  const Vec3 L(2.0, 2.6, 1.6);
  const LeesEdwardsBox box(L, 3.0, L.x() - 0.1);
  Particles p = randomGrains(18, L, 0.3, 0.6, 0.1, rng, 0.45);
  p.shape.resize(p.size(), Superellipsoid::sphere(1.0));  // marks the grains as shaped
  runReplicaComparison(p, box, 2e-4, 400);
}

TEST(SmallBox, BoxBelowOneCutoffIsRefused) {
  Particles p;
  p.resize(2);
  for (std::size_t i = 0; i < 2; ++i) {
    p.id[i] = i + 1;
    p.radius[i] = 0.5;
    p.mass[i] = 0.5;
    p.x[i] = Vec3(0.2 + 0.5 * static_cast<double>(i), 0.5, 0.5);
  }
  NeighborList list(0.2);
  const LeesEdwardsBox box(Vec3(1.1, 3.0, 3.0), 0.0);  // cutoff 1.2
  EXPECT_THROW(list.build(p, box), granlc::NumericalError);
  const LeesEdwardsBox ok(Vec3(1.2, 3.0, 3.0), 0.0);
  EXPECT_NO_THROW(list.build(p, ok));
  EXPECT_TRUE(list.explicitImages());
}

}  // namespace
