#pragma once
// LinearizedOperator: the Jacobian of SmoluchowskiProblem::rhs at a state f*, as an
// operator (pseudo-spectral, same transforms as rhs) and as an exactly assembled
// Eigen::SparseMatrix — the building block of SparsePreconditioner.
//
// rhs(f) = D(f) ∇²f − ∇·(f (J − D(f) ∇U(f))), U_lm = uFactor_l f_lm (l ≤ L_U). At f*:
//
//   A x = D* ∇²x − ∇·(x W*),  W* = J − D* ∇U*                      (Terms::Frozen)
//       + D* ∇·(f* ∇U(x))                                           (+ Terms::WithPotential)
//       + (∂D/∂f · x) (∇²f* + ∇·(f* ∇U*))                           (+ Terms::Exact)
//
// Sparsity: the frozen part couples (l, m) only to rows with |l' − l| ≤ r, ||m'| − |m|| ≤ r,
// r = max(2, degree of U*) (the drift J = M u − (u·M u) u has degree-2 reach; diffusion is
// diagonal). It is assembled by column colouring: columns with l/2 ≡ a (mod r + 1),
// |m|/mStep ≡ b (mod q) and the same sign of m (q = 2r + 1 for Symmetry::Full, r + 1 for
// Reflection) have disjoint row reaches, so one operator application to the sum of a
// colour's basis vectors gives all their columns (2(r+1)q colours: 50 for Reflection, 90 for
// Full at r = 4, independent of L). The δU and δD parts are dense columns restricted to
// l ≤ degree of U* (δD: l = 2 only, and only when the diffusivity depends on the order);
// they are computed one column each. Row 0 (the f_00 equation, identically zero in rhs) is
// zero. With the default options the assembled matrix equals the true Jacobian of rhs to
// round-off (Terms::Exact) when the potential degree is ≤ potential_degree_cap.
//
// For kernels with L_U = L (Gaussian overlap) U* is truncated to l ≤ potential_degree_cap in
// every term: then A is an approximation, fine for a preconditioner.
//
// The operator uses problem.transform() (its FFT work buffers): do not use it concurrently
// with problem.rhs(). The problem must outlive the operator.
#include <cstddef>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include "solver/model/SmoluchowskiProblem.hpp"

namespace granlc::solver {

struct LinearizedOptions {
  enum class Terms { Frozen, WithPotential, Exact };
  Terms terms = Terms::Exact;
  int potential_degree_cap = 6;  // U* (and δU) use only degrees l ≤ this cap
  double drop_tolerance = 0.0;  // assembled entries below drop_tolerance·max|A_ij| are dropped
};

class LinearizedOperator {
 public:
  using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

  explicit LinearizedOperator(SmoluchowskiProblem& problem, LinearizedOptions options = {});

  std::size_t size() const { return n_; }
  const LinearizedOptions& options() const { return options_; }

  // Freeze D, U* (and f* for the δU/δD terms) at the state y (size()).
  void setState(const double* y);
  double diffusivity() const { return D_; }
  // Degree of U* used (min(L_U, cap)); reach r of the frozen part = max(2, this).
  int potentialDegree() const { return lU_; }
  int reach() const { return reach_; }

  // out = A x at the current state (all selected terms), pseudo-spectrally.
  void apply(const double* x, double* out);
  // out = frozen part only.
  void applyFrozen(const double* x, double* out);

  // Assemble A at the current state (column colouring + dense columns) and return it.
  const SparseMatrix& assemble();
  const SparseMatrix& matrix() const { return A_; }
  // Number of colours (operator applications) of the frozen part; dense columns.
  int colours() const { return static_cast<int>(colourCols_.size()); }
  int denseColumns() const { return static_cast<int>(denseIdx_.size()); }

 private:
  void buildColouring();
  void computeDenseColumns();

  SmoluchowskiProblem& problem_;
  LinearizedOptions options_;
  std::size_t n_, g_;
  int lU_ = 0, reach_ = 2;
  double D_ = 0.0;
  bool stateSet_ = false;
  std::vector<double> eig_;                       // −l(l+1)
  std::vector<double> fstar_;                     // state coefficients
  std::vector<double> wt_, wp_, fg_;              // W* on the grid, f* on the grid
  std::vector<double> xg_, vt_, vp_, div_, ucoef_, ut_, up_;  // work
  std::vector<std::vector<std::size_t>> colourCols_;           // columns of each colour
  std::vector<std::size_t> denseIdx_;             // columns with dense parts (l ≤ lU_)
  Eigen::MatrixXd dense_;                         // n × denseIdx_.size(): δU + δD columns
  SparseMatrix A_;
};

}  // namespace granlc::solver
