// Cost of the rotational part of one time step (half kick + drift + half kick, the calls
// VelocityVerlet makes) for dense-run-sized sets of spheroids (α = 5), per grain and step:
// counter "per_grain_step" (seconds, CPU time, printed with an SI prefix, e.g. 100n = 100 ns). Arguments: N, OpenMP threads.
//   build/bench/bench_rotation --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <random>

#include <omp.h>

#include "dem/integrate/NoSquishRotation.hpp"
#include "dem/Particles.hpp"
#include "dem/integrate/SphereRotation.hpp"

using granlc::dem::NoSquishRotation;
using granlc::dem::Particles;
using granlc::dem::Quat;
using granlc::dem::Vec3;

namespace {

// N spheroids of aspect ratio α (closed-form moments, m = 1), random orientations, angular
// velocities of order γ̇ = 0.1 and torques of order 1 (a dense sheared packing's scale).
Particles grains(std::size_t n, double alpha) {
  Particles p;
  p.resize(n);
  std::mt19937_64 rng(42);
  std::normal_distribution<double> g(0.0, 1.0);
  const double a = 0.5 / std::cbrt(alpha), c = alpha * a;  // volume-equivalent d = 1
  for (std::size_t i = 0; i < n; ++i) {
    p.id[i] = i;
    p.mass[i] = 1.0;
    p.inertia[i] = Vec3((a * a + c * c) / 5.0, (a * a + c * c) / 5.0, 2.0 * a * a / 5.0);
    p.q[i] = Quat(g(rng), g(rng), g(rng), g(rng)).normalized();
    p.omega[i] = 0.1 * Vec3(g(rng), g(rng), g(rng));
    p.torque[i] = Vec3(g(rng), g(rng), g(rng));
  }
  return p;
}

void run(benchmark::State& state, NoSquishRotation::Splitting splitting, double alpha) {
  const auto n = static_cast<std::size_t>(state.range(0));
  omp_set_num_threads(static_cast<int>(state.range(1)));
  Particles p = grains(n, alpha);
  const NoSquishRotation rot(splitting);
  const double dt = 1e-4;
  for (auto _ : state) {
    rot.halfKick(p, dt);
    rot.drift(p, dt);
    rot.halfKick(p, dt);
    benchmark::DoNotOptimize(p.q.data());
    benchmark::ClobberMemory();
  }
  state.counters["per_grain_step"] = benchmark::Counter(
      static_cast<double>(n),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_NoSquishSpherical(benchmark::State& s) { run(s, NoSquishRotation::Splitting::Spherical, 5.0); }
void BM_NoSquishClassic(benchmark::State& s) { run(s, NoSquishRotation::Splitting::Classic, 5.0); }
// Asymmetric moments take the full A(h/2) B(h) A(h/2) S(h) path of the spherical splitting.
void BM_NoSquishSphericalAsymmetric(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  omp_set_num_threads(static_cast<int>(state.range(1)));
  Particles p = grains(n, 5.0);
  for (auto& I : p.inertia) I = Vec3(1.0, 2.0, 3.0) * 0.1;
  const NoSquishRotation rot;
  for (auto _ : state) {
    rot.halfKick(p, 1e-4);
    rot.drift(p, 1e-4);
    rot.halfKick(p, 1e-4);
    benchmark::DoNotOptimize(p.q.data());
    benchmark::ClobberMemory();
  }
  state.counters["per_grain_step"] = benchmark::Counter(
      static_cast<double>(n),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// Reference: SphereRotation on the same set treated as spheres.
void BM_SphereRotation(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  omp_set_num_threads(static_cast<int>(state.range(1)));
  Particles p = grains(n, 5.0);
  for (auto& I : p.inertia) I = Vec3::Constant(0.1);
  const granlc::dem::SphereRotation rot;
  for (auto _ : state) {
    rot.halfKick(p, 1e-4);
    rot.drift(p, 1e-4);
    rot.halfKick(p, 1e-4);
    benchmark::DoNotOptimize(p.q.data());
    benchmark::ClobberMemory();
  }
  state.counters["per_grain_step"] = benchmark::Counter(
      static_cast<double>(n),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK(BM_SphereRotation)->Args({2000, 1});
BENCHMARK(BM_NoSquishSpherical)->Args({2000, 1})->Args({20000, 1});
BENCHMARK(BM_NoSquishClassic)->Args({2000, 1})->Args({20000, 1});
BENCHMARK(BM_NoSquishSphericalAsymmetric)->Args({2000, 1});
BENCHMARK_MAIN();
