// Steady-state benchmarks of `granlc solve` (docs/performance.md).
//   default : the default steady state (spheroids α = 5, φ = 0.6, tube D̃_r, screened-Jeffery
//             drive) at the L its 1e-8 tail needs: wall time, steps, rhs evaluations,
//             median of --repeat runs (one thread).
//   grid    : an N × N grid over α ∈ [1.5, 7] × φ ∈ [0.40, 0.65] with the default closures,
//             each at the L its tail needs, over --threads worker threads: total wall time.
// Usage: bench_solve [default|grid|all] [--repeat 3] [--grid 40] [--threads 2] [--l-max 256]
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "solver/SmoluchowskiSolver.hpp"

using namespace granlc::solver;

namespace {
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void runDefault(int repeat, int lmax) {
  std::vector<double> wall;
  SolveResult last;
  for (int i = 0; i < repeat; ++i) {
    SolveConfig c;
    c.l_max = lmax;
    last = SmoluchowskiSolver(c).solve();
    wall.push_back(last.seconds);
  }
  std::printf("default steady state: status %s, L = %d (%zu unknowns), tail %.2e, S2 = %.6f, eta = %.3f deg\n",
              toString(last.steady.status).c_str(), last.L, last.coeffs.size(), last.observables.tail,
              last.observables.order.S2, last.observables.order.eta_deg);
  std::printf("  wall time median of %d: %.3f s (target 0.050 s; ratio %.1f), steps %ld, rhs evaluations %ld\n", repeat,
              median(wall), median(wall) / 0.05, last.total_steps, last.total_rhs);
}

void runGrid(int n, int threads, int lmax) {
  std::atomic<int> next{0};
  std::mutex mu;
  int unresolved = 0, notSteady = 0;
  std::vector<double> perPoint;
  const auto t0 = std::chrono::steady_clock::now();
  auto worker = [&] {
    for (int k = next++; k < n * n; k = next++) {
      SolveConfig c;
      c.alpha = 1.5 + (7.0 - 1.5) * (k / n) / std::max(1, n - 1);
      c.phi = 0.40 + (0.65 - 0.40) * (k % n) / std::max(1, n - 1);
      c.l_max = lmax;
      const SolveResult r = SmoluchowskiSolver(c).solve();
      std::lock_guard<std::mutex> lock(mu);
      perPoint.push_back(r.seconds);
      if (r.observables.tail > c.tail_tol) ++unresolved;
      if (r.steady.status != granlc::solver::SteadyStatus::Steady) ++notSteady;
    }
  };
  std::vector<std::thread> pool;
  for (int i = 0; i < threads; ++i) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("grid %d x %d on %d threads: %.2f s total (target 60 s; ratio %.2f), median %.3f s/point, max %.3f s\n", n,
              n, threads, total, total / 60.0, median(perPoint), *std::max_element(perPoint.begin(), perPoint.end()));
  std::printf("  points under-resolved at l-max = %d: %d, not steady: %d\n", lmax, unresolved, notSteady);
}
}  // namespace

int main(int argc, char** argv) {
  std::string what = "all";
  int repeat = 3, grid = 40, threads = 2, lmax = 256;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto num = [&] { return i + 1 < argc ? std::atoi(argv[++i]) : 0; };
    if (a == "--repeat") repeat = num();
    else if (a == "--grid") grid = num();
    else if (a == "--threads") threads = num();
    else if (a == "--l-max") lmax = num();
    else what = a;
  }
  if (what == "default" || what == "all") runDefault(std::max(1, repeat), lmax);
  if (what == "grid" || what == "all") runGrid(std::max(1, grid), std::max(1, threads), lmax);
  return 0;
}
