#pragma once
// Abstract problems handed to the SUNDIALS wrappers (CvodeIntegrator, KinsolSolver).
// The physics (right-hand side, Jacobian approximations) lives in classes derived from
// these; the wrappers own the SUNDIALS context and memory and know no physics.
#include <cstddef>

namespace granlc::solver {

// dy/dt = rhs(t, y). For granlc "t" is the accumulated strain γ.
class OdeProblem {
 public:
  virtual ~OdeProblem() = default;
  virtual std::size_t size() const = 0;
  virtual void rhs(double t, const double* y, double* ydot) = 0;

  // Optional left preconditioner for Krylov solves of (I − gamma·J) x = r, J = ∂rhs/∂y.
  virtual bool hasPreconditioner() const { return false; }
  // Called when CVODE asks for a (re)setup at (t, y) with the current gamma.
  virtual void precSetup(double /*t*/, const double* /*y*/, double /*gamma*/) {}
  // z = P⁻¹ r.
  virtual void precSolve(const double* r, double* z) { (void)r; (void)z; }

  // Optional dense Jacobian J = ∂rhs/∂y at (t, y), used by CvodeIntegrator's Dense linear
  // solver (without it CVODE uses difference quotients). J is n×n column-major,
  // J(i, j) = colMajor[i + j·n]; the caller zeroes it first, so only nonzeros need writing.
  virtual bool hasDenseJacobian() const { return false; }
  virtual void denseJacobian(double /*t*/, const double* /*y*/, double* /*colMajor*/) {}
};

// F(y) = 0.
class NonlinearProblem {
 public:
  virtual ~NonlinearProblem() = default;
  virtual std::size_t size() const = 0;
  virtual void residual(const double* y, double* F) = 0;

  // Optional right preconditioner for Krylov solves of J x = r, J = ∂F/∂y.
  virtual bool hasPreconditioner() const { return false; }
  virtual void precSetup(const double* /*y*/) {}
  virtual void precSolve(const double* r, double* z) { (void)r; (void)z; }

  // Optional dense Jacobian J = ∂F/∂y, n×n column-major (J(i, j) = colMajor[i + j·n]),
  // zeroed by the caller; used by KinsolSolver's Dense linear solver (else difference
  // quotients).
  virtual bool hasDenseJacobian() const { return false; }
  virtual void denseJacobian(const double* /*y*/, double* /*colMajor*/) {}
};

}  // namespace granlc::solver
