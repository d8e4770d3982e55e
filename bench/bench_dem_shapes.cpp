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

int main(int argc, char** argv) {
  double alpha = 5.0, skin = 0.3, prepareStrain = 2.0, margin = DemConfig{}.candidate_margin;
  std::string state, fromRun, newtonTol;
  bool shapesOnly = false;
  int threads = 1, repeats = 5;
  int grains = 2000;
  long steps = 2000;
  std::string shape = "spheroid";
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--alpha") && a + 1 < argc) alpha = std::stod(argv[++a]);
    if (!std::strcmp(argv[a], "--grains") && a + 1 < argc) grains = std::stoi(argv[++a]);
    if (!std::strcmp(argv[a], "--steps") && a + 1 < argc) steps = std::stol(argv[++a]);
    if (!std::strcmp(argv[a], "--shape") && a + 1 < argc) shape = argv[++a];
    if (!std::strcmp(argv[a], "--skin") && a + 1 < argc) skin = std::stod(argv[++a]);
    if (!std::strcmp(argv[a], "--candidate-margin") && a + 1 < argc) margin = std::stod(argv[++a]);
    if (!std::strcmp(argv[a], "--from-run") && a + 1 < argc) fromRun = argv[++a];
    if (!std::strcmp(argv[a], "--newton-tolerance") && a + 1 < argc) newtonTol = argv[++a];
    if (!std::strcmp(argv[a], "--prepare-strain") && a + 1 < argc) prepareStrain = std::stod(argv[++a]);
    if (!std::strcmp(argv[a], "--state") && a + 1 < argc) state = argv[++a];
    if (!std::strcmp(argv[a], "--shapes-only")) shapesOnly = true;
    if (!std::strcmp(argv[a], "--threads") && a + 1 < argc) threads = std::max(1, std::stoi(argv[++a]));
    if (!std::strcmp(argv[a], "--repeats") && a + 1 < argc) repeats = std::max(1, std::stoi(argv[++a]));
  }
  omp_set_num_threads(1);
  DemConfig c;
  c.shape = shape;
  c.alpha = alpha;
  c.grains = grains;
  c.skin = skin;
  c.candidate_margin = margin;
  c.mode = "stress";
  c.compress_tol = 0.05;
  c.strain_end = 1e9;
  c.strain_stats = 1e9 - 1;
  c.snapshots = 0;
  const auto w0 = std::chrono::steady_clock::now();
  std::unique_ptr<DemSimulation> simp;
  const bool resume = !fromRun.empty() || (!state.empty() && std::filesystem::exists(state));
  if (!fromRun.empty()) {  // the run's configuration, as stored in its checkpoint
    CheckpointData ck = Checkpoint::read(fromRun);
    // --newton-tolerance: the stored state continued with another detection tolerance
    // (a numerical parameter; the checkpoint's own value is replaced for the comparison)
    if (!newtonTol.empty()) ck.config["newton-tolerance"] = newtonTol;
    DemConfig rc;
    granlc::ParameterSet ps("dem");
    rc.describe(ps);
    for (const auto& [key, text] : ck.config)
      if (ps.find(key)) ps.set(key, text);
    rc.candidate_margin = margin;
    rc.threads = 1;
    c = rc;
    alpha = c.alpha;
    grains = c.grains;
    skin = c.skin;
    shape = c.shape;
    simp = std::make_unique<DemSimulation>(c, ck);
  } else if (resume) {
    simp = std::make_unique<DemSimulation>(c, Checkpoint::read(state));
  } else {
    simp = std::make_unique<DemSimulation>(c);
    while (simp->stage() != DemStage::Shear) simp->advance();
    while (simp->strain() < prepareStrain) simp->advance();
    if (!state.empty()) simp->writeCheckpoint(state);
  }
  DemSimulation& sim = *simp;
  const double prep = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  const auto& st = sim.engine().contactStatistics();
  std::printf("%s alpha %.3g, N %d, skin %.2g: %s in %.0f s (%ld steps, strain %.2f), phi %.4f, dt %.3g, "
              "coordination %.2f, %.1f listed pairs per grain\n",
              shape.c_str(), alpha, grains, skin, resume ? "resumed" : "prepared", prep,
              static_cast<long>(sim.steps()), sim.strain(), sim.packingFraction(),
              sim.dt(), 2.0 * static_cast<double>(st.contacts) / grains,
              static_cast<double>(sim.engine().neighbors().pairCount()) / grains);
  // spheres at the same N and φ (constant volume), prepared before any timing
  std::unique_ptr<DemSimulation> sph;
  if (!shapesOnly) {
    DemConfig s;
    s.grains = grains;
    s.mode = "volume";
    s.phi = sim.packingFraction();
    s.compress_rate = 0.1;
    s.strain_end = 1e9;
    s.strain_stats = 1e9 - 1;
    s.snapshots = 0;
    sph = std::make_unique<DemSimulation>(s);
    while (sph->stage() != DemStage::Shear) sph->advance();
    for (int k = 0; k < 500; ++k) sph->advance();
  }
  const auto b0 = sim.engine().builds();
  const std::size_t cb0 = sim.engine().shapeForces()->candidates().builds();
  std::vector<double> shapeWall, shapeCpu, sphereCpu, ratio;
  double detections = 0.0, iterations = 0.0;
  for (int r = 0; r < repeats; ++r) {
    omp_set_num_threads(threads);
    const Timing shaped = timeSteps(sim, steps);
    omp_set_num_threads(1);
    const ShapeLoopStatistics& ss = sim.engine().shapeForces()->shapeStatistics();  // last step's
    detections += static_cast<double>(ss.detections);
    iterations += static_cast<double>(ss.newtonIterations);
    shapeWall.push_back(shaped.nsPerParticleStep);
    shapeCpu.push_back(shaped.cpuNsPerParticleStep);
    std::printf("  block %d: shapes %.0f ns per particle-step (CPU %.0f)", r + 1, shaped.nsPerParticleStep,
                shaped.cpuNsPerParticleStep);
    if (sph) {
      const Timing sphere = timeSteps(*sph, steps * 4);
      sphereCpu.push_back(sphere.cpuNsPerParticleStep);
      ratio.push_back(shaped.cpuNsPerParticleStep / sphere.cpuNsPerParticleStep);
      std::printf(", spheres %.0f ns (CPU %.0f), ratio %.2f", sphere.nsPerParticleStep, sphere.cpuNsPerParticleStep,
                  ratio.back());
    }
    std::printf("\n");
  }
  std::printf("  %d x %ld shear steps on %d thread(s): median %.0f ns per particle-step (CPU %.0f), %llu neighbour "
              "builds, Newton detections per grain %.2f, Newton steps per detection %.2f (at the blocks' last steps), "
              "failures %zu\n"
              "  candidate list (margin %.3g): %.1f pairs per grain, %zu builds\n",
              repeats, steps, threads, median(shapeWall), median(shapeCpu),
              static_cast<unsigned long long>(sim.engine().builds() - b0), detections / repeats / grains,
              detections > 0 ? iterations / detections : 0.0, sim.engine().totalNewtonFailures(), margin,
              static_cast<double>(sim.engine().shapeForces()->candidates().size()) / grains,
              sim.engine().shapeForces()->candidates().builds() - cb0);
  if (!sph) return 0;
  std::printf("spheres, same N and phi %.4f: median %.0f ns per particle-step (CPU)\n", sim.packingFraction(),
              median(sphereCpu));
  std::printf("ratio shape/sphere %.2f (median of %d blocks; target <= 8), absolute %.2f us (median CPU; target <= 3 us; "
              "LIGGGHTS ~18 us)\n",
              median(ratio), repeats, median(shapeCpu) * 1e-3);
  return 0;
}
