// Costs of the sparse Jacobian preconditioner on the default physical case (screened
// Jeffery, tube diffusivity, Berne–Pechukas spheroids α = 5, φ = 0.6), reflection basis:
// one rhs evaluation, one sparse assembly (LinearizedOperator), one numeric factorisation
// of I − γA (symbolic analysis reused), one analysis + factorisation, one solve.
// Counters: N, nnz(A), nnz(L + U), fill = nnz(L + U)/nnz(A), colours.
//
//   build-pc/bench/bench_preconditioner                 # Google Benchmark timings
//   build-pc/bench/bench_preconditioner --e2e [--cvode-cpu S] 64 128
//       end-to-end steady solves, sparse vs diffusion-diagonal preconditioner: KINSOL
//       Newton–Krylov, and CVODE BDF (max order 5, 5 + stability-limit detection, 2), each CVODE
//       run stopped after S CPU seconds (default 600).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "solver/steady/CvodeIntegrator.hpp"
#include "solver/model/ExcludedVolumeKernel.hpp"
#include "solver/model/InitialState.hpp"
#include "solver/steady/KinsolSolver.hpp"
#include "solver/steady/LinearizedOperator.hpp"
#include "solver/model/SmoluchowskiProblem.hpp"
#include "solver/SolveConfig.hpp"
#include "solver/steady/SparsePreconditioner.hpp"
#include "solver/steady/SteadyResidual.hpp"
#include "solver/steady/SteadyStateSolver.hpp"

using namespace granlc::solver;

namespace {

// The default case of `granlc solve` (SolveConfig's defaults: α = 5, φ = 0.6, spheroid-bp,
// tube D̃_r with C_D = 1, ν = 2, screened-Jeffery drive with η0 = 12°).
SmoluchowskiModel defaultModel(int L) { return SolveConfig{}.model(L); }

std::vector<double> defaultStart(SmoluchowskiProblem& p) {
  return nematicState(p.transform(), 5.0, {std::cos(0.2), std::sin(0.2), 0});
}

struct Case {
  std::unique_ptr<SmoluchowskiProblem> problem;
  std::unique_ptr<SmoluchowskiPreconditioner> pc;
  std::vector<double> y;
};

Case& caseFor(int L) {
  static std::map<int, Case> cases;
  auto it = cases.find(L);
  if (it != cases.end()) return it->second;
  Case c;
  c.problem = std::make_unique<SmoluchowskiProblem>(defaultModel(L), L, Symmetry::Reflection);
  c.y = defaultStart(*c.problem);
  c.pc = std::make_unique<SmoluchowskiPreconditioner>(*c.problem);
  c.pc->setupOde(c.y.data(), 10.0);
  return cases.emplace(L, std::move(c)).first->second;
}

void counters(benchmark::State& st, Case& c) {
  const auto& f = c.pc->factor();
  st.counters["N"] = static_cast<double>(c.problem->size());
  st.counters["nnzA"] = static_cast<double>(c.pc->op().matrix().nonZeros());
  st.counters["nnzLU"] = static_cast<double>(f.factorNonZeros());
  st.counters["fill"] = static_cast<double>(f.factorNonZeros()) / static_cast<double>(f.matrixNonZeros());
  st.counters["colours"] = c.pc->op().colours();
}

void BM_Rhs(benchmark::State& st) {
  Case& c = caseFor(static_cast<int>(st.range(0)));
  std::vector<double> d(c.y.size());
  for (auto _ : st) {
    c.problem->rhs(0.0, c.y.data(), d.data());
    benchmark::DoNotOptimize(d.data());
  }
  counters(st, c);
}

void BM_Assemble(benchmark::State& st) {
  Case& c = caseFor(static_cast<int>(st.range(0)));
  for (auto _ : st) {
    c.pc->op().setState(c.y.data());
    benchmark::DoNotOptimize(c.pc->op().assemble().nonZeros());
  }
  counters(st, c);
}

void BM_Factorise(benchmark::State& st) {
  Case& c = caseFor(static_cast<int>(st.range(0)));
  for (auto _ : st) c.pc->setupOde(c.y.data(), 10.0, false);  // symbolic analysis reused
  counters(st, c);
}

void BM_AnalyseAndFactorise(benchmark::State& st) {
  Case& c = caseFor(static_cast<int>(st.range(0)));
  for (auto _ : st) {
    SparsePreconditioner fresh;
    fresh.setupShifted(c.pc->op().matrix(), 10.0);
    benchmark::DoNotOptimize(fresh.factorNonZeros());
  }
  counters(st, c);
}

void BM_Solve(benchmark::State& st) {
  Case& c = caseFor(static_cast<int>(st.range(0)));
  std::vector<double> r(c.y.size(), 1e-3), z(c.y.size());
  for (auto _ : st) {
    c.pc->solve(r.data(), z.data());
    benchmark::DoNotOptimize(z.data());
  }
  counters(st, c);
}

BENCHMARK(BM_Rhs)->Arg(64)->Arg(128)->Arg(192)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Assemble)->Arg(64)->Arg(128)->Arg(192)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Factorise)->Arg(64)->Arg(128)->Arg(192)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AnalyseAndFactorise)->Arg(64)->Arg(128)->Arg(192)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Solve)->Arg(64)->Arg(128)->Arg(192)->Unit(benchmark::kMillisecond);

// ---- end-to-end: SteadyStateSolver with the sparse preconditioner plugged in ----

// Reassembles A only when the state moved by more than `moveTol` (relative, max norm) since
// the last assembly; otherwise refactorises I − γA with the new γ. moveTol = 0: always;
// moveTol < 0: the problem's own diffusion-diagonal preconditioner.
class SparsePcProblem : public SmoluchowskiProblem {
 public:
  SparsePcProblem(SmoluchowskiModel m, int L, double moveTol)
      : SmoluchowskiProblem(std::move(m), L, Symmetry::Reflection), pc_(*this), moveTol_(moveTol) {}
  void precSetup(double t, const double* y, double gamma) override {
    if (moveTol_ < 0.0) return SmoluchowskiProblem::precSetup(t, y, gamma);  // diffusion diagonal
    bool re = yA_.empty();
    if (!re) {
      double d = 0.0, s = 0.0;
      for (std::size_t k = 0; k < yA_.size(); ++k) {
        d = std::max(d, std::abs(y[k] - yA_[k]));
        s = std::max(s, std::abs(y[k]));
      }
      re = d > moveTol_ * s;
    }
    if (re) yA_.assign(y, y + size());
    pc_.setupOde(y, gamma, re);
  }
  void precSolve(const double* r, double* z) override {
    if (moveTol_ < 0.0) return SmoluchowskiProblem::precSolve(r, z);
    pc_.solve(r, z);
  }
  long assemblies() const { return pc_.assemblies(); }
  long factorisations() const { return pc_.factor().factorisations(); }

 private:
  SmoluchowskiPreconditioner pc_;
  double moveTol_;
  std::vector<double> yA_;
};

class SparseSteadyResidual : public SteadyResidual {
 public:
  SparseSteadyResidual(SmoluchowskiProblem& p, const std::vector<double>& y0) : SteadyResidual(p, y0, false), pc_(p) {}
  void precSetup(const double* y) override { pc_.setupSteady(y, {}); }
  void precSolve(const double* r, double* z) override { pc_.solve(r, z); }

 private:
  SmoluchowskiPreconditioner pc_;
};

// Process CPU time (the machine may be shared: wall time is printed too).
struct Clock {
  std::chrono::steady_clock::time_point wall = std::chrono::steady_clock::now();
  std::clock_t cpu = std::clock();
  double wallSeconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall).count(); }
  double cpuSeconds() const { return static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC; }
};

// CVODE to a steady state with SteadyStateSolver's criterion (relativeRate <= steady_tol after
// each step, max_strain 2e4), BDF max order / stability-limit detection selectable (options
// SteadyOptions does not have), `sparse` or diagonal preconditioner; at most maxCpu seconds.
void cvodeRun(int L, bool sparse, int maxOrder, bool stabLimDet, double maxCpu) {
  SparsePcProblem p(defaultModel(L), L, sparse ? 0.0 : -1.0);
  std::vector<double> y = defaultStart(p);
  CvodeOptions o;
  o.rtol = 1e-6;
  o.atol = 1e-13;
  o.linear_solver = CvodeOptions::LinearSolver::Gmres;
  o.max_steps = 1000000;
  o.max_order = maxOrder;
  o.stability_limit_detection = stabLimDet;
  CvodeIntegrator cv(p, 0.0, y, o);
  const Clock c;
  double t = 0.0, rate = 0.0;
  bool steady = false;
  while (!cv.step(2e4, t, y)) {
    rate = SteadyStateSolver::relativeRate(p, y);
    if (rate <= 1e-8) {
      steady = true;
      break;
    }
    if (c.cpuSeconds() > maxCpu) break;
  }
  const CvodeStats s = cv.stats();
  std::printf("L=%3d cvode %-8s maxord=%d sld=%d %-10s strain=%9.1f steps=%7ld rhs=%8ld nni=%7ld lin=%7ld "
              "psetups=%5ld etf=%4ld rate=%.1e cpu=%.1fs wall=%.1fs\n",
              L, sparse ? "sparse" : "diagonal", maxOrder, stabLimDet ? 1 : 0, steady ? "steady" : "stopped", t,
              s.steps, s.rhs_evals, s.nonlinear_iterations, s.linear_iterations, s.prec_evals,
              s.error_test_failures, rate, c.cpuSeconds(), c.wallSeconds());
  std::fflush(stdout);
}

// KINSOL Newton–Krylov from the initial state, as SteadyStateSolver::solveKinsol does it.
void kinsolRun(int L, bool sparse) {
  SmoluchowskiProblem p(defaultModel(L), L, Symmetry::Reflection);
  std::vector<double> y = defaultStart(p);
  double ny = 0.0;
  for (double v : y) ny += v * v;
  KinsolOptions ko;
  ko.fnormtol = 0.1 * 1e-8 * p.diffusivity(y.data()) * std::sqrt(ny);
  ko.linear_solver = KinsolOptions::LinearSolver::Gmres;
  ko.max_setup_calls = 1;
  const Clock c;
  KinsolResult kr;
  if (sparse) {
    SparseSteadyResidual res(p, y);
    kr = KinsolSolver(res, ko).solve(y);
  } else {
    SteadyResidual res(p, y, false);
    kr = KinsolSolver(res, ko).solve(y);
  }
  const Eigen::Matrix3d Q = p.secondMoment(y.data());
  const double S2 = 1.5 * (Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(Q).eigenvalues()(2) - 1.0 / 3.0);
  std::printf("L=%3d kinsol %-8s converged=%d %s newton=%ld fevals=%ld lin=%ld psetups=%ld rate=%.1e S2=%.5f "
              "cpu=%.2fs wall=%.2fs\n",
              L, sparse ? "sparse" : "diagonal", kr.converged ? 1 : 0, kr.flag_name.c_str(), kr.iterations,
              kr.residual_evals, kr.linear_iterations, kr.prec_evals, SteadyStateSolver::relativeRate(p, y), S2,
              c.cpuSeconds(), c.wallSeconds());
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "--e2e") == 0) {
    // --e2e [--cvode-cpu SECONDS] L...: KINSOL sparse/diagonal, then CVODE sparse/diagonal
    // with BDF order 5, order 5 + stability-limit detection, order 2.
    double maxCpu = 600.0;
    for (int i = 2; i < argc; ++i) {
      if (std::strcmp(argv[i], "--cvode-cpu") == 0 && i + 1 < argc) {
        maxCpu = std::stod(argv[++i]);
        continue;
      }
      const int L = std::stoi(argv[i]);
      kinsolRun(L, true);
      kinsolRun(L, false);
      for (bool sparse : {true, false}) {
        cvodeRun(L, sparse, 5, false, maxCpu);
        cvodeRun(L, sparse, 5, true, maxCpu);
        cvodeRun(L, sparse, 2, false, maxCpu);
      }
    }
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
