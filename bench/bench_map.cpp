// Benchmarks of the steady solver on calibrated states and of `granlc map` (docs/performance.md).
// In-process, file I/O excluded (the table is read once), automatic L and the stability
// check included; medians of --repeat runs. Pause background work first.
//   points : calibrated steady states from their default start (the table's director):
//            α 3 μp 0.01; the sharpest point the table holds (its largest α, μp 0.001);
//            α 7 μp 0.001 where the table reaches it; the uncalibrated default
//   newton : Newton alone (no L search, no stability check) from the converged state at
//            L = 24 … 256, α 3 μp 0.01: the cost per L
//   map    : an N × N map over the table's α range × μp 0.001–100 on --threads threads
//   point  : one calibrated point (--alpha, --mu) --repeat times (for profiling)
// Usage: bench_map [points|newton|map|point|all] [--table FILE] [--repeat 3] [--grid 40] [--threads 2]
//                  [--alpha A --mu M]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "calibration/CalibrationTable.hpp"
#include "map/RegimeMap.hpp"
#include "solver/SmoluchowskiSolver.hpp"
#include "solver/steady/SteadyStateSolver.hpp"

using namespace granlc;

namespace {
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

solver::SolveConfig calibrated(const calibration::CalibrationTable& t, const std::string& path, double alpha, double mu) {
  solver::SolveConfig c;
  c.shape = t.solverShape();
  c.alpha = alpha;
  c.mu = mu;
  c.calibration = path;
  t.apply(c, false, false);
  return c;
}

void timeSolve(const char* what, const solver::SolveConfig& c, int repeat, double target) {
  std::vector<double> wall;
  solver::SolveResult r;
  for (int i = 0; i < repeat; ++i) {
    r = solver::SmoluchowskiSolver(c).solve();
    wall.push_back(r.seconds);
  }
  std::printf("%-34s %s L = %3d S2 = %.6f eta = %7.3f  median %.4f s (target %.3f s; ratio %.2f)  [%s]\n", what,
              solver::toString(r.steady.status).c_str(), r.L, r.observables.order.S2, r.observables.order.eta_deg,
              median(wall), target, median(wall) / target, r.steady.method.c_str());
}

void points(const calibration::CalibrationTable& t, const std::string& path, int repeat) {
  timeSolve("calibrated alpha 3, mu 0.01", calibrated(t, path, 3.0, 0.01), repeat, 0.05);
  const double amax = t.alphaMax();
  char label[64];
  std::snprintf(label, sizeof label, "calibrated alpha %g, mu 0.001", amax);
  timeSolve(label, calibrated(t, path, amax, 0.001), repeat, 0.05);
  if (amax >= 7.0) timeSolve("calibrated alpha 7, mu 0.001", calibrated(t, path, 7.0, 0.001), repeat, 0.05);
  else std::printf("calibrated alpha 7, mu 0.001: not run, the table ends at alpha %g\n", amax);
  solver::SolveConfig c = calibrated(t, path, 3.0, 0.01);
  c.initial_angle = 0.0;  // the old default start: Newton lands on a saddle first
  timeSolve("calibrated alpha 3, mu 0.01, eta0 0", c, repeat, 0.05);
  timeSolve("uncalibrated default", solver::SolveConfig{}, repeat, 0.3);
}

void newton(const calibration::CalibrationTable& t, const std::string& path, int repeat) {
  solver::SolveConfig c = calibrated(t, path, 3.0, 0.01);
  const solver::SolveResult ref = solver::SmoluchowskiSolver(c).solve();
  solver::SphericalHarmonicBasis refBasis(ref.L, ref.symmetry);
  for (int L : {24, 32, 48, 64, 96, 128, 192, 256}) {
    solver::SmoluchowskiProblem problem(c.model(L), L, ref.symmetry);
    problem.useSparsePreconditioner(true);
    const auto y0 = solver::SphericalHarmonicBasis::convert(refBasis, ref.coeffs.data(), problem.basis());
    solver::SteadyOptions so;
    so.method = solver::SteadyOptions::Method::Kinsol;
    so.check_stability = false;
    std::vector<double> wall;
    solver::SteadyResult sr;
    for (int i = 0; i < repeat; ++i) {
      const double t0 = now();
      sr = solver::SteadyStateSolver(so).run(problem, y0);
      wall.push_back(now() - t0);
    }
    std::printf("newton L = %3d (%6zu unknowns): median %.4f s, %ld Newton iterations, %s\n", L, problem.size(),
                median(wall), sr.kinsol.iterations, solver::toString(sr.status).c_str());
  }
}

void mapGrid(const calibration::CalibrationTable& t, const std::string& path, int n, int threads) {
  map::MapConfig c;
  c.calibration = path;
  c.alpha = std::to_string(t.alphaMin()) + ":" + std::to_string(t.alphaMax()) + ":" + std::to_string(n);
  c.mu = "0.001:100:" + std::to_string(n);
  c.threads = threads;
  const map::RegimeMap m(c, t);
  std::vector<char> done;
  std::vector<map::MapPoint> pts;
  const double t0 = now();
  m.run(done, pts, {}, {});
  const double total = now() - t0;
  int slow = 0;
  double slowSeconds = 0.0, maxPoint = 0.0;
  std::vector<double> per;
  for (const auto& p : pts) {
    const double s = p.up.seconds + p.down.seconds;
    per.push_back(s);
    maxPoint = std::max(maxPoint, s);
    if (p.state == "tumbling" || p.state == "wagging" || s > 0.5) {
      ++slow;
      slowSeconds += s;
    }
  }
  std::printf("map %d x %d (alpha %g-%g, mu 0.001-100, both sweeps) on %d threads: %.2f s (target 60 s; ratio %.2f)\n", n,
              n, t.alphaMin(), t.alphaMax(), threads, total, total / 60.0);
  std::printf("  per point (both sweeps): median %.4f s, max %.3f s; tumbling/wagging or > 0.5 s: %d points, %.2f s\n",
              median(per), maxPoint, slow, slowSeconds);
}
}  // namespace

int main(int argc, char** argv) {
  std::string what = "all", table = std::string(GRANLC_SOURCE_DIR) + "/data/calibration-spheroids.h5";
  int repeat = 3, grid = 40, threads = 2;
  double alpha = 3.0, mu = 0.01;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--table" && i + 1 < argc) table = argv[++i];
    else if (a == "--repeat" && i + 1 < argc) repeat = std::atoi(argv[++i]);
    else if (a == "--grid" && i + 1 < argc) grid = std::atoi(argv[++i]);
    else if (a == "--threads" && i + 1 < argc) threads = std::atoi(argv[++i]);
    else if (a == "--alpha" && i + 1 < argc) alpha = std::atof(argv[++i]);
    else if (a == "--mu" && i + 1 < argc) mu = std::atof(argv[++i]);
    else what = a;
  }
  const auto t = calibration::CalibrationTable::read(table);
  if (what == "points" || what == "all") points(t, table, repeat);
  if (what == "newton" || what == "all") newton(t, table, repeat);
  if (what == "map" || what == "all") mapGrid(t, table, grid, threads);
  if (what == "point") timeSolve("calibrated point", calibrated(t, table, alpha, mu), repeat, 0.05);
  return 0;
}
