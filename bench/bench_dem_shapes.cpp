// Speed of the DEM step with non-spherical grains (docs/dem-shapes.md): dense sheared
// prolate spheroids (α = 5 by default, N = 2000, constant normal stress P = 1 at I = 0.1,
// μp = 0.5, e = 0.1, the `granlc dem` defaults otherwise), one thread: ns per particle-step
// of DemSimulation::advance in the shear stage, and the same for polydisperse spheres at
// the same N and φ (constant volume), with their ratio (target ≤ 8) and the absolute
// target ≤ 3 µs (LIGGGHTS's superquadric model: ≈ 18 µs on this machine, docs/dem-shapes.md).
//
// The timing is taken in the sheared state, after --prepare-strain of shear (default 2: φ
// and the contact number have settled; right after the compression φ is still ≈ 0.43 at
// α = 5). Preparing takes ≈ 15 min at N = 2000; with --state FILE the prepared state is
// written there as a checkpoint on the first run and resumed from on later runs (the same
// options and build; a mismatching file is refused by the checkpoint reader).
//
//   bench_dem_shapes [--alpha A] [--grains N] [--steps S] [--shape spheroid|rod] [--skin S]
//                    [--candidate-margin M] [--from-run CHECKPOINT]
// --from-run: time the state of a `granlc dem` checkpoint (e.g. a dense validation run,
// bench/dem_validation.sh) with that run's own configuration instead of preparing one.
//                    [--prepare-strain G] [--state FILE] [--shapes-only] [--threads T]
//                    [--repeats R]
// (--threads: OpenMP threads of the timed shear steps; preparation and spheres use one.)
// --repeats R (default 5): R blocks of --steps shape steps, each followed by a block of
// spheres (4 × --steps steps), alternating so that both see the same machine; the figures
// printed are medians over the blocks, the ratio the median of the per-block ratios (this
// VM's speed drifts by ±30 % between seconds, docs/dem-shapes.md "Performance").
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/ParameterSet.hpp"
#include "dem/io/Checkpoint.hpp"
#include "dem/DemConfig.hpp"
#include "dem/DemSimulation.hpp"

using namespace granlc::dem;

namespace {

struct Timing {
  double nsPerParticleStep = 0.0, cpuNsPerParticleStep = 0.0;
};

Timing timeSteps(DemSimulation& sim, long steps) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  for (long s = 0; s < steps; ++s) sim.advance();
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  const double ps = static_cast<double>(steps) * static_cast<double>(sim.engine().particles().size());
  return {1e9 * secs / ps, 1e9 * cpu / ps};
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0.0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

struct Options {
  double alpha = 5.0, skin = 0.3, prepareStrain = 2.0, margin = DemConfig{}.candidate_margin;
  std::string state, fromRun, newtonTol;
  bool shapesOnly = false;
  int threads = 1, repeats = 5;
  int grains = 2000;
  long steps = 2000;
  std::string shape = "spheroid";
};

Options parseOptions(int argc, char** argv) {
  Options o;
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--alpha") && a + 1 < argc) o.alpha = std::stod(argv[++a]);
    if (!std::strcmp(argv[a], "--grains") && a + 1 < argc) o.grains = std::stoi(argv[++a]);
    if (!std::strcmp(argv[a], "--steps") && a + 1 < argc) o.steps = std::stol(argv[++a]);
    if (!std::strcmp(argv[a], "--shape") && a + 1 < argc) o.shape = argv[++a];
    if (!std::strcmp(argv[a], "--skin") && a + 1 < argc) o.skin = std::stod(argv[++a]);
    if (!std::strcmp(argv[a], "--candidate-margin") && a + 1 < argc) o.margin = std::stod(argv[++a]);
    if (!std::strcmp(argv[a], "--from-run") && a + 1 < argc) o.fromRun = argv[++a];
    if (!std::strcmp(argv[a], "--newton-tolerance") && a + 1 < argc) o.newtonTol = argv[++a];
    if (!std::strcmp(argv[a], "--prepare-strain") && a + 1 < argc) o.prepareStrain = std::stod(argv[++a]);
    if (!std::strcmp(argv[a], "--state") && a + 1 < argc) o.state = argv[++a];
    if (!std::strcmp(argv[a], "--shapes-only")) o.shapesOnly = true;
    if (!std::strcmp(argv[a], "--threads") && a + 1 < argc) o.threads = std::max(1, std::stoi(argv[++a]));
    if (!std::strcmp(argv[a], "--repeats") && a + 1 < argc) o.repeats = std::max(1, std::stoi(argv[++a]));
  }
  return o;
}

// The sheared shape state to time: from a run's checkpoint (--from-run, its configuration;
// o is updated to it), from a saved state (--state, if it exists) or prepared here (insertion,
// compression, shear to --prepare-strain; saved to --state if given).
std::unique_ptr<DemSimulation> prepareShapes(Options& o, bool& resumed) {
  DemConfig c;
  c.shape = o.shape;
  c.alpha = o.alpha;
  c.grains = o.grains;
  c.skin = o.skin;
  c.candidate_margin = o.margin;
  c.mode = "stress";
  c.compress_tol = 0.05;
  c.strain_end = 1e4;  // never reached (and within the 1e6 time-series rows at sample-strain 0.01)
  c.max_grain_steps = 1e18;  // (the cost limit would refuse the never-reached strain-end)
  c.strain_stats = 1e4 - 1;
  c.snapshots = 0;
  resumed = !o.fromRun.empty() || (!o.state.empty() && std::filesystem::exists(o.state));
  if (!o.fromRun.empty()) {  // the run's configuration, as stored in its checkpoint
    CheckpointData ck = Checkpoint::read(o.fromRun);
    // --newton-tolerance: the stored state continued with another detection tolerance
    // (a numerical parameter; the checkpoint's own value is replaced for the comparison)
    if (!o.newtonTol.empty()) ck.config["newton-tolerance"] = o.newtonTol;
    DemConfig rc;
    granlc::ParameterSet ps("dem");
    rc.describe(ps);
    for (const auto& [key, text] : ck.config)
      if (ps.find(key)) ps.set(key, text);
    rc.candidate_margin = o.margin;
    rc.threads = 1;
    o.alpha = rc.alpha;
    o.grains = rc.grains;
    o.skin = rc.skin;
    o.shape = rc.shape;
    return std::make_unique<DemSimulation>(rc, ck);
  }
  if (resumed) return std::make_unique<DemSimulation>(c, Checkpoint::read(o.state));
  auto sim = std::make_unique<DemSimulation>(c);
  while (sim->stage() != DemStage::Shear) sim->advance();
  while (sim->strain() < o.prepareStrain) sim->advance();
  if (!o.state.empty()) sim->writeCheckpoint(o.state);
  return sim;
}

// Spheres at the same N and φ (constant volume), sheared 500 steps, prepared before any timing.
std::unique_ptr<DemSimulation> prepareSpheres(int grains, double phi) {
  DemConfig s;
  s.grains = grains;
  s.mode = "volume";
  s.phi = phi;
  s.compress_rate = 0.1;
  s.strain_end = 1e4;  // never reached (and within the 1e6 time-series rows at sample-strain 0.01)
  s.max_grain_steps = 1e18;
  s.strain_stats = 1e4 - 1;
  s.snapshots = 0;
  auto sph = std::make_unique<DemSimulation>(s);
  while (sph->stage() != DemStage::Shear) sph->advance();
  for (int k = 0; k < 500; ++k) sph->advance();
  return sph;
}

struct Blocks {
  std::vector<double> shapeWall, shapeCpu, sphereCpu, ratio;
  double detections = 0.0, iterations = 0.0;
};

// `repeats` timing blocks, shapes on o.threads threads then spheres (4× the steps) on one.
Blocks timeBlocks(const Options& o, DemSimulation& sim, DemSimulation* sph) {
  Blocks b;
  for (int r = 0; r < o.repeats; ++r) {
    omp_set_num_threads(o.threads);
    const Timing shaped = timeSteps(sim, o.steps);
    omp_set_num_threads(1);
    const ShapeLoopStatistics& ss = sim.engine().shapeForces()->shapeStatistics();  // last step's
    b.detections += static_cast<double>(ss.detections);
    b.iterations += static_cast<double>(ss.newtonIterations);
    b.shapeWall.push_back(shaped.nsPerParticleStep);
    b.shapeCpu.push_back(shaped.cpuNsPerParticleStep);
    std::printf("  block %d: shapes %.0f ns per particle-step (CPU %.0f)", r + 1, shaped.nsPerParticleStep,
                shaped.cpuNsPerParticleStep);
    if (sph) {
      const Timing sphere = timeSteps(*sph, o.steps * 4);
      b.sphereCpu.push_back(sphere.cpuNsPerParticleStep);
      b.ratio.push_back(shaped.cpuNsPerParticleStep / sphere.cpuNsPerParticleStep);
      std::printf(", spheres %.0f ns (CPU %.0f), ratio %.2f", sphere.nsPerParticleStep, sphere.cpuNsPerParticleStep,
                  b.ratio.back());
    }
    std::printf("\n");
  }
  return b;
}

int main(int argc, char** argv) {
  Options o = parseOptions(argc, argv);
  omp_set_num_threads(1);
  const auto w0 = std::chrono::steady_clock::now();
  bool resumed = false;
  std::unique_ptr<DemSimulation> simp = prepareShapes(o, resumed);
  DemSimulation& sim = *simp;
  const double prep = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  const auto& st = sim.engine().contactStatistics();
  std::printf("%s alpha %.3g, N %d, skin %.2g: %s in %.0f s (%ld steps, strain %.2f), phi %.4f, dt %.3g, "
              "coordination %.2f, %.1f listed pairs per grain\n",
              o.shape.c_str(), o.alpha, o.grains, o.skin, resumed ? "resumed" : "prepared", prep,
              static_cast<long>(sim.steps()), sim.strain(), sim.packingFraction(),
              sim.dt(), 2.0 * static_cast<double>(st.contacts) / o.grains,
              static_cast<double>(sim.engine().neighbors().pairCount()) / o.grains);
  std::unique_ptr<DemSimulation> sph = o.shapesOnly ? nullptr : prepareSpheres(o.grains, sim.packingFraction());
  const auto b0 = sim.engine().builds();
  const std::size_t cb0 = sim.engine().shapeForces()->candidates().builds();
  const Blocks b = timeBlocks(o, sim, sph.get());
  std::printf("  %d x %ld shear steps on %d thread(s): median %.0f ns per particle-step (CPU %.0f), %llu neighbour "
              "builds, Newton detections per grain %.2f, Newton steps per detection %.2f (at the blocks' last steps), "
              "failures %zu\n"
              "  candidate list (margin %.3g): %.1f pairs per grain, %zu builds\n",
              o.repeats, o.steps, o.threads, median(b.shapeWall), median(b.shapeCpu),
              static_cast<unsigned long long>(sim.engine().builds() - b0), b.detections / o.repeats / o.grains,
              b.detections > 0 ? b.iterations / b.detections : 0.0, sim.engine().totalNewtonFailures(), o.margin,
              static_cast<double>(sim.engine().shapeForces()->candidates().size()) / o.grains,
              sim.engine().shapeForces()->candidates().builds() - cb0);
  if (!sph) return 0;
  std::printf("spheres, same N and phi %.4f: median %.0f ns per particle-step (CPU)\n", sim.packingFraction(),
              median(b.sphereCpu));
  std::printf("ratio shape/sphere %.2f (median of %d blocks; target <= 8), absolute %.2f us (median CPU; target <= 3 us; "
              "LIGGGHTS ~18 us)\n",
              median(b.ratio), o.repeats, median(b.shapeCpu) * 1e-3);
  return 0;
}
