#include "solver/steady/KinsolSolver.hpp"

#include <kinsol/kinsol.h>
#include <kinsol/kinsol_ls.h>
#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <utility>

#include "core/Error.hpp"
#include "solver/steady/SundialsCallbacks.hpp"
#include "solver/steady/SundialsLinearSolver.hpp"

namespace granlc::solver {

using sundials::check;
using sundials::checkNotNull;
using sundials::Module;
using sundials::allFinite;
using sundials::guardedCallback;
const auto num = sundials::exactNumber;

namespace {

void validateVector(const std::vector<double>& v, std::size_t n, const char* name, bool positive) {
  if (v.empty()) return;
  if (v.size() != n) {
    throw ParameterError(name, "of size " + std::to_string(n), "size " + std::to_string(v.size()));
  }
  for (double x : v) {
    if (positive ? !(x > 0.0 && std::isfinite(x))
                 : !(x == 0.0 || x == 1.0 || x == -1.0 || x == 2.0 || x == -2.0)) {
      throw ParameterError(name, positive ? "entries > 0 and finite" : "entries in {0, ±1, ±2}",
                           num(x));
    }
  }
}

void validate(const KinsolOptions& o, std::size_t n) {
  if (!(o.fnormtol > 0.0) || !std::isfinite(o.fnormtol)) {
    throw ParameterError("kinsol.fnormtol", "> 0 and finite", num(o.fnormtol));
  }
  if (o.scsteptol && !(*o.scsteptol > 0.0)) {
    throw ParameterError("kinsol.scsteptol", "> 0", num(*o.scsteptol));
  }
  if (o.max_iterations < 1) {
    throw ParameterError("kinsol.max_iterations", ">= 1", std::to_string(o.max_iterations));
  }
  if (o.max_setup_calls < 1) {
    throw ParameterError("kinsol.max_setup_calls", ">= 1", std::to_string(o.max_setup_calls));
  }
  if (o.krylov_dim < 1) {
    throw ParameterError("kinsol.krylov_dim", ">= 1", std::to_string(o.krylov_dim));
  }
  if (o.max_restarts < 0) {
    throw ParameterError("kinsol.max_restarts", ">= 0", std::to_string(o.max_restarts));
  }
  if (o.max_newton_step && !(*o.max_newton_step > 0.0)) {
    throw ParameterError("kinsol.max_newton_step", "> 0", num(*o.max_newton_step));
  }
  validateVector(o.u_scale, n, "kinsol.u_scale", true);
  validateVector(o.f_scale, n, "kinsol.f_scale", true);
  validateVector(o.constraints, n, "kinsol.constraints", false);
}

// KINSol outcomes that are numerical non-convergence (reported), not usage errors (thrown).
bool isNonConvergence(int flag) {
  switch (flag) {
    case KIN_STEP_LT_STPTOL:
    case KIN_LINESEARCH_NONCONV:
    case KIN_MAXITER_REACHED:
    case KIN_MXNEWT_5X_EXCEEDED:
    case KIN_LINESEARCH_BCFAIL:
    case KIN_LINSOLV_NO_RECOVERY:
    case KIN_LSETUP_FAIL:
    case KIN_LSOLVE_FAIL:
    case KIN_FIRST_SYSFUNC_ERR:
    case KIN_REPTD_SYSFUNC_ERR:
      return true;
    default:
      return false;
  }
}

}  // namespace

struct KinsolSolver::Impl {
  NonlinearProblem* problem = nullptr;
  std::shared_ptr<SundialsContext> ctx;  // released after the SUNDIALS objects below
  std::size_t n = 0;
  KinsolOptions opt;
  LinearSolver ls_kind = LinearSolver::Dense;
  bool use_prec = false;
  bool use_jac = false;

  N_Vector u = nullptr;
  N_Vector uscale = nullptr;
  N_Vector fscale = nullptr;
  SundialsLinearSolver ls;
  void* mem = nullptr;

  std::vector<double> work;  // right-hand side copy for the in-place preconditioner solve
  std::exception_ptr pending;
  std::string last_message;

  ~Impl() {
    if (mem != nullptr) KINFree(&mem);
    ls.reset();
    if (fscale != nullptr) N_VDestroy(fscale);
    if (uscale != nullptr) N_VDestroy(uscale);
    if (u != nullptr) N_VDestroy(u);
  }

  // ---- C callbacks: never let an exception escape ----
  static int func(N_Vector uu, N_Vector fval, void* ud) noexcept {
    auto* im = static_cast<Impl*>(ud);
    return guardedCallback(im->pending, [&] {
      im->problem->residual(N_VGetArrayPointer(uu), N_VGetArrayPointer(fval));
      return allFinite(N_VGetArrayPointer(fval), im->n);
    });
  }

  static int jac(N_Vector uu, N_Vector /*fu*/, SUNMatrix J, void* ud, N_Vector /*tmp1*/,
                 N_Vector /*tmp2*/) noexcept {
    auto* im = static_cast<Impl*>(ud);
    return guardedCallback(im->pending, [&] {
      SUNMatZero(J);
      im->problem->denseJacobian(N_VGetArrayPointer(uu), SUNDenseMatrix_Data(J));
      return allFinite(SUNDenseMatrix_Data(J), im->n * im->n);
    });
  }

  static int psetup(N_Vector uu, N_Vector /*uscale*/, N_Vector /*fval*/, N_Vector /*fscale*/,
                    void* ud) noexcept {
    auto* im = static_cast<Impl*>(ud);
    return guardedCallback(im->pending, [&] {
      im->problem->precSetup(N_VGetArrayPointer(uu));
      return true;
    });
  }

  // KINSOL 6: solve P z = v in place (v holds r on entry, z on return).
  static int psolve(N_Vector /*uu*/, N_Vector /*uscale*/, N_Vector /*fval*/, N_Vector /*fscale*/,
                    N_Vector vv, void* ud) noexcept {
    auto* im = static_cast<Impl*>(ud);
    double* v = N_VGetArrayPointer(vv);
    return guardedCallback(im->pending, [&] {
      std::copy(v, v + im->n, im->work.begin());
      im->problem->precSolve(im->work.data(), v);
      return allFinite(v, im->n);
    });
  }

  static void errHandler(int /*error_code*/, const char* /*module*/, const char* function,
                         char* msg, void* ud) noexcept {
    auto* im = static_cast<Impl*>(ud);
    try {
      im->last_message = std::string(function != nullptr ? function : "KINSOL") + ": " +
                         (msg != nullptr ? msg : "");
    } catch (...) {  // out of memory while formatting: drop the message
    }
  }
};

KinsolSolver::KinsolSolver(NonlinearProblem& problem, const KinsolOptions& options,
                           std::shared_ptr<SundialsContext> ctx)
    : impl_(std::make_unique<Impl>()) {
  Impl& im = *impl_;
  im.problem = &problem;
  im.n = problem.size();
  im.opt = options;
  if (im.n == 0) throw ParameterError("nonlinear.size", ">= 1", "0");
  validate(options, im.n);
  im.ctx = ctx ? std::move(ctx) : std::make_shared<SundialsContext>();
  SUNContext sunctx = im.ctx->get();
  const auto nn = static_cast<sunindextype>(im.n);
  im.work.assign(im.n, 0.0);

  im.u = N_VNew_Serial(nn, sunctx);
  checkNotNull(im.u, "N_VNew_Serial");
  im.uscale = N_VNew_Serial(nn, sunctx);
  checkNotNull(im.uscale, "N_VNew_Serial");
  im.fscale = N_VNew_Serial(nn, sunctx);
  checkNotNull(im.fscale, "N_VNew_Serial");
  N_VConst(0.0, im.u);
  N_VConst(1.0, im.uscale);
  N_VConst(1.0, im.fscale);
  if (!options.u_scale.empty()) {
    std::copy(options.u_scale.begin(), options.u_scale.end(), N_VGetArrayPointer(im.uscale));
  }
  if (!options.f_scale.empty()) {
    std::copy(options.f_scale.begin(), options.f_scale.end(), N_VGetArrayPointer(im.fscale));
  }

  im.mem = KINCreate(sunctx);
  checkNotNull(im.mem, "KINCreate");
  check(KINSetErrHandlerFn(im.mem, &Impl::errHandler, &im), "KINSetErrHandlerFn");
  check(KINInit(im.mem, &Impl::func, im.u), "KINInit", Module::Kinsol, im.last_message);
  check(KINSetUserData(im.mem, &im), "KINSetUserData");
  check(KINSetPrintLevel(im.mem, 0), "KINSetPrintLevel");
  check(KINSetFuncNormTol(im.mem, options.fnormtol), "KINSetFuncNormTol");
  if (options.scsteptol)
    check(KINSetScaledStepTol(im.mem, *options.scsteptol), "KINSetScaledStepTol");
  check(KINSetNumMaxIters(im.mem, options.max_iterations), "KINSetNumMaxIters");
  check(KINSetMaxSetupCalls(im.mem, options.max_setup_calls), "KINSetMaxSetupCalls");
  if (options.max_newton_step) {
    check(KINSetMaxNewtonStep(im.mem, *options.max_newton_step), "KINSetMaxNewtonStep");
  }
  if (!options.constraints.empty()) {
    N_Vector c = N_VNew_Serial(nn, sunctx);
    checkNotNull(c, "N_VNew_Serial");
    std::copy(options.constraints.begin(), options.constraints.end(), N_VGetArrayPointer(c));
    const int flag = KINSetConstraints(im.mem, c);  // KINSOL keeps a copy
    N_VDestroy(c);
    check(flag, "KINSetConstraints", Module::Kinsol, im.last_message);
  }

  im.ls_kind = options.linear_solver;
  if (im.ls_kind == LinearSolver::Auto) {
    im.ls_kind = im.n <= options.dense_max ? LinearSolver::Dense : LinearSolver::Gmres;
  }
  if (im.ls_kind == LinearSolver::Dense) {
    im.ls = SundialsLinearSolver::dense(im.u, im.n, sunctx);
    check(KINSetLinearSolver(im.mem, im.ls.solver(), im.ls.matrix()), "KINSetLinearSolver");
    im.use_jac = options.use_problem_jacobian && problem.hasDenseJacobian();
    if (im.use_jac) check(KINSetJacFn(im.mem, &Impl::jac), "KINSetJacFn");
  } else {
    im.use_prec = options.use_preconditioner && problem.hasPreconditioner();
    SundialsLinearSolver::GmresSettings gmres;
    gmres.preconditioning =
        im.use_prec ? SundialsLinearSolver::Preconditioning::Right : SundialsLinearSolver::Preconditioning::None;
    gmres.krylov_dim = options.krylov_dim;
    gmres.max_restarts = options.max_restarts;
    gmres.modified_gram_schmidt = options.gram_schmidt == KinsolOptions::GramSchmidt::Modified;
    im.ls = SundialsLinearSolver::gmres(im.u, gmres, sunctx);
    check(KINSetLinearSolver(im.mem, im.ls.solver(), nullptr), "KINSetLinearSolver");
    if (im.use_prec) {
      check(KINSetPreconditioner(im.mem, &Impl::psetup, &Impl::psolve), "KINSetPreconditioner");
    }
  }
}

KinsolSolver::~KinsolSolver() = default;
KinsolSolver::KinsolSolver(KinsolSolver&&) noexcept = default;
KinsolSolver& KinsolSolver::operator=(KinsolSolver&&) noexcept = default;

KinsolResult KinsolSolver::solve(std::vector<double>& y) {
  if (!impl_) throw std::logic_error("KinsolSolver: use after move");
  Impl& im = *impl_;
  if (y.size() != im.n) {
    throw ParameterError("kinsol.y", "of size " + std::to_string(im.n),
                         "size " + std::to_string(y.size()));
  }
  std::copy(y.begin(), y.end(), N_VGetArrayPointer(im.u));
  im.pending = nullptr;
  im.last_message.clear();

  const int strategy =
      im.opt.strategy == KinsolOptions::Strategy::LineSearch ? KIN_LINESEARCH : KIN_NONE;
  const int flag = KINSol(im.mem, im.u, strategy, im.uscale, im.fscale);
  const double* u = N_VGetArrayPointer(im.u);
  std::copy(u, u + im.n, y.begin());

  if (im.pending) {
    std::exception_ptr e = std::exchange(im.pending, nullptr);
    std::rethrow_exception(e);
  }
  KinsolResult r;
  r.flag = flag;
  r.flag_name = sundials::flagName(flag, Module::Kinsol);
  r.message = std::exchange(im.last_message, {});
  r.converged = flag == KIN_SUCCESS || flag == KIN_INITIAL_GUESS_OK;
  if (!r.converged && flag < 0 && !isNonConvergence(flag)) {
    check(flag, "KINSol", Module::Kinsol, r.message);
  }
  long nfe = 0, nfels = 0;
  check(KINGetNumNonlinSolvIters(im.mem, &r.iterations), "KINGetNumNonlinSolvIters");
  check(KINGetNumFuncEvals(im.mem, &nfe), "KINGetNumFuncEvals");
  check(KINGetNumLinFuncEvals(im.mem, &nfels), "KINGetNumLinFuncEvals");
  r.residual_evals = nfe + nfels;
  check(KINGetNumLinIters(im.mem, &r.linear_iterations), "KINGetNumLinIters");
  check(KINGetNumBacktrackOps(im.mem, &r.backtracks), "KINGetNumBacktrackOps");
  check(KINGetNumJacEvals(im.mem, &r.jacobian_evals), "KINGetNumJacEvals");
  check(KINGetNumPrecEvals(im.mem, &r.prec_evals), "KINGetNumPrecEvals");
  check(KINGetNumPrecSolves(im.mem, &r.prec_solves), "KINGetNumPrecSolves");
  check(KINGetFuncNorm(im.mem, &r.fnorm), "KINGetFuncNorm");
  return r;
}

std::size_t KinsolSolver::size() const { return impl_ ? impl_->n : 0; }
KinsolSolver::LinearSolver KinsolSolver::linearSolver() const {
  return impl_ ? impl_->ls_kind : LinearSolver::Auto;
}
bool KinsolSolver::usesPreconditioner() const { return impl_ && impl_->use_prec; }
bool KinsolSolver::usesProblemJacobian() const { return impl_ && impl_->use_jac; }

}  // namespace granlc::solver
