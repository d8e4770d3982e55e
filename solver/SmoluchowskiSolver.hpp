#pragma once
// SmoluchowskiSolver: `granlc solve` as a library call. Chooses L from the tail tolerance
// (unless SolveConfig::L is set), builds the problem, prepares the initial state, runs the
// steady (or fixed-strain) solve and computes the observables.
//
// Automatic L: solve at l-start; while the tail max_m |f_LM|/f_00 exceeds tail-tol, estimate
// from the decay of the spectrum the L that meets it, and solve again from the previous
// solution (coefficients carry over between truncations). Stops at l-max with a warning.
#include <functional>
#include <string>
#include <vector>

#include "solver/observe/Observables.hpp"
#include "solver/SolveConfig.hpp"
#include "solver/steady/SteadyStateSolver.hpp"

namespace granlc::solver {

struct SolveAttempt {
  int L = 0;
  std::size_t unknowns = 0;
  double tail = 0.0;
  SteadyStatus status = SteadyStatus::NotConverged;
  double strain = 0.0;
  long steps = 0, rhs_evals = 0;
  double seconds = 0.0;
};

struct SolveResult {
  int L = 0;
  Symmetry symmetry = Symmetry::Reflection;
  std::vector<double> coeffs;        // in SphericalHarmonicBasis(L, symmetry) order
  std::vector<int> degree, order;    // (l, m) of each coefficient
  SteadyResult steady;               // of the final L
  Observables observables;
  std::vector<SolveAttempt> attempts;
  std::vector<std::string> warnings;
  double seconds = 0.0;              // total wall time
  long total_steps = 0, total_rhs = 0;
};

class SmoluchowskiSolver {
 public:
  using Progress = std::function<void(const std::string&)>;
  explicit SmoluchowskiSolver(SolveConfig config, Progress progress = {});
  SolveResult solve();
  // Initial coefficients for basis b (per config: nematic / perturbed / isotropic / file).
  std::vector<double> initialState(SphericalTransform& t) const;
  // For initial = file: the coefficients of a previous solution with their (l, m); the
  // caller (the CLI) reads them from the file. Missing (l, m) are zero, extra ones dropped.
  void setInitialCoefficients(std::vector<int> degree, std::vector<int> order, std::vector<double> values);

 private:
  SteadyOptions steadyOptions() const;
  // One truncation's attempt into res (attempts, totals) and the progress line.
  void recordAttempt(const SolveAttempt& att, SolveResult& res) const;
  // A steady answer sr at truncation L (Newton's, or time integration's unless J̃ = 0) must
  // be linearly stable: if it is a saddle, sr
  // becomes the first stable Newton answer from the search starts, or else the result of
  // leaving the saddle along its unstable direction (options so). False if that ended
  // under-resolved (the caller raises L).
  bool settle(SmoluchowskiProblem& problem, SteadyOptions so, SteadyResult& sr, int L) const;
  // The result at the accepted truncation L and its observables into res.
  void accept(SmoluchowskiProblem& problem, SteadyResult sr, int L, SolveResult& res) const;
  // The warnings of the final result (truncation, negative f, no steady state, closures).
  void addWarnings(SolveResult& res) const;
  SolveConfig config_;
  Progress progress_;
  std::vector<int> initDegree_, initOrder_;
  std::vector<double> initValues_;
};

}  // namespace granlc::solver
