#pragma once
// SundialsLinearSolver: RAII owner of the SUNLinearSolver — and, for the dense solver, its
// SUNMatrix — that CvodeIntegrator and KinsolSolver attach to their integrator memory
// (CVodeSetLinearSolver / KINSetLinearSolver with solver() and matrix()).
//
//   dense: SUNDenseMatrix(n, n) + SUNLinSol_Dense;
//   gmres: SUNLinSol_SPGMR with the given preconditioning side, Krylov dimension,
//          Gram–Schmidt variant and number of restarts.
// Every creation and set-up call is checked (SundialsContext.hpp: check, checkNotNull) and
// throws granlc::NumericalError on failure; whatever was created is freed. The destructor
// (or reset()) frees the solver, then the matrix; it must run before the SUNContext is
// freed and after the CVODE/KINSOL memory using them. Movable, not copyable.
#include <cstddef>

#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

namespace granlc::solver {

class SundialsLinearSolver {
 public:
  enum class Preconditioning { None, Left, Right };

  struct GmresSettings {
    Preconditioning preconditioning = Preconditioning::None;
    int krylov_dim = 30;
    int max_restarts = 0;
    bool modified_gram_schmidt = true;  // false: classical Gram–Schmidt
  };

  SundialsLinearSolver() = default;
  // The dense direct solver for vectors like `y` (of n entries).
  static SundialsLinearSolver dense(N_Vector y, std::size_t n, SUNContext ctx);
  // SPGMR for vectors like `y`.
  static SundialsLinearSolver gmres(N_Vector y, const GmresSettings& settings, SUNContext ctx);

  ~SundialsLinearSolver();
  SundialsLinearSolver(const SundialsLinearSolver&) = delete;
  SundialsLinearSolver& operator=(const SundialsLinearSolver&) = delete;
  SundialsLinearSolver(SundialsLinearSolver&& other) noexcept;
  SundialsLinearSolver& operator=(SundialsLinearSolver&& other) noexcept;

  SUNLinearSolver solver() const { return solver_; }
  SUNMatrix matrix() const { return matrix_; }  // nullptr for gmres
  // Frees the solver and the matrix now.
  void reset() noexcept;

 private:
  SUNLinearSolver solver_ = nullptr;
  SUNMatrix matrix_ = nullptr;
};

}  // namespace granlc::solver
