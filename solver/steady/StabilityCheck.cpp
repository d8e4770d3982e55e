#include "solver/steady/StabilityCheck.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SparseLU>

#include <algorithm>
#include <complex>

#include <cmath>
#include <limits>
#include <random>

#include "core/Error.hpp"
#include "solver/steady/LinearizedOperator.hpp"
#include "solver/steady/SparsePreconditioner.hpp"

namespace granlc::solver {

StabilityReport checkStability(SmoluchowskiProblem& problem, const std::vector<double>& state,
                               const StabilityOptions& options) {
  // With J̃ = 0 the rotations of an ordered state are null modes (λ = 0 to round-off, far
  // below rate_tolerance); should they make the factorisation fail, the Cayley check (whose
  // A − σI is regular) decides.
  try {
    SmoluchowskiPreconditioner pc(problem);
    pc.setupSteady(state.data(), {});
    ArnoldiOptions ao;
    ao.sigma = options.sigma;
    ao.seed = options.seed;
    StabilityReport rep = arnoldiStability([&pc](const double* r, double* z) { pc.solve(r, z); }, state.size(), ao);
    if (rep.converged > 0) return rep;
  } catch (const NumericalError&) {
    // A (nearly) singular Jacobian — an exact fold, a neutral mode: the Cayley check decides.
  }
  return cayleyPowerIteration(problem, state, options);
}

StabilityReport cayleyPowerIteration(SmoluchowskiProblem& problem, const std::vector<double>& state,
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

StabilityReport arnoldiStability(const std::function<void(const double*, double*)>& solve, std::size_t n,
                                 const ArnoldiOptions& options) {
  const auto N = static_cast<Eigen::Index>(n);
  const int m = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(std::max(options.steps, 2)), n - 1));
  Eigen::MatrixXd V = Eigen::MatrixXd::Zero(N, m + 1);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m + 1, m);
  std::mt19937 rng(options.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (Eigen::Index i = 1; i < N; ++i) V(i, 0) = normal(rng);
  V.col(0).normalize();
  Eigen::VectorXd w(N);
  int k = 0;
  for (; k < m; ++k) {
    solve(V.col(k).data(), w.data());
    w(0) = 0.0;  // stays in {x_0 = 0}, the invariant subspace without the normalisation mode
    if (!w.allFinite()) throw NumericalError("stability check: shift-invert Arnoldi broke down");
    for (int pass = 0; pass < 2; ++pass) {  // Gram–Schmidt, repeated once for orthogonality
      for (int j = 0; j <= k; ++j) {
        const double h = V.col(j).dot(w);
        H(j, k) += h;
        w -= h * V.col(j);
      }
    }
    H(k + 1, k) = w.norm();
    if (H(k + 1, k) <= 1e-14 * H.col(k).norm()) {  // an invariant subspace: the Ritz values are exact
      ++k;
      break;
    }
    V.col(k + 1) = w / H(k + 1, k);
  }
  const Eigen::MatrixXd Hk = H.topLeftCorner(k, k);
  Eigen::EigenSolver<Eigen::MatrixXd> es(Hk);
  if (es.info() != Eigen::Success) throw NumericalError("stability check: Ritz values did not converge");
  const double beta = k < m || k == 0 ? 0.0 : H(k, k - 1);
  StabilityReport rep;
  rep.iterations = k;
  rep.rate = -std::numeric_limits<double>::infinity();
  int worst = -1;
  int dominant = -1;
  for (int i = 0; i < k; ++i)
    if (dominant < 0 || std::abs(es.eigenvalues()(i)) > std::abs(es.eigenvalues()(dominant))) dominant = i;
  bool dominantConverged = false;
  bool unresolvedGrowth = false;  // an unconverged Ritz value that points to Re λ > 0
  for (int i = 0; i < k; ++i) {
    const std::complex<double> theta = es.eigenvalues()(i);
    if (std::abs(theta) == 0.0) continue;
    const Eigen::VectorXcd y = es.eigenvectors().col(i);
    const double residual = beta * std::abs(y(k - 1)) / std::abs(theta);  // ‖P⁻¹x − θx‖ / |θ|, ‖x‖ = 1
    if (residual > options.ritz_tolerance) {
      if ((1.0 / theta).real() > options.rate_tolerance) unresolvedGrowth = true;
      continue;
    }
    ++rep.converged;
    if (i == dominant) dominantConverged = true;
    const std::complex<double> lambda = 1.0 / theta;
    rep.growth = std::max(rep.growth, std::abs(lambda + options.sigma) / std::abs(lambda - options.sigma));
    if (lambda.real() > rep.rate) {
      rep.rate = lambda.real();
      worst = i;
    }
  }
  rep.stable = !(rep.rate > options.rate_tolerance);
  // A converged unstable pair is a verdict by itself. "Stable" needs the dominant pair
  // converged and no unconverged Ritz value hinting at growth; otherwise no verdict.
  if (rep.stable && (!dominantConverged || unresolvedGrowth)) rep.converged = 0;
  if (worst >= 0) {
    const Eigen::VectorXd x = (V.leftCols(k).cast<std::complex<double>>() * es.eigenvectors().col(worst)).real();
    const double nx = x.norm();
    rep.direction.assign(x.data(), x.data() + n);
    if (nx > 0.0)
      for (double& v : rep.direction) v /= nx;
  }
  if (!std::isfinite(rep.rate)) rep.rate = 0.0;
  return rep;
}

}  // namespace granlc::solver
