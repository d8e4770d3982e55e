// ns per contact detection (ShapeContact::detect) for α = 5 spheroids and rods (n1 = 5),
// cold (sphere-limit start) and warm (from the previous step's midway point after a
// rotation of 1e-3 rad of each grain and a displacement of 1e-4 d), on 1024 random
// overlapping pairs at δ ≈ 1e-3 d; spheres and the prefilter alone for comparison.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "dem/shape/ShapeContact.hpp"
#include "dem/shape/ShapePrefilter.hpp"
#include "dem/shape/Superellipsoid.hpp"

namespace {

using namespace granlc::dem;

struct Case {
  Superellipsoid A, B;
  Quat qA, qB;
  Vec3 d;
  ContactWarmStart warm;  // from the previous configuration
};

Vec3 randomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  return Vec3(g(rng), g(rng), g(rng)).normalized();
}

std::vector<Case> makeCases(double alpha, double n1) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> size(0.8, 1.2);
  const ShapeContact sc;
  std::vector<Case> cases;
  while (cases.size() < 1024) {
    const Superellipsoid A = Superellipsoid(1.0, alpha, n1, 2.0).withVolumeEquivalentDiameter(size(rng));
    const Superellipsoid B = Superellipsoid(1.0, alpha, n1, 2.0).withVolumeEquivalentDiameter(size(rng));
    Quat qA = Quat(g(rng), g(rng), g(rng), g(rng)).normalized();
    Quat qB = Quat(g(rng), g(rng), g(rng), g(rng)).normalized();
    const Vec3 e = randomUnit(rng);
    double lo = 0.9 * (A.radialExtent(qA.conjugate() * e) + B.radialExtent(qB.conjugate() * (-e)));
    double hi = A.boundingRadius() + B.boundingRadius();
    for (int it = 0; it < 45; ++it) {
      const double t = 0.5 * (lo + hi);
      const auto r = sc.detect(A, qA, B, qB, t * e);
      (r.status == ShapeContactStatus::Touching && r.separation > 1e-3 ? lo : hi) = t;
    }
    Vec3 d = lo * e;
    const auto prev = sc.detect(A, qA, B, qB, d);
    if (prev.status != ShapeContactStatus::Touching) continue;
    qA = (Quat(Eigen::AngleAxisd(1e-3, randomUnit(rng))) * qA).normalized();
    qB = (Quat(Eigen::AngleAxisd(1e-3, randomUnit(rng))) * qB).normalized();
    d += 1e-4 * randomUnit(rng);
    cases.push_back({A, B, qA, qB, d, prev.warm});
  }
  return cases;
}

void run(benchmark::State& state, double alpha, double n1, bool warm) {
  const auto cases = makeCases(alpha, n1);
  const ShapeContact sc;
  std::size_t k = 0;
  long iterations = 0, touching = 0, calls = 0, failures = 0;
  for (auto _ : state) {
    const Case& c = cases[k];
    const auto r = sc.detect(c.A, c.qA, c.B, c.qB, c.d, warm ? c.warm : ContactWarmStart{});
    benchmark::DoNotOptimize(r.geometry.overlap);
    iterations += r.iterations;
    touching += r.status == ShapeContactStatus::Touching;
    failures += isFailure(r.status);
    ++calls;
    k = (k + 1) & 1023;
  }
  state.counters["newton_iterations"] = static_cast<double>(iterations) / static_cast<double>(calls);
  state.counters["touching_fraction"] = static_cast<double>(touching) / static_cast<double>(calls);
  state.counters["failures"] = static_cast<double>(failures);
}

void BM_SpheroidAlpha5Cold(benchmark::State& s) { run(s, 5.0, 2.0, false); }
void BM_SpheroidAlpha5Warm(benchmark::State& s) { run(s, 5.0, 2.0, true); }
void BM_RodAlpha5Cold(benchmark::State& s) { run(s, 5.0, 5.0, false); }
void BM_RodAlpha5Warm(benchmark::State& s) { run(s, 5.0, 5.0, true); }
void BM_SphereCold(benchmark::State& s) { run(s, 1.0, 2.0, false); }

void BM_PrefilterAlpha5(benchmark::State& state) {
  const auto cases = makeCases(5.0, 2.0);
  std::size_t k = 0;
  for (auto _ : state) {
    const Case& c = cases[k];
    benchmark::DoNotOptimize(ShapePrefilter::test(c.A, c.qA * Vec3::UnitZ(), c.B,
                                                  c.qB * Vec3::UnitZ(), c.d));
    k = (k + 1) & 1023;
  }
}

BENCHMARK(BM_SpheroidAlpha5Cold);
BENCHMARK(BM_SpheroidAlpha5Warm);
BENCHMARK(BM_RodAlpha5Cold);
BENCHMARK(BM_RodAlpha5Warm);
BENCHMARK(BM_SphereCold);
BENCHMARK(BM_PrefilterAlpha5);

}  // namespace

BENCHMARK_MAIN();
