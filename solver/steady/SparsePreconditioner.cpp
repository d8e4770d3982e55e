#include "solver/steady/SparsePreconditioner.hpp"

#include <algorithm>
#include <string>

#include "core/Error.hpp"

namespace granlc::solver {

namespace {
using Triplet = Eigen::Triplet<double, int>;
}

void SparsePreconditioner::setupShifted(const SparseMatrix& A, double gamma) {
  std::vector<Triplet> trip;
  trip.reserve(static_cast<std::size_t>(A.nonZeros() + A.rows()));
  for (int j = 0; j < A.outerSize(); ++j) {
    trip.emplace_back(j, j, 1.0);
    for (SparseMatrix::InnerIterator it(A, j); it; ++it)
      trip.emplace_back(static_cast<int>(it.row()), j, -gamma * it.value());
  }
  P_.resize(A.rows(), A.cols());
  P_.setFromTriplets(trip.begin(), trip.end());
  factorise();
}

void SparsePreconditioner::setupSteady(const SparseMatrix& A, std::span<const std::size_t> identityRows) {
  std::vector<char> replaced(static_cast<std::size_t>(A.rows()), 0);
  if (!replaced.empty()) replaced[0] = 1;
  for (std::size_t k : identityRows) {
    if (k >= replaced.size()) throw InputError("SparsePreconditioner: pinned row out of range");
    replaced[k] = 1;
  }
  std::vector<Triplet> trip;
  trip.reserve(static_cast<std::size_t>(A.nonZeros() + A.rows()));
  for (int j = 0; j < A.outerSize(); ++j) {
    if (replaced[static_cast<std::size_t>(j)]) trip.emplace_back(j, j, 1.0);
    for (SparseMatrix::InnerIterator it(A, j); it; ++it)
      if (!replaced[static_cast<std::size_t>(it.row())]) trip.emplace_back(static_cast<int>(it.row()), j, it.value());
  }
  P_.resize(A.rows(), A.cols());
  P_.setFromTriplets(trip.begin(), trip.end());
  factorise();
}

void SparsePreconditioner::factorise() {
  P_.makeCompressed();
  const auto nOuter = static_cast<std::size_t>(P_.outerSize()) + 1;
  const auto nnz = static_cast<std::size_t>(P_.nonZeros());
  const bool same = factorised_ && patternOuter_.size() == nOuter && patternInner_.size() == nnz &&
                    std::equal(patternOuter_.begin(), patternOuter_.end(), P_.outerIndexPtr()) &&
                    std::equal(patternInner_.begin(), patternInner_.end(), P_.innerIndexPtr());
  factorised_ = false;
  if (!same) {
    lu_.analyzePattern(P_);
    ++analyses_;
    patternOuter_.assign(P_.outerIndexPtr(), P_.outerIndexPtr() + nOuter);
    patternInner_.assign(P_.innerIndexPtr(), P_.innerIndexPtr() + nnz);
  }
  lu_.factorize(P_);
  ++factorisations_;
  if (lu_.info() != Eigen::Success) {
    patternOuter_.clear();  // force a fresh analysis next time
    throw NumericalError("SparsePreconditioner: sparse LU failed: " + lu_.lastErrorMessage());
  }
  factorised_ = true;
}

long SparsePreconditioner::factorNonZeros() const {
  return factorised_ ? static_cast<long>(lu_.nnzL() + lu_.nnzU()) : 0;
}

void SparsePreconditioner::solve(const double* r, double* z) const {
  if (!factorised_) throw NumericalError("SparsePreconditioner: solve() before a successful setup");
  const auto n = P_.rows();
  const Eigen::VectorXd x = lu_.solve(Eigen::Map<const Eigen::VectorXd>(r, n));
  Eigen::Map<Eigen::VectorXd>(z, n) = x;
}

SmoluchowskiPreconditioner::SmoluchowskiPreconditioner(SmoluchowskiProblem& problem, LinearizedOptions options)
    : op_(problem, options) {}

void SmoluchowskiPreconditioner::setupOde(const double* y, double gamma, bool reassemble) {
  if (reassemble || !assembled_) {
    op_.setState(y);
    op_.assemble();
    assembled_ = true;
    ++assemblies_;
  }
  lu_.setupShifted(op_.matrix(), gamma);
}

void SmoluchowskiPreconditioner::setupSteady(const double* y, std::span<const std::size_t> pinned) {
  op_.setState(y);
  op_.assemble();
  assembled_ = true;
  ++assemblies_;
  lu_.setupSteady(op_.matrix(), pinned);
}

}  // namespace granlc::solver
