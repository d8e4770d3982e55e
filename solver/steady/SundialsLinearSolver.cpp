// Implementation of solver/steady/SundialsLinearSolver.hpp.
#include "solver/steady/SundialsLinearSolver.hpp"

#include <sundials/sundials_iterative.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <utility>

#include "solver/steady/SundialsContext.hpp"

namespace granlc::solver {

using sundials::check;
using sundials::checkNotNull;

namespace {
int precType(SundialsLinearSolver::Preconditioning p) {
  switch (p) {
    case SundialsLinearSolver::Preconditioning::Left: return SUN_PREC_LEFT;
    case SundialsLinearSolver::Preconditioning::Right: return SUN_PREC_RIGHT;
    case SundialsLinearSolver::Preconditioning::None: break;
  }
  return SUN_PREC_NONE;
}
}  // namespace

SundialsLinearSolver SundialsLinearSolver::dense(N_Vector y, std::size_t n, SUNContext ctx) {
  const auto nn = static_cast<sunindextype>(n);
  SundialsLinearSolver ls;
  ls.matrix_ = SUNDenseMatrix(nn, nn, ctx);
  checkNotNull(ls.matrix_, "SUNDenseMatrix");
  ls.solver_ = SUNLinSol_Dense(y, ls.matrix_, ctx);
  checkNotNull(ls.solver_, "SUNLinSol_Dense");
  return ls;
}

SundialsLinearSolver SundialsLinearSolver::gmres(N_Vector y, const GmresSettings& settings, SUNContext ctx) {
  SundialsLinearSolver ls;
  ls.solver_ = SUNLinSol_SPGMR(y, precType(settings.preconditioning), settings.krylov_dim, ctx);
  checkNotNull(ls.solver_, "SUNLinSol_SPGMR");
  const int gs = settings.modified_gram_schmidt ? SUN_MODIFIED_GS : SUN_CLASSICAL_GS;
  check(SUNLinSol_SPGMRSetGSType(ls.solver_, gs), "SUNLinSol_SPGMRSetGSType");
  check(SUNLinSol_SPGMRSetMaxRestarts(ls.solver_, settings.max_restarts), "SUNLinSol_SPGMRSetMaxRestarts");
  return ls;
}

SundialsLinearSolver::~SundialsLinearSolver() { reset(); }

SundialsLinearSolver::SundialsLinearSolver(SundialsLinearSolver&& other) noexcept
    : solver_(std::exchange(other.solver_, nullptr)), matrix_(std::exchange(other.matrix_, nullptr)) {}

SundialsLinearSolver& SundialsLinearSolver::operator=(SundialsLinearSolver&& other) noexcept {
  if (this != &other) {
    reset();
    solver_ = std::exchange(other.solver_, nullptr);
    matrix_ = std::exchange(other.matrix_, nullptr);
  }
  return *this;
}

void SundialsLinearSolver::reset() noexcept {
  // SUNLinSolFree's return code is not checked: it cannot fail for these solvers once they
  // exist, and a destructor cannot report it.
  if (solver_ != nullptr) SUNLinSolFree(solver_);
  if (matrix_ != nullptr) SUNMatDestroy(matrix_);
  solver_ = nullptr;
  matrix_ = nullptr;
}

}  // namespace granlc::solver
