// Speed of the whole DEM step (dem/DemSimulation::advance in the shear stage: Verlet,
// neighbour list, contact forces, barostat-free constant volume, sampling) on N = 2048
// dense sheared polydisperse spheres (φ = 0.6, μp = 0.5, e = 0.1, κ = 2000 as the LAMMPS
// benchmark of bench/lammps/in.shear_spheres; γ̇ = 0.1; dt = 5e-4), with 1 and 2
// OpenMP threads: steps/s, ns per particle-step and the 2-thread speed-up.
//
//   bench_dem_step [--steps N] [--max-threads 1|2] [--skin S] [--paper]
// --paper also times the paper protocol with spheres (N = 2000, stress mode, γ = 30 at
// I = 0.1, all defaults of `granlc dem`): a long run (hours), for the lead.
#include <omp.h>

#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstring>
#include <string>

#include "dem/DemConfig.hpp"
#include "dem/DemSimulation.hpp"

using namespace granlc::dem;

namespace {

double gSkin = 0.3;

DemConfig denseConfig() {
  DemConfig c;
  c.skin = gSkin;
  c.grains = 2048;
  c.mode = "volume";
  c.phi = 0.6;
  c.kappa = 2000.0;
  c.mu = 0.5;
  c.restitution = 0.1;
  c.shear_rate = 0.1;
  c.dt = 5e-4;
  c.compress_rate = 0.05;
  c.strain_end = 1e4;  // never reached (and within the 1e6 time-series rows at sample-strain 0.01)
  c.max_grain_steps = 1e18;  // (the cost limit would refuse the never-reached strain-end)
  c.strain_stats = 1e4 - 1;
  c.snapshots = 0;
  c.sample_strain = 0.01;
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  long steps = 20000;
  bool paper = false;
  int maxThreads = 2;
  double skin = DemConfig{}.skin;
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--steps") && a + 1 < argc) steps = std::stol(argv[++a]);
    if (!std::strcmp(argv[a], "--paper")) paper = true;
    if (!std::strcmp(argv[a], "--max-threads") && a + 1 < argc) maxThreads = std::stoi(argv[++a]);
    if (!std::strcmp(argv[a], "--skin") && a + 1 < argc) skin = std::stod(argv[++a]);
  }
  gSkin = skin;
  omp_set_num_threads(1);
  DemSimulation prepared(denseConfig());
  while (prepared.stage() != DemStage::Shear) prepared.advance();
  for (int s = 0; s < 2000; ++s) prepared.advance();  // develop the shear flow a little
  const CheckpointData start = prepared.checkpointData();
  std::printf("skin %.3g, %.1f listed pairs per grain\n", skin,
              static_cast<double>(prepared.engine().neighbors().pairCount()) / 2048.0);
  std::printf("N = 2048 dense sheared spheres: phi %.4f, %zu contacts, coordination %.2f, P_yy %.3g\n",
              prepared.packingFraction(), prepared.engine().forces().statistics().contacts,
              2.0 * static_cast<double>(prepared.engine().forces().statistics().contacts) / 2048.0,
              prepared.engine().pressureYY());
  double rate[3] = {0, 0, 0};
  for (int threads : {1, 2}) {
    if (threads > maxThreads) break;
    omp_set_num_threads(threads);
    DemConfig c = denseConfig();
    c.threads = threads;
    DemSimulation sim(c, start);
    const auto b0 = sim.engine().builds();
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    for (long s = 0; s < steps; ++s) sim.advance();
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC / threads;
    std::printf("  (CPU time per thread %.2f s: %.0f steps/s if the cores were not shared)\n", cpu,
                static_cast<double>(steps) / cpu);
    rate[threads] = static_cast<double>(steps) / secs;
    std::printf("%d thread(s): %ld steps in %.2f s = %.0f steps/s, %.1f ns per particle-step, %llu neighbour builds, "
                "P_yy %.3g, coordination %.2f\n",
                threads, steps, secs, rate[threads], 1e9 * secs / (static_cast<double>(steps) * 2048.0),
                static_cast<unsigned long long>(sim.engine().builds() - b0), sim.engine().pressureYY(),
                2.0 * static_cast<double>(sim.engine().forces().statistics().contacts) / 2048.0);
  }
  if (maxThreads >= 2) std::printf("2-thread speed-up: %.2f\n", rate[2] / rate[1]);
  std::printf("against LAMMPS (~2600 steps/s on one thread here, bench/lammps/compare.sh measures it): %.2fx\n",
              rate[1] / 2600.0);
  if (paper) {
    omp_set_num_threads(1);
    DemConfig c;  // the defaults are the paper protocol
    const auto t0 = std::chrono::steady_clock::now();
    DemSimulation sim(c);
    sim.run(DemRunControl{});
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("paper protocol (N = 2000 spheres, strain 30 at I = 0.1, stress mode): %lld steps, %.0f s wall "
                "(%.2f h), %.0f steps/s\n",
                static_cast<long long>(sim.steps()), secs, secs / 3600.0, static_cast<double>(sim.steps()) / secs);
  }
  return 0;
}
