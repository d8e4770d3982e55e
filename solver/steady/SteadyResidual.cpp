#include "solver/steady/SteadyResidual.hpp"

#include <cmath>
#include <numbers>

#include "solver/steady/SparsePreconditioner.hpp"

namespace granlc::solver {

SteadyResidual::SteadyResidual(SmoluchowskiProblem& problem, const std::vector<double>& pinFrom,
                               bool pin)
    : problem_(problem), diag_(problem.size(), 1.0) {
  const auto& b = problem.basis();
  if (pin && b.lmax() >= 2) {
    for (int m : {-2, -1, 1}) {  // Q_xy, Q_yz, Q_xz
      if (!b.contains(2, m)) continue;
      const std::size_t k = b.index(2, m);
      pinned_.push_back(k);
      pinValue_.push_back(pinFrom[k]);
    }
  }
  if (problem.usesSparsePreconditioner()) sparse_ = std::make_unique<SmoluchowskiPreconditioner>(problem);
}

SteadyResidual::~SteadyResidual() = default;

void SteadyResidual::residual(const double* y, double* F) {
  ++evaluations_;
  problem_.rhs(0.0, y, F);
  F[0] = y[0] - 0.5 / std::sqrt(std::numbers::pi);
  for (std::size_t i = 0; i < pinned_.size(); ++i) F[pinned_[i]] = y[pinned_[i]] - pinValue_[i];
}

void SteadyResidual::precSetup(const double* y) {
  lastSetup_.assign(y, y + problem_.size());
  if (sparse_) {
    sparse_->setupSteady(y, pinned_);
    return;
  }
  // Diffusion diagonal of ∂F/∂f: −D̃_r l(l+1); identity on the replaced rows.
  const double D = problem_.diffusivity(y);
  const auto& b = problem_.basis();
  for (std::size_t k = 0; k < diag_.size(); ++k) {
    const int l = b.degreeOf(k);
    diag_[k] = l == 0 ? 1.0 : -D * l * (l + 1.0);
  }
  for (std::size_t k : pinned_) diag_[k] = 1.0;
}

void SteadyResidual::precSolve(const double* r, double* z) {
  if (sparse_) {
    sparse_->solve(r, z);
    return;
  }
  for (std::size_t k = 0; k < diag_.size(); ++k) z[k] = r[k] / diag_[k];
}

}  // namespace granlc::solver
