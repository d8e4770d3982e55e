#pragma once
// SparsePreconditioner: sparse direct (Eigen::SparseLU, COLAMD) factorisation of the
// assembled Jacobian of LinearizedOperator, for the two SUNDIALS Krylov solves:
//
//  * CVODE (left preconditioner of I − γJ):   setupShifted(A, γ) factorises P = I − γA;
//  * KINSOL (right preconditioner of ∂F/∂f):  setupSteady(A, rows) factorises A with row 0
//    (the normalisation, F_0 = f_00 − 1/√(4π)) and the given pinned rows replaced by identity
//    rows — exactly the Jacobian of SteadyResidual when A is the exact Jacobian.
//
// solve(r, z): z = P⁻¹ r. The symbolic analysis (COLAMD ordering, elimination tree) is kept
// and reused while the sparsity pattern of the factorised matrix stays the same (it does for
// a fixed L and options, unless drop_tolerance removes different entries); a changed
// pattern is re-analysed automatically.
//
// SmoluchowskiPreconditioner bundles a LinearizedOperator and a SparsePreconditioner for a
// SmoluchowskiProblem: setupOde(y, γ) / setupSteady(y, pinned) assemble at y and factorise;
// solve(r, z). Not thread-safe (uses problem.transform()).
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include <Eigen/SparseLU>

#include "solver/steady/LinearizedOperator.hpp"

namespace granlc::solver {

class SparsePreconditioner {
 public:
  using SparseMatrix = LinearizedOperator::SparseMatrix;

  // Factorise I − gamma·A.
  void setupShifted(const SparseMatrix& A, double gamma);
  // Factorise A with rows 0 and identityRows replaced by identity rows.
  void setupSteady(const SparseMatrix& A, std::span<const std::size_t> identityRows);
  // z = P⁻¹ r (z may alias r). Throws NumericalError if no successful factorisation.
  void solve(const double* r, double* z) const;

  bool factorised() const { return factorised_; }
  std::size_t size() const { return static_cast<std::size_t>(P_.rows()); }
  long matrixNonZeros() const { return static_cast<long>(P_.nonZeros()); }
  long factorNonZeros() const;  // nnz(L) + nnz(U)
  long analyses() const { return analyses_; }
  long factorisations() const { return factorisations_; }

 private:
  void factorise();

  SparseMatrix P_;
  Eigen::SparseLU<SparseMatrix, Eigen::COLAMDOrdering<int>> lu_;
  std::vector<int> patternOuter_, patternInner_;  // pattern of the last analysis
  bool factorised_ = false;
  long analyses_ = 0, factorisations_ = 0;
};

class SmoluchowskiPreconditioner {
 public:
  explicit SmoluchowskiPreconditioner(SmoluchowskiProblem& problem, LinearizedOptions options = {});

  // CVODE: assemble A at y (if reassemble, else keep the last A) and factorise I − γA.
  void setupOde(const double* y, double gamma, bool reassemble = true);
  // KINSOL: assemble A at y and factorise it with rows {0} ∪ pinned set to identity rows.
  void setupSteady(const double* y, std::span<const std::size_t> pinned);
  void solve(const double* r, double* z) const { lu_.solve(r, z); }

  LinearizedOperator& op() { return op_; }
  const SparsePreconditioner& factor() const { return lu_; }
  long assemblies() const { return assemblies_; }

 private:
  LinearizedOperator op_;
  SparsePreconditioner lu_;
  bool assembled_ = false;
  long assemblies_ = 0;
};

}  // namespace granlc::solver
