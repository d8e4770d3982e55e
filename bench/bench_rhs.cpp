// Cost of one right-hand-side evaluation of Eq. 1 against its floor: the two spherical-
// harmonic transforms it cannot avoid (one synthesis of f, one analysis of the flux).
// Prints the ratio rhs / (synthesis + analysis) per L as a counter "ratio_to_floor".
//   build/bench/bench_rhs --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <chrono>
#include <vector>

#include "solver/model/ExcludedVolumeKernel.hpp"
#include "solver/model/InitialState.hpp"
#include "solver/model/SmoluchowskiProblem.hpp"
#include "solver/SolveConfig.hpp"

using namespace granlc::solver;

namespace {
// The default case of `granlc solve` (SolveConfig's defaults: α = 5, φ = 0.6, spheroid-bp,
// tube D̃_r with C_D = 1, ν = 2, screened-Jeffery drive with η0 = 12°).
SmoluchowskiModel defaultModel(int L) { return SolveConfig{}.model(L); }

void BM_Rhs(benchmark::State& state) {
  const int L = static_cast<int>(state.range(0));
  SmoluchowskiProblem p(defaultModel(L), L, Symmetry::Reflection);
  auto y = nematicState(p.transform(), 5.0, {1.0, 0.0, 0.0});
  std::vector<double> dy(y.size());
  for (auto _ : state) {
    p.rhs(0.0, y.data(), dy.data());
    benchmark::DoNotOptimize(dy.data());
  }
  state.counters["unknowns"] = static_cast<double>(y.size());
  // The floor, timed here on the same data: one synthesis + one analysis.
  std::vector<double> g(p.transform().gridSize()), c(y.size());
  const int reps = 20;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < reps; ++i) {
    p.transform().synthesize(y.data(), g.data());
    p.transform().analyze(g.data(), c.data());
  }
  const auto t1 = std::chrono::steady_clock::now();
  for (int i = 0; i < reps; ++i) p.rhs(0.0, y.data(), dy.data());
  const auto t2 = std::chrono::steady_clock::now();
  state.counters["ratio_to_floor"] = std::chrono::duration<double>(t2 - t1).count() /
                                     std::chrono::duration<double>(t1 - t0).count();
}

void BM_Floor(benchmark::State& state) {
  const int L = static_cast<int>(state.range(0));
  SmoluchowskiProblem p(defaultModel(L), L, Symmetry::Reflection);
  auto y = nematicState(p.transform(), 5.0, {1.0, 0.0, 0.0});
  std::vector<double> g(p.transform().gridSize()), c(y.size());
  for (auto _ : state) {
    p.transform().synthesize(y.data(), g.data());
    p.transform().analyze(g.data(), c.data());
    benchmark::DoNotOptimize(c.data());
  }
}
}  // namespace

BENCHMARK(BM_Rhs)->Arg(32)->Arg(64)->Arg(128)->Arg(192)->Arg(256)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Floor)->Arg(32)->Arg(64)->Arg(128)->Arg(192)->Arg(256)->Unit(benchmark::kMicrosecond);

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
