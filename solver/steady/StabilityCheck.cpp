#include "solver/steady/StabilityCheck.hpp"

#include <Eigen/SparseLU>

#include <cmath>
#include <random>

#include "core/Error.hpp"
#include "solver/steady/LinearizedOperator.hpp"

namespace granlc::solver {

StabilityReport checkStability(SmoluchowskiProblem& problem, const std::vector<double>& state,
                               const StabilityOptions& options) {
  using SparseMatrix = LinearizedOperator::SparseMatrix;
  const auto n = static_cast<Eigen::Index>(problem.size());
  LinearizedOperator op(problem);
  op.setState(state.data());
  const SparseMatrix& A = op.assemble();
  SparseMatrix I(n, n);
  I.setIdentity();
  const SparseMatrix minus = A - options.sigma * I;
  const SparseMatrix plus = A + options.sigma * I;
  Eigen::SparseLU<SparseMatrix, Eigen::COLAMDOrdering<int>> lu;
  lu.analyzePattern(minus);
  lu.factorize(minus);
  if (lu.info() != Eigen::Success) throw NumericalError("stability check: LU of A - sigma I failed");

  std::mt19937 rng(options.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v(i) = normal(rng);
  v(0) = 0.0;
  v.normalize();
  StabilityReport rep;
  const int burn = options.iterations / 2;
  double logGrowth = 0.0;
  for (int k = 0; k < options.iterations; ++k) {
    Eigen::VectorXd w = lu.solve(plus * v);
    w(0) = 0.0;  // the normalisation is conserved: λ = 0 there, not an instability
    const double norm = w.norm();
    if (!std::isfinite(norm) || norm == 0.0) throw NumericalError("stability check: power iteration broke down");
    if (k >= burn) logGrowth += std::log(norm);
    v = w / norm;
    ++rep.iterations;
  }
  rep.growth = std::exp(logGrowth / (options.iterations - burn));
  rep.rate = options.sigma * (rep.growth - 1.0) / (rep.growth + 1.0);
  rep.stable = rep.growth <= 1.0 + options.tolerance;
  rep.direction.assign(v.data(), v.data() + n);
  return rep;
}

}  // namespace granlc::solver
