#include "stats/NonlinearLeastSquares.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <utility>

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>

#include "core/Error.hpp"

namespace granlc::stats {
namespace {

std::string fmtValue(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

struct WorkspaceDeleter {
  void operator()(gsl_multifit_nlinear_workspace* w) const { gsl_multifit_nlinear_free(w); }
};
struct VectorDeleter {
  void operator()(gsl_vector* v) const { gsl_vector_free(v); }
};
struct MatrixDeleter {
  void operator()(gsl_matrix* m) const { gsl_matrix_free(m); }
};
using WorkspacePtr = std::unique_ptr<gsl_multifit_nlinear_workspace, WorkspaceDeleter>;
using VectorPtr = std::unique_ptr<gsl_vector, VectorDeleter>;
using MatrixPtr = std::unique_ptr<gsl_matrix, MatrixDeleter>;

VectorPtr allocVector(std::size_t n) {
  VectorPtr v(gsl_vector_alloc(n));
  if (!v) throw NumericalError("fit: GSL vector allocation failed");
  return v;
}
MatrixPtr allocMatrix(std::size_t n, std::size_t m) {
  MatrixPtr a(gsl_matrix_alloc(n, m));
  if (!a) throw NumericalError("fit: GSL matrix allocation failed");
  return a;
}

// What the GSL callbacks see.
struct Problem {
  const std::vector<double>* x;
  const std::vector<double>* y;
  const NonlinearLeastSquares::Model* model;
  const NonlinearLeastSquares::Gradient* gradient;
  Eigen::VectorXd p;
  Eigen::VectorXd grad;
};

void load(Problem& pr, const gsl_vector* v) {
  for (std::size_t j = 0; j < v->size; ++j) pr.p(static_cast<Eigen::Index>(j)) = gsl_vector_get(v, j);
}

// Unweighted residuals r_i = g(x_i; p) − y_i; GSL applies √w_i itself (winit).
int residualCallback(const gsl_vector* v, void* data, gsl_vector* f) {
  auto& pr = *static_cast<Problem*>(data);
  load(pr, v);
  for (std::size_t i = 0; i < pr.x->size(); ++i) {
    const double r = (*pr.model)((*pr.x)[i], pr.p) - (*pr.y)[i];
    if (!std::isfinite(r)) return GSL_EBADFUNC;
    gsl_vector_set(f, i, r);
  }
  return GSL_SUCCESS;
}

int jacobianCallback(const gsl_vector* v, void* data, gsl_matrix* J) {
  auto& pr = *static_cast<Problem*>(data);
  load(pr, v);
  for (std::size_t i = 0; i < pr.x->size(); ++i) {
    pr.grad.setZero();
    (*pr.gradient)((*pr.x)[i], pr.p, pr.grad);
    for (std::size_t j = 0; j < v->size; ++j) {
      const double d = pr.grad(static_cast<Eigen::Index>(j));
      if (!std::isfinite(d)) return GSL_EBADFUNC;
      gsl_matrix_set(J, i, j, d);
    }
  }
  return GSL_SUCCESS;
}

}  // namespace

NonlinearLeastSquares::NonlinearLeastSquares(std::vector<std::string> parameterNames, Model model,
                                             Gradient gradient)
    : NonlinearLeastSquares(std::move(parameterNames), std::move(model), std::move(gradient), Options{}) {}

NonlinearLeastSquares::NonlinearLeastSquares(std::vector<std::string> parameterNames, Model model,
                                             Gradient gradient, Options options)
    : names_(std::move(parameterNames)),
      model_(std::move(model)),
      gradient_(std::move(gradient)),
      options_(std::move(options)) {
  if (names_.empty()) throw InputError(options_.context + ": no parameters to fit");
  if (!model_) throw InputError(options_.context + ": no model function");
  if (options_.maxIterations < 1)
    throw ParameterError(options_.context + " maxIterations", ">= 1", std::to_string(options_.maxIterations));
}

void NonlinearLeastSquares::requireFinite(const std::vector<double>& v, const std::string& context,
                                          const std::string& name) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw InputError(context + ": " + name + "[" + std::to_string(i) + "] is not finite (" + fmtValue(v[i]) +
                       ")");
}

void NonlinearLeastSquares::requirePositive(const std::vector<double>& v, const std::string& context,
                                            const std::string& name) {
  requireFinite(v, context, name);
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!(v[i] > 0.0))
      throw InputError(context + ": " + name + "[" + std::to_string(i) + "] must be > 0, got " + fmtValue(v[i]));
}

namespace {

// Throws InputError for data a fit cannot use (lengths, too few points, non-finite values,
// σ ≤ 0); the message names the fit (options.context) and the column.
void checkFitInputs(const NonlinearLeastSquares::Options& options, const std::vector<std::string>& names,
                    const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& sigma,
                    const Eigen::VectorXd& p0) {
  const std::string& ctx = options.context;
  const std::size_t n = x.size();
  const std::size_t np = names.size();
  if (y.size() != n)
    throw InputError(ctx + ": " + options.xName + " and " + options.yName + " have different lengths (" +
                     std::to_string(n) + " and " + std::to_string(y.size()) + ")");
  if (!sigma.empty() && sigma.size() != n)
    throw InputError(ctx + ": sigma has " + std::to_string(sigma.size()) + " entries for " + std::to_string(n) +
                     " points");
  if (n <= np)
    throw InputError(ctx + ": too few points (" + std::to_string(n) + ") for " + std::to_string(np) +
                     " parameters; need at least " + std::to_string(np + 1));
  if (static_cast<std::size_t>(p0.size()) != np)
    throw InputError(ctx + ": initial guess has " + std::to_string(p0.size()) + " entries for " +
                     std::to_string(np) + " parameters");
  NonlinearLeastSquares::requireFinite(x, ctx, options.xName);
  NonlinearLeastSquares::requireFinite(y, ctx, options.yName);
  if (!sigma.empty()) NonlinearLeastSquares::requirePositive(sigma, ctx, "sigma");
  for (std::size_t j = 0; j < np; ++j)
    if (!std::isfinite(p0(static_cast<Eigen::Index>(j))))
      throw InputError(ctx + ": initial guess for " + names[j] + " is not finite");
}

// The workspace started at `start`, with weights 1/σ² when σ is given; the GSL status.
int initialise(gsl_multifit_nlinear_workspace* w, gsl_multifit_nlinear_fdf& fdf, const gsl_vector* start,
               const std::vector<double>& sigma) {
  if (sigma.empty()) return gsl_multifit_nlinear_init(start, &fdf, w);
  VectorPtr wts = allocVector(sigma.size());
  for (std::size_t i = 0; i < sigma.size(); ++i) gsl_vector_set(wts.get(), i, 1.0 / (sigma[i] * sigma[i]));
  return gsl_multifit_nlinear_winit(start, wts.get(), &fdf, w);
}

// GSL's gradient test at the current iterate, for a driver that made no acceptable step
// (GSL returns GSL_EMAXITER with info = GSL_ENOPROG when this happens on the first
// iteration): happens when the start already is the minimum (exact data, a linear model
// started at its solution). max_j |g_j| max(|p_j|, 1) / max(½ fᵀf, 1) ≤ √ε, g = Jᵀ √W f.
bool gradientTestHolds(gsl_multifit_nlinear_workspace* w, std::size_t n, std::size_t np) {
  const gsl_matrix* J = gsl_multifit_nlinear_jac(w);
  const gsl_vector* fw = gsl_multifit_nlinear_residual(w);
  const gsl_vector* pos = gsl_multifit_nlinear_position(w);
  double ff = 0.0;
  gsl_blas_ddot(fw, fw, &ff);
  double worst = 0.0;
  for (std::size_t j = 0; j < np; ++j) {
    double g = 0.0;
    for (std::size_t i = 0; i < n; ++i) g += gsl_matrix_get(J, i, j) * gsl_vector_get(fw, i);
    worst = std::max(worst, std::abs(g) * std::max(std::abs(gsl_vector_get(pos, j)), 1.0));
  }
  return worst / std::max(0.5 * ff, 1.0) <= 1.4901161193847656e-08;
}

// The solution into r: values, χ² (of the weighted residual √w_i r_i), covariance (scaled
// by χ²/dof when r.errorsScaled) and errors.
void storeSolution(gsl_multifit_nlinear_workspace* w, std::size_t np, const std::string& ctx, FitResult& r) {
  const gsl_vector* best = gsl_multifit_nlinear_position(w);
  r.values.resize(static_cast<Eigen::Index>(np));
  for (std::size_t j = 0; j < np; ++j) r.values(static_cast<Eigen::Index>(j)) = gsl_vector_get(best, j);

  // The stored residual is the weighted one, √w_i r_i.
  const gsl_vector* f = gsl_multifit_nlinear_residual(w);
  double chi2 = 0.0;
  const int dstatus = gsl_blas_ddot(f, f, &chi2);
  if (dstatus != GSL_SUCCESS || !std::isfinite(chi2))
    throw NumericalError(ctx + ": non-finite chi-square at the solution");
  r.chi2 = chi2;

  MatrixPtr covar = allocMatrix(np, np);
  const int status = gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w), 0.0, covar.get());
  if (status != GSL_SUCCESS)
    throw NumericalError(ctx + ": cannot compute the parameter covariance (" + std::string(gsl_strerror(status)) +
                         ")");
  const double scale = r.errorsScaled ? chi2 / r.dof : 1.0;
  r.covariance.resize(static_cast<Eigen::Index>(np), static_cast<Eigen::Index>(np));
  for (std::size_t a = 0; a < np; ++a)
    for (std::size_t b = 0; b < np; ++b)
      r.covariance(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) = scale * gsl_matrix_get(covar.get(), a, b);
  r.errors = r.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
  if (!r.errors.allFinite()) throw NumericalError(ctx + ": non-finite parameter errors (degenerate fit)");
}

}  // namespace

FitResult NonlinearLeastSquares::fit(const std::vector<double>& x, const std::vector<double>& y,
                                     const std::vector<double>& sigma, const Eigen::VectorXd& p0) const {
  const std::string& ctx = options_.context;
  const std::size_t n = x.size();
  const std::size_t np = names_.size();
  checkFitInputs(options_, names_, x, y, sigma, p0);

  gsl_set_error_handler_off();

  Problem pr{&x, &y, &model_, &gradient_, p0, Eigen::VectorXd::Zero(static_cast<Eigen::Index>(np))};
  gsl_multifit_nlinear_fdf fdf;
  fdf.f = residualCallback;
  fdf.df = gradient_ ? jacobianCallback : nullptr;
  fdf.fvv = nullptr;
  fdf.n = n;
  fdf.p = np;
  fdf.params = &pr;

  gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
  params.trs = gsl_multifit_nlinear_trs_lm;
  params.fdtype = options_.centralDifferences ? GSL_MULTIFIT_NLINEAR_CTRDIFF : GSL_MULTIFIT_NLINEAR_FWDIFF;

  WorkspacePtr w(gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, n, np));
  if (!w) throw NumericalError(ctx + ": GSL workspace allocation failed");

  VectorPtr start = allocVector(np);
  for (std::size_t j = 0; j < np; ++j) gsl_vector_set(start.get(), j, p0(static_cast<Eigen::Index>(j)));
  int status = initialise(w.get(), fdf, start.get(), sigma);
  if (status != GSL_SUCCESS)
    throw NumericalError(ctx + ": cannot evaluate the model at the initial guess (" +
                         std::string(gsl_strerror(status)) + ")");

  int info = 0;
  status = gsl_multifit_nlinear_driver(static_cast<std::size_t>(options_.maxIterations), options_.xtol,
                                       options_.gtol, options_.ftol, nullptr, nullptr, &info, w.get());
  // GSL_EMAXITER and GSL_ENOPROG leave a usable (best so far) iterate: reported as not converged.
  if (status != GSL_SUCCESS && status != GSL_EMAXITER && status != GSL_ENOPROG)
    throw NumericalError(ctx + ": GSL nonlinear least squares failed (" + std::string(gsl_strerror(status)) + ")");

  FitResult r;
  r.names = names_;
  // Without an acceptable step, converged if GSL's gradient test holds at the start.
  r.converged = status == GSL_SUCCESS || gradientTestHolds(w.get(), n, np);
  r.iterations = static_cast<int>(gsl_multifit_nlinear_niter(w.get()));
  r.dof = static_cast<int>(n - np);
  r.errorsScaled = sigma.empty();
  storeSolution(w.get(), np, ctx, r);
  return r;
}

}  // namespace granlc::stats
