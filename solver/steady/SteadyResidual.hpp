#pragma once
// SteadyResidual: F(f) = ∂f/∂γ with the (identically zero) f_00 equation replaced by the
// normalisation f_00 = 1/√(4π) and, when pinning, the rows of the off-diagonal l = 2
// coefficients replaced by their initial values (with J̃ = 0 every rotation of a steady
// state is steady: the pin selects one). docs/model.md §2.6.
#include <memory>
#include <vector>

#include "solver/model/OdeProblem.hpp"
#include "solver/model/SmoluchowskiProblem.hpp"

namespace granlc::solver {

class SmoluchowskiPreconditioner;

// Preconditioner for KINSOL's Krylov solves: the sparse exact Jacobian (LU, rows of the
// normalisation and the pins replaced by identity rows) when the problem uses the sparse
// preconditioner, else the diffusion diagonal.
class SteadyResidual : public NonlinearProblem {
 public:
  SteadyResidual(SmoluchowskiProblem& problem, const std::vector<double>& pinFrom, bool pin);
  ~SteadyResidual() override;
  SteadyResidual(const SteadyResidual&) = delete;
  SteadyResidual& operator=(const SteadyResidual&) = delete;
  std::size_t size() const override { return problem_.size(); }
  void residual(const double* y, double* F) override;
  bool hasPreconditioner() const override { return true; }
  void precSetup(const double* y) override;
  void precSolve(const double* r, double* z) override;
  long evaluations() const { return evaluations_; }
  // The sparse preconditioner (nullptr with the diagonal one) and the pinned rows.
  SmoluchowskiPreconditioner* sparse() { return sparse_.get(); }
  const std::vector<std::size_t>& pinned() const { return pinned_; }
  // The state of the last precSetup (the one the sparse factorisation belongs to).
  const std::vector<double>& lastSetupState() const { return lastSetup_; }

 private:
  SmoluchowskiProblem& problem_;
  std::vector<std::size_t> pinned_;
  std::vector<double> pinValue_;
  std::vector<double> diag_;
  std::vector<double> lastSetup_;
  long evaluations_ = 0;
  std::unique_ptr<SmoluchowskiPreconditioner> sparse_;
};

}  // namespace granlc::solver
