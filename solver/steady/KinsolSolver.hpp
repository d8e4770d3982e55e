#pragma once
// KinsolSolver: RAII wrapper of KINSOL (SUNDIALS 6) for a NonlinearProblem F(y) = 0:
// inexact Newton–Krylov (SPGMR) or Newton with a dense direct solver, globalised by a line
// search by default.
//
// Owns: the KINSOL memory, the solution and scaling N_Vectors, the SUNLinearSolver and
// (Dense) the SUNMatrix, and a shared reference to a SundialsContext (its own unless one is
// passed in). The destructor frees KINSOL memory, then the linear solver, matrix and
// vectors, and finally (by releasing the shared_ptr) the context. The NonlinearProblem is
// referenced, not owned: it must outlive the solver. Movable, not copyable.
//
// Linear solvers: Dense (Jacobian from problem.denseJacobian if hasDenseJacobian(), else
// KINSOL's difference quotients), Gmres (SPGMR; right-preconditioned by
// problem.precSetup/precSolve if hasPreconditioner() — KINSOL supports right
// preconditioning only), Auto (Dense if size() <= dense_max, else Gmres).
//
// Outcome of solve(): convergence (KIN_SUCCESS, KIN_INITIAL_GUESS_OK) and Newton failures
// (KIN_STEP_LT_STPTOL, KIN_LINESEARCH_NONCONV, KIN_MAXITER_REACHED, KIN_MXNEWT_5X_EXCEEDED,
// KIN_LINESEARCH_BCFAIL, KIN_LINSOLV_NO_RECOVERY, KIN_LSETUP_FAIL / KIN_LSOLVE_FAIL not caused
// by an exception — e.g. a singular dense Jacobian —, KIN_FIRST_SYSFUNC_ERR /
// KIN_REPTD_SYSFUNC_ERR from non-finite residuals) are reported in KinsolResult, so a
// caller can fall back to time integration. Genuine errors (KIN_MEM_NULL, KIN_ILL_INPUT,
// KIN_MEM_FAIL, KIN_LINIT_FAIL, ...) throw granlc::NumericalError naming the flag. An
// exception thrown by the problem in a callback is caught (it never crosses a SUNDIALS C
// frame), the callback returns -1, and the original exception is rethrown after KINSol
// returns. A non-finite residual makes the callback return +1 (recoverable).
//
// Thread-safety: none. One solver (and its context) per thread.
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "solver/model/OdeProblem.hpp"
#include "solver/steady/SundialsContext.hpp"

namespace granlc::solver {

struct KinsolOptions {
  enum class LinearSolver { Auto, Dense, Gmres };
  enum class Strategy { None, LineSearch };  // KIN_NONE (full Newton steps), KIN_LINESEARCH
  enum class GramSchmidt { Modified, Classical };

  double fnormtol = 1e-10;            // stop when ‖f_scale·F‖_∞ <= fnormtol
  std::optional<double> scsteptol;    // minimum scaled step (default KINSOL's uround^(2/3))
  long max_iterations = 200;          // Newton iterations (KINSetNumMaxIters)
  long max_setup_calls = 10;          // iterations between Jacobian/preconditioner setups
                                      // (KINSetMaxSetupCalls; 1 = exact Newton; KINSOL default 10)
  Strategy strategy = Strategy::LineSearch;
  LinearSolver linear_solver = LinearSolver::Auto;
  std::size_t dense_max = 400;        // Auto: Dense if n <= dense_max, else Gmres
  bool use_problem_jacobian = true;   // Dense: use problem.denseJacobian when provided
  bool use_preconditioner = true;     // Gmres: use problem.precSetup/precSolve when provided
  int krylov_dim = 30;                // Gmres: maximum Krylov dimension (>= 1)
  int max_restarts = 2;               // Gmres: restarts
  GramSchmidt gram_schmidt = GramSchmidt::Modified;
  std::vector<double> u_scale;        // diagonal scaling of y   (empty: ones; entries > 0)
  std::vector<double> f_scale;        // diagonal scaling of F   (empty: ones; entries > 0)
  std::vector<double> constraints;    // KINSetConstraints codes 0, ±1 (≥/≤ 0), ±2 (>/< 0);
                                      // empty: none
  std::optional<double> max_newton_step;  // KINSetMaxNewtonStep (default 1000·‖u0·u_scale‖)
};

struct KinsolResult {
  bool converged = false;      // flag is KIN_SUCCESS or KIN_INITIAL_GUESS_OK
  int flag = 0;                // KINSol's return value
  std::string flag_name;       // e.g. "KIN_SUCCESS", "KIN_LINESEARCH_NONCONV"
  std::string message;         // KINSOL's last error/warning message for this call ("" if none)
  long iterations = 0;         // Newton iterations
  long residual_evals = 0;     // residual calls, including difference-quotient ones
  long linear_iterations = 0;  // Krylov iterations (0 for Dense)
  long backtracks = 0;         // line-search backtracks
  long jacobian_evals = 0;     // dense Jacobian evaluations
  long prec_evals = 0;         // precSetup calls
  long prec_solves = 0;        // precSolve calls
  double fnorm = 0.0;          // final scaled L2 norm ‖f_scale·F‖₂ (KINGetFuncNorm)
};

class KinsolSolver {
 public:
  using LinearSolver = KinsolOptions::LinearSolver;

  // Invalid options throw granlc::ParameterError; SUNDIALS failures NumericalError.
  explicit KinsolSolver(NonlinearProblem& problem, const KinsolOptions& options = {},
                        std::shared_ptr<SundialsContext> ctx = nullptr);
  ~KinsolSolver();
  KinsolSolver(const KinsolSolver&) = delete;
  KinsolSolver& operator=(const KinsolSolver&) = delete;
  KinsolSolver(KinsolSolver&&) noexcept;
  KinsolSolver& operator=(KinsolSolver&&) noexcept;

  // y: initial guess on entry (size() == problem.size()), the solution — or, if not
  // converged, KINSOL's last iterate — on return. Counters in the result are per call.
  KinsolResult solve(std::vector<double>& y);

  std::size_t size() const;
  LinearSolver linearSolver() const;  // resolved choice (never Auto)
  bool usesPreconditioner() const;
  bool usesProblemJacobian() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace granlc::solver
