// Cost of the DEM contact force loop (SphereContact + Hertz–Mindlin + history + stress
// statistics) per particle and step, on a dense packing of N = 2048 polydisperse spheres
// (radii uniform in [0.4, 0.6], jittered simple-cubic lattice at φ ≈ 0.66, so each grain
// overlaps most of its 6 lattice neighbours slightly; the half list holds every pair within r_i + r_j + skin,
// ~12 partners per grain in total). Lees–Edwards box with a non-zero offset and shear rate.
// Counter "ns_per_particle_step"; compare LAMMPS pair granular hertz/material + mindlin,
// ~190 ns per particle-step for its whole step (target here: ≲ 60–80 ns for the force loop).
//   OMP_WAIT_POLICY=passive build/bench/bench_dem_forces --benchmark_repetitions=3
// On a machine with more runnable threads than cores, libgomp's default spin-waiting at the
// loop's barriers makes the 2-thread run up to ~80× slower (measured 22 ms vs 0.21 ms per
// step at load 4 on 2 cores); OMP_WAIT_POLICY=passive (read at program load) avoids it.
#include <benchmark/benchmark.h>

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "dem/forces/SpherePairs.hpp"
#include "dem/LeesEdwardsBox.hpp"
#include "dem/contact/MaterialParams.hpp"
#include "dem/Particles.hpp"

using namespace granlc::dem;

namespace {

struct Packing {
  Particles p;
  LeesEdwardsBox box{Vec3(1, 1, 1), 0.0};
  std::vector<std::uint32_t> offsets, neighbors;
  double phi = 0.0, contactsPerGrain = 0.0, neighborsPerGrain = 0.0;
};

Packing makePacking(std::size_t nx, std::size_t ny, std::size_t nz, double phi, double skin) {
  Packing pk;
  const std::size_t n = nx * ny * nz;
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  pk.p.resize(n);
  double vol = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = 0.4 + 0.2 * U(rng);
    pk.p.radius[i] = r;
    pk.p.mass[i] = 4.0 / 3.0 * std::numbers::pi * r * r * r;
    pk.p.inertia[i] = Vec3::Constant(0.4 * pk.p.mass[i] * r * r);
    pk.p.semiAxes[i] = Vec3::Constant(r);
    pk.p.id[i] = i;
    vol += pk.p.mass[i];
  }
  // Lattice spacing for the target φ.
  const double a = std::cbrt(vol / phi / static_cast<double>(n));
  pk.box = LeesEdwardsBox(Vec3(a * static_cast<double>(nx), a * static_cast<double>(ny), a * static_cast<double>(nz)),
                          0.1, 0.37 * a * static_cast<double>(nx));
  pk.phi = vol / pk.box.volume();
  std::size_t i = 0;
  for (std::size_t ix = 0; ix < nx; ++ix)
    for (std::size_t iy = 0; iy < ny; ++iy)
      for (std::size_t iz = 0; iz < nz; ++iz, ++i) {
        pk.p.x[i] = Vec3((static_cast<double>(ix) + 0.5 + 0.04 * (U(rng) - 0.5)) * a,
                         (static_cast<double>(iy) + 0.5 + 0.04 * (U(rng) - 0.5)) * a,
                         (static_cast<double>(iz) + 0.5 + 0.04 * (U(rng) - 0.5)) * a);
        pk.p.v[i] = Vec3(pk.box.streamingVelocity(pk.p.x[i].y()), 0, 0) + 0.01 * Vec3(U(rng), U(rng), U(rng));
        pk.p.omega[i] = 0.01 * Vec3(U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5);
      }
  // O(N²) half list with minimum images.
  pk.offsets.assign(n + 1, 0);
  std::size_t touching = 0;
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t j = k + 1; j < n; ++j) {
      Vec3 d = pk.p.x[j] - pk.p.x[k];
      pk.box.minimumImage(d);
      const double rs = pk.p.radius[k] + pk.p.radius[j];
      if (d.norm() < rs + skin) {
        pk.neighbors.push_back(static_cast<std::uint32_t>(j));
        if (d.norm() < rs) ++touching;
      }
    }
    pk.offsets[k + 1] = static_cast<std::uint32_t>(pk.neighbors.size());
  }
  pk.contactsPerGrain = 2.0 * static_cast<double>(touching) / static_cast<double>(n);
  pk.neighborsPerGrain = 2.0 * static_cast<double>(pk.neighbors.size()) / static_cast<double>(n);
  return pk;
}

Packing& packing() {
  static Packing pk = makePacking(8, 32, 8, 0.66, 0.3);  // N = 2048
  return pk;
}

void BM_ForceLoop(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  omp_set_num_threads(threads);
  Packing& pk = packing();
  const auto params = HertzMindlinContact::Params::fromMaterial(MaterialParams::fromKappa(2150.0), 0.1, 0.5);
  ContactForceLoop loop(params);
  const auto view = PairListView::of(pk.offsets, pk.neighbors, 1);
  const double dt = 1e-4;
  loop.compute(pk.p, pk.box, view, dt);
  for (auto _ : state) {
    loop.compute(pk.p, pk.box, view, dt);
    benchmark::DoNotOptimize(pk.p.force.data());
    benchmark::ClobberMemory();
  }
  const double n = static_cast<double>(pk.p.size());
  state.counters["ns_per_particle_step"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * n, benchmark::Counter::kIsRate | benchmark::Counter::kInvert,
      benchmark::Counter::kIs1000);
  state.counters["N"] = n;
  state.counters["phi"] = pk.phi;
  state.counters["contacts_per_grain"] = 2.0 * static_cast<double>(loop.statistics().contacts) / n;
  state.counters["neighbors_per_grain"] = pk.neighborsPerGrain;
  state.counters["sliding_fraction"] =
      static_cast<double>(loop.statistics().sliding) / static_cast<double>(std::max<std::size_t>(1, loop.statistics().contacts));
  state.counters["threads"] = threads;
}

}  // namespace

BENCHMARK(BM_ForceLoop)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
