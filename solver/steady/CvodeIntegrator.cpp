#include "solver/steady/CvodeIntegrator.hpp"

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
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

void validate(const CvodeOptions& o, std::size_t n) {
  if (!(o.rtol >= 0.0) || !std::isfinite(o.rtol)) {
    throw ParameterError("cvode.rtol", ">= 0 and finite", num(o.rtol));
  }
  if (o.atol_vector.empty()) {
    if (!(o.atol >= 0.0) || !std::isfinite(o.atol)) {
      throw ParameterError("cvode.atol", ">= 0 and finite", num(o.atol));
    }
  } else {
    if (o.atol_vector.size() != n) {
      throw ParameterError("cvode.atol_vector", "of size " + std::to_string(n),
                           "size " + std::to_string(o.atol_vector.size()));
    }
    for (double a : o.atol_vector) {
      if (!(a >= 0.0) || !std::isfinite(a)) {
        throw ParameterError("cvode.atol_vector", "entries >= 0 and finite", num(a));
      }
    }
  }
  if (o.krylov_dim < 1) {
    throw ParameterError("cvode.krylov_dim", ">= 1", std::to_string(o.krylov_dim));
  }
  if (o.max_restarts < 0) {
    throw ParameterError("cvode.max_restarts", ">= 0", std::to_string(o.max_restarts));
  }
  if (!(o.eps_lin >= 0.0)) {
    throw ParameterError("cvode.eps_lin", ">= 0", num(o.eps_lin));
  }
  if (o.max_steps < 1) {
    throw ParameterError("cvode.max_steps", ">= 1", std::to_string(o.max_steps));
  }
  if (o.max_order < 1 || o.max_order > 5) {
    throw ParameterError("cvode.max_order", "in [1, 5]", std::to_string(o.max_order));
  }
  if (o.initial_step && !(*o.initial_step > 0.0)) {
    throw ParameterError("cvode.initial_step", "> 0", num(*o.initial_step));
  }
  if (o.max_step && !(*o.max_step > 0.0)) {
    throw ParameterError("cvode.max_step", "> 0", num(*o.max_step));
  }
}

}  // namespace

struct CvodeIntegrator::Impl {
  OdeProblem* problem = nullptr;
  std::shared_ptr<SundialsContext> ctx;  // released after the SUNDIALS objects below
  std::size_t n = 0;
  CvodeOptions opt;
  LinearSolver ls_kind = LinearSolver::Dense;
  bool use_prec = false;
  bool use_jac = false;

  N_Vector y = nullptr;  // output buffer; holds the state at time t
  SundialsLinearSolver ls;
  void* mem = nullptr;

  double t = 0.0;
  bool tstop_may_be_set = false;  // CVODE may hold a stop time from step()
  std::exception_ptr pending;     // exception caught in a callback
  std::string last_error;         // CVODE's last error message
  std::string last_warning;
  long warnings = 0;

  ~Impl() {
    if (mem != nullptr) CVodeFree(&mem);
    ls.reset();
    if (y != nullptr) N_VDestroy(y);
  }

  double* data() const { return N_VGetArrayPointer(y); }

  void copyOut(std::vector<double>& out) const {
    out.resize(n);
    std::copy(data(), data() + n, out.begin());
  }

  // Rethrows a callback's exception, or throws NumericalError for a failed CVODE call.
  void finish(int flag, const char* call) {
    if (pending) {
      std::exception_ptr e = std::exchange(pending, nullptr);
      last_error.clear();
      std::rethrow_exception(e);
    }
    if (flag < 0) {
      std::string detail = std::exchange(last_error, {});
      check(flag, call, Module::Cvode, detail);
    }
  }

  // ---- C callbacks: never let an exception escape ----
  static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* ud) noexcept {
    auto* im = static_cast<Impl*>(ud);
    return guardedCallback(im->pending, [&] {
      im->problem->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
      return allFinite(N_VGetArrayPointer(ydot), im->n);
    });
  }

  static int jac(sunrealtype t, N_Vector y, N_Vector /*fy*/, SUNMatrix J, void* ud,
                 N_Vector /*tmp1*/, N_Vector /*tmp2*/, N_Vector /*tmp3*/) noexcept {
    auto* im = static_cast<Impl*>(ud);
    return guardedCallback(im->pending, [&] {
      SUNMatZero(J);
      im->problem->denseJacobian(t, N_VGetArrayPointer(y), SUNDenseMatrix_Data(J));
      return allFinite(SUNDenseMatrix_Data(J), im->n * im->n);
    });
  }

  static int psetup(sunrealtype t, N_Vector y, N_Vector /*fy*/, sunbooleantype /*jok*/,
                    sunbooleantype* jcurPtr, sunrealtype gamma, void* ud) noexcept {
    auto* im = static_cast<Impl*>(ud);
    const int flag = guardedCallback(im->pending, [&] {
      im->problem->precSetup(t, N_VGetArrayPointer(y), gamma);
      return true;
    });
    if (flag == 0) *jcurPtr = SUNTRUE;
    return flag;
  }

  static int psolve(sunrealtype /*t*/, N_Vector /*y*/, N_Vector /*fy*/, N_Vector r, N_Vector z,
                    sunrealtype /*gamma*/, sunrealtype /*delta*/, int /*lr*/, void* ud) noexcept {
    auto* im = static_cast<Impl*>(ud);
    return guardedCallback(im->pending, [&] {
      im->problem->precSolve(N_VGetArrayPointer(r), N_VGetArrayPointer(z));
      return allFinite(N_VGetArrayPointer(z), im->n);
    });
  }

  static void errHandler(int error_code, const char* /*module*/, const char* function, char* msg,
                         void* ud) noexcept {
    auto* im = static_cast<Impl*>(ud);
    try {
      std::string text = std::string(function != nullptr ? function : "CVODE") + ": " +
                         (msg != nullptr ? msg : "");
      if (error_code == CV_WARNING) {
        ++im->warnings;
        im->last_warning = std::move(text);
      } else {
        im->last_error = std::move(text);
      }
    } catch (...) {  // out of memory while formatting: drop the message
    }
  }
};

CvodeIntegrator::CvodeIntegrator(OdeProblem& problem, double t0, std::span<const double> y0,
                                 const CvodeOptions& options, std::shared_ptr<SundialsContext> ctx)
    : impl_(std::make_unique<Impl>()) {
  Impl& im = *impl_;
  im.problem = &problem;
  im.n = problem.size();
  im.opt = options;
  if (im.n == 0) throw ParameterError("ode.size", ">= 1", "0");
  if (y0.size() != im.n) {
    throw ParameterError("cvode.y0", "of size " + std::to_string(im.n),
                         "size " + std::to_string(y0.size()));
  }
  if (!std::isfinite(t0)) throw ParameterError("cvode.t0", "finite", num(t0));
  validate(options, im.n);
  im.ctx = ctx ? std::move(ctx) : std::make_shared<SundialsContext>();
  SUNContext sunctx = im.ctx->get();
  const auto nn = static_cast<sunindextype>(im.n);

  im.y = N_VNew_Serial(nn, sunctx);
  checkNotNull(im.y, "N_VNew_Serial");
  std::copy(y0.begin(), y0.end(), im.data());
  im.t = t0;

  im.mem = CVodeCreate(CV_BDF, sunctx);
  checkNotNull(im.mem, "CVodeCreate");
  check(CVodeSetErrHandlerFn(im.mem, &Impl::errHandler, &im), "CVodeSetErrHandlerFn");
  check(CVodeInit(im.mem, &Impl::rhs, t0, im.y), "CVodeInit", Module::Cvode, im.last_error);
  check(CVodeSetUserData(im.mem, &im), "CVodeSetUserData");

  if (options.atol_vector.empty()) {
    check(CVodeSStolerances(im.mem, options.rtol, options.atol), "CVodeSStolerances");
  } else {
    N_Vector av = N_VNew_Serial(nn, sunctx);
    checkNotNull(av, "N_VNew_Serial");
    std::copy(options.atol_vector.begin(), options.atol_vector.end(), N_VGetArrayPointer(av));
    const int flag = CVodeSVtolerances(im.mem, options.rtol, av);  // CVODE keeps a copy
    N_VDestroy(av);
    check(flag, "CVodeSVtolerances", Module::Cvode, im.last_error);
  }

  check(CVodeSetMaxNumSteps(im.mem, options.max_steps), "CVodeSetMaxNumSteps");
  check(CVodeSetMaxOrd(im.mem, options.max_order), "CVodeSetMaxOrd");
  check(CVodeSetStabLimDet(im.mem, options.stability_limit_detection ? SUNTRUE : SUNFALSE),
        "CVodeSetStabLimDet");
  if (options.initial_step)
    check(CVodeSetInitStep(im.mem, *options.initial_step), "CVodeSetInitStep");
  if (options.max_step) check(CVodeSetMaxStep(im.mem, *options.max_step), "CVodeSetMaxStep");

  im.ls_kind = options.linear_solver;
  if (im.ls_kind == LinearSolver::Auto) {
    im.ls_kind = im.n <= options.dense_max ? LinearSolver::Dense : LinearSolver::Gmres;
  }
  if (im.ls_kind == LinearSolver::Dense) {
    im.ls = SundialsLinearSolver::dense(im.y, im.n, sunctx);
    check(CVodeSetLinearSolver(im.mem, im.ls.solver(), im.ls.matrix()), "CVodeSetLinearSolver");
    im.use_jac = options.use_problem_jacobian && problem.hasDenseJacobian();
    if (im.use_jac) check(CVodeSetJacFn(im.mem, &Impl::jac), "CVodeSetJacFn");
  } else {
    im.use_prec = options.use_preconditioner && problem.hasPreconditioner();
    SundialsLinearSolver::GmresSettings gmres;
    gmres.preconditioning =
        im.use_prec ? SundialsLinearSolver::Preconditioning::Left : SundialsLinearSolver::Preconditioning::None;
    gmres.krylov_dim = options.krylov_dim;
    gmres.max_restarts = options.max_restarts;
    gmres.modified_gram_schmidt = options.gram_schmidt == CvodeOptions::GramSchmidt::Modified;
    im.ls = SundialsLinearSolver::gmres(im.y, gmres, sunctx);
    check(CVodeSetLinearSolver(im.mem, im.ls.solver(), nullptr), "CVodeSetLinearSolver");
    check(CVodeSetEpsLin(im.mem, options.eps_lin), "CVodeSetEpsLin");
    if (im.use_prec) {
      check(CVodeSetPreconditioner(im.mem, &Impl::psetup, &Impl::psolve), "CVodeSetPreconditioner");
    }
  }
}

CvodeIntegrator::~CvodeIntegrator() = default;
CvodeIntegrator::CvodeIntegrator(CvodeIntegrator&&) noexcept = default;
CvodeIntegrator& CvodeIntegrator::operator=(CvodeIntegrator&&) noexcept = default;

int CvodeIntegrator::advance(double tout, std::vector<double>& y) {
  if (!impl_) throw std::logic_error("CvodeIntegrator: use after move");
  Impl& im = *impl_;
  if (tout == im.t) {
    im.copyOut(y);
    return CV_SUCCESS;
  }
  if (!std::isfinite(tout)) throw InputError("CvodeIntegrator::advance: tout is not finite");
  if (im.tstop_may_be_set) {
    // A stop time left by step() would end this call early: move it to tout. (SUNDIALS 6.4
    // has no CVodeClearStopTime.) If tout lies within the last step CVODE only interpolates.
    sunrealtype tn = im.t;
    check(CVodeGetCurrentTime(im.mem, &tn), "CVodeGetCurrentTime");
    if (tout > tn) {
      check(CVodeSetStopTime(im.mem, tout), "CVodeSetStopTime", Module::Cvode, im.last_error);
    }
  }
  sunrealtype tret = im.t;
  const int flag = CVode(im.mem, tout, im.y, &tret, CV_NORMAL);
  if (flag == CV_TSTOP_RETURN) im.tstop_may_be_set = false;
  im.t = tret;
  im.finish(flag, "CVode");
  im.copyOut(y);
  return flag;
}

bool CvodeIntegrator::step(double tout_limit, double& t, std::vector<double>& y) {
  if (!impl_) throw std::logic_error("CvodeIntegrator: use after move");
  Impl& im = *impl_;
  if (!std::isfinite(tout_limit)) {
    throw InputError("CvodeIntegrator::step: tout_limit is not finite");
  }
  if (tout_limit < im.t) {
    throw InputError("CvodeIntegrator::step: tout_limit " + num(tout_limit) +
                     " is behind the current time " + num(im.t));
  }
  if (tout_limit == im.t) {
    t = im.t;
    im.copyOut(y);
    return true;
  }
  sunrealtype tn = im.t;
  check(CVodeGetCurrentTime(im.mem, &tn), "CVodeGetCurrentTime");
  sunrealtype tret = im.t;
  int flag = 0;
  if (tout_limit <= tn) {
    // A previous advance() already stepped past tout_limit: interpolate, do not step.
    flag = CVode(im.mem, tout_limit, im.y, &tret, CV_NORMAL);
  } else {
    check(CVodeSetStopTime(im.mem, tout_limit), "CVodeSetStopTime", Module::Cvode, im.last_error);
    im.tstop_may_be_set = true;
    flag = CVode(im.mem, tout_limit, im.y, &tret, CV_ONE_STEP);
    if (flag == CV_TSTOP_RETURN) im.tstop_may_be_set = false;
  }
  im.t = tret;
  im.finish(flag, "CVode");
  t = tret;
  im.copyOut(y);
  return tret >= tout_limit;
}

void CvodeIntegrator::reinit(double t0, std::span<const double> y0) {
  if (!impl_) throw std::logic_error("CvodeIntegrator: use after move");
  Impl& im = *impl_;
  if (y0.size() != im.n) {
    throw ParameterError("cvode.y0", "of size " + std::to_string(im.n),
                         "size " + std::to_string(y0.size()));
  }
  if (!std::isfinite(t0)) throw ParameterError("cvode.t0", "finite", num(t0));
  std::copy(y0.begin(), y0.end(), im.data());
  im.pending = nullptr;
  im.last_error.clear();
  im.last_warning.clear();
  im.warnings = 0;
  check(CVodeReInit(im.mem, t0, im.y), "CVodeReInit", Module::Cvode, im.last_error);
  im.t = t0;
}

CvodeStats CvodeIntegrator::stats() const {
  if (!impl_) throw std::logic_error("CvodeIntegrator: use after move");
  const Impl& im = *impl_;
  CvodeStats s;
  void* m = im.mem;
  long nfe = 0, nfels = 0;
  check(CVodeGetNumSteps(m, &s.steps), "CVodeGetNumSteps");
  check(CVodeGetNumRhsEvals(m, &nfe), "CVodeGetNumRhsEvals");
  check(CVodeGetNumLinRhsEvals(m, &nfels), "CVodeGetNumLinRhsEvals");
  s.rhs_evals = nfe + nfels;
  check(CVodeGetNumLinSolvSetups(m, &s.linear_setups), "CVodeGetNumLinSolvSetups");
  check(CVodeGetNumNonlinSolvIters(m, &s.nonlinear_iterations), "CVodeGetNumNonlinSolvIters");
  check(CVodeGetNumNonlinSolvConvFails(m, &s.nonlinear_conv_failures),
        "CVodeGetNumNonlinSolvConvFails");
  check(CVodeGetNumErrTestFails(m, &s.error_test_failures), "CVodeGetNumErrTestFails");
  check(CVodeGetNumJacEvals(m, &s.jacobian_evals), "CVodeGetNumJacEvals");
  check(CVodeGetNumLinIters(m, &s.linear_iterations), "CVodeGetNumLinIters");
  check(CVodeGetNumLinConvFails(m, &s.linear_conv_failures), "CVodeGetNumLinConvFails");
  check(CVodeGetNumPrecEvals(m, &s.prec_evals), "CVodeGetNumPrecEvals");
  check(CVodeGetNumPrecSolves(m, &s.prec_solves), "CVodeGetNumPrecSolves");
  check(CVodeGetLastStep(m, &s.last_step), "CVodeGetLastStep");
  check(CVodeGetCurrentStep(m, &s.current_step), "CVodeGetCurrentStep");
  check(CVodeGetLastOrder(m, &s.last_order), "CVodeGetLastOrder");
  check(CVodeGetCurrentOrder(m, &s.current_order), "CVodeGetCurrentOrder");
  s.warnings = im.warnings;
  s.t = im.t;
  return s;
}

double CvodeIntegrator::time() const { return impl_ ? impl_->t : 0.0; }
std::size_t CvodeIntegrator::size() const { return impl_ ? impl_->n : 0; }
CvodeIntegrator::LinearSolver CvodeIntegrator::linearSolver() const {
  return impl_ ? impl_->ls_kind : LinearSolver::Auto;
}
bool CvodeIntegrator::usesPreconditioner() const { return impl_ && impl_->use_prec; }
bool CvodeIntegrator::usesProblemJacobian() const { return impl_ && impl_->use_jac; }
const std::string& CvodeIntegrator::lastWarning() const {
  static const std::string empty;
  return impl_ ? impl_->last_warning : empty;
}

}  // namespace granlc::solver
