#pragma once
// CvodeIntegrator: RAII wrapper of CVODE (SUNDIALS 6) for an OdeProblem, BDF with Newton
// iteration.
//
// Owns: the CVODE memory, the state N_Vector, the SUNLinearSolver and (Dense) the
// SUNMatrix, and a shared reference to a SundialsContext (its own unless one is passed in).
// The destructor frees CVODE memory, then the linear solver, the matrix, the vector and
// finally (by releasing the shared_ptr) the context. The OdeProblem is referenced, not
// owned: it must outlive the integrator. Movable (the SUNDIALS state lives behind a
// pointer, so user_data stays valid), not copyable.
//
// Linear solvers: Dense (SUNDenseMatrix + SUNLinSol_Dense; Jacobian from
// problem.denseJacobian if hasDenseJacobian(), else CVODE's difference quotients), Gmres
// (SUNLinSol_SPGMR, left preconditioned by problem.precSetup/precSolve if
// hasPreconditioner(), otherwise unpreconditioned), Auto (Dense if size() <= dense_max,
// else Gmres).
//
// Callbacks and errors: a C++ exception thrown by the problem inside a SUNDIALS callback
// never crosses a SUNDIALS C frame: it is caught, stored, the callback returns -1
// (unrecoverable), and the stored exception is rethrown unchanged (same type) once the
// CVODE call has returned. If rhs (or denseJacobian) produces a non-finite value the
// callback returns +1 (recoverable): CVODE cuts the step and retries. Every CVODE failure
// throws granlc::NumericalError naming the call, the flag (e.g. CV_TOO_MUCH_WORK) and CVODE's
// message. CVODE's messages are captured, never printed. After a failure the integrator
// stays at the last successful time; call reinit() to restart.
//
// Thread-safety: none. One integrator (and its context) per thread; the problem's callbacks
// are invoked on the calling thread.
#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "solver/model/OdeProblem.hpp"
#include "solver/steady/SundialsContext.hpp"

namespace granlc::solver {

struct CvodeOptions {
  enum class LinearSolver { Auto, Dense, Gmres };
  enum class GramSchmidt { Modified, Classical };

  double rtol = 1e-8;                 // relative tolerance (>= 0)
  double atol = 1e-12;                // scalar absolute tolerance (>= 0) ...
  std::vector<double> atol_vector;    // ... or per component (size() == n) if non-empty
  LinearSolver linear_solver = LinearSolver::Auto;
  std::size_t dense_max = 400;        // Auto: Dense if n <= dense_max, else Gmres
  bool use_problem_jacobian = true;   // Dense: use problem.denseJacobian when provided
  bool use_preconditioner = true;     // Gmres: use problem.precSetup/precSolve when provided
  int krylov_dim = 30;                // Gmres: maximum Krylov subspace dimension (>= 1)
  int max_restarts = 0;               // Gmres: GMRES restarts (SPGMR default 0)
  GramSchmidt gram_schmidt = GramSchmidt::Modified;
  double eps_lin = 0.05;              // Krylov tolerance factor (CVodeSetEpsLin; CVODE default)
  long max_steps = 100000;            // internal steps per advance() call (CVodeSetMaxNumSteps)
  int max_order = 5;                  // BDF order 1..5
  std::optional<double> initial_step; // CVodeSetInitStep (default: CVODE's estimate)
  std::optional<double> max_step;     // CVodeSetMaxStep  (default: unbounded)
  bool stability_limit_detection = false;  // CVodeSetStabLimDet
};

// Counters since construction or the last reinit().
struct CvodeStats {
  long steps = 0;                    // internal steps
  long rhs_evals = 0;                // rhs calls, including those for DQ Jacobians / Jv
  long linear_setups = 0;            // linear solver setups
  long nonlinear_iterations = 0;     // Newton iterations
  long nonlinear_conv_failures = 0;  // Newton convergence failures
  long error_test_failures = 0;      // local error test failures
  long jacobian_evals = 0;           // dense Jacobian evaluations (callback or DQ)
  long linear_iterations = 0;        // Krylov iterations (0 for Dense)
  long linear_conv_failures = 0;     // Krylov convergence failures
  long prec_evals = 0;               // precSetup calls
  long prec_solves = 0;              // precSolve calls
  long warnings = 0;                 // CVODE warnings (e.g. "t + h = t"), see lastWarning()
  double last_step = 0.0;            // size of the last successful step
  double current_step = 0.0;         // step size to be tried next
  int last_order = 0;                // order of the last step
  int current_order = 0;             // order to be used next
  double t = 0.0;                    // current time of the wrapper (last returned time)
};

class CvodeIntegrator {
 public:
  using LinearSolver = CvodeOptions::LinearSolver;

  // Initialises CVODE at (t0, y0); y0.size() must equal problem.size() (> 0). Invalid
  // options throw granlc::ParameterError; SUNDIALS failures throw granlc::NumericalError.
  // If ctx is null a private SundialsContext is created.
  CvodeIntegrator(OdeProblem& problem, double t0, std::span<const double> y0,
                  const CvodeOptions& options = {},
                  std::shared_ptr<SundialsContext> ctx = nullptr);
  ~CvodeIntegrator();
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;
  CvodeIntegrator(CvodeIntegrator&&) noexcept;
  CvodeIntegrator& operator=(CvodeIntegrator&&) noexcept;

  // Integrates to tout (CV_NORMAL: internal steps may overshoot tout and y is interpolated)
  // and writes y(tout) into y (resized to n). Returns the CVODE flag (CV_SUCCESS = 0, or
  // CV_TSTOP_RETURN = 1 when a stop time left by step() was at tout); throws on failure.
  // tout equal to the current time returns the current state with CV_SUCCESS.
  int advance(double tout, std::vector<double>& y);

  // Takes one internal step (CV_ONE_STEP) without passing tout_limit (CVodeSetStopTime), and
  // writes the new time into t and the state into y. Returns true once t == tout_limit
  // exactly. Forward integration only: tout_limit < time() throws granlc::InputError;
  // tout_limit == time() returns true without stepping. Use it to monitor every step,
  // e.g. for steady-state detection (evaluate problem.rhs(t, y) yourself).
  bool step(double tout_limit, double& t, std::vector<double>& y);

  // Restarts at (t0, y0) with the same problem, options and linear solver (CVodeReInit);
  // resets the statistics.
  void reinit(double t0, std::span<const double> y0);

  CvodeStats stats() const;
  double time() const;                     // current time (last returned by CVODE)
  std::size_t size() const;
  LinearSolver linearSolver() const;       // resolved choice (never Auto)
  bool usesPreconditioner() const;         // Gmres with the problem's preconditioner
  bool usesProblemJacobian() const;        // Dense with the problem's dense Jacobian
  const std::string& lastWarning() const;  // last CVODE warning message ("" if none)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace granlc::solver
