#pragma once
// Weighted nonlinear least squares for a scalar model y = g(x; p), a thin RAII wrapper over
// GSL's gsl_multifit_nlinear (trust region, Levenberg–Marquardt). Minimises
//   χ²(p) = Σ_i w_i [g(x_i; p) − y_i]²,  w_i = 1/σ_i² (σ given) or 1 (no σ),
// and reports a FitResult (see FitResult.hpp for the error convention).
//
// The Jacobian ∂g/∂p is analytic when a gradient is supplied, GSL's finite differences
// otherwise (forward by default, central on request). The GSL error handler is switched
// off; every GSL status is checked.
//
// Errors: granlc::InputError for unusable data (sizes differ, fewer points than
// parameters + 1, non-finite x, y, σ or initial guess, σ ≤ 0); the message names the
// quantity (Options::context, xName, yName). granlc::NumericalError when GSL fails
// (model non-finite at the initial guess, singular covariance, ...). Not converging within
// maxIterations is not an error: FitResult::converged is false. A fit stopped by GSL without
// success (no acceptable step, iteration limit) still counts as converged when GSL's
// gradient test holds at the final point with tolerance √ε (start at the minimum).
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "stats/FitResult.hpp"

namespace granlc::stats {

class NonlinearLeastSquares {
 public:
  // g(x; p)
  using Model = std::function<double(double x, const Eigen::VectorXd& p)>;
  // ∂g/∂p at (x; p), written into grad (size = number of parameters).
  using Gradient = std::function<void(double x, const Eigen::VectorXd& p, Eigen::Ref<Eigen::VectorXd> grad)>;

  struct Options {
    std::string context = "fit";  // prefix of error messages, e.g. "two-state fit"
    std::string xName = "x";      // names of the data columns in error messages
    std::string yName = "y";
    int maxIterations = 500;
    double xtol = 1e-10;  // GSL step tolerance
    double gtol = 1e-12;  // GSL gradient tolerance
    double ftol = 0.0;    // GSL residual-change tolerance
    bool centralDifferences = false;  // finite-difference Jacobian type
  };

  NonlinearLeastSquares(std::vector<std::string> parameterNames, Model model, Gradient gradient = {});
  NonlinearLeastSquares(std::vector<std::string> parameterNames, Model model, Gradient gradient,
                        Options options);

  // Fit to the points (x_i, y_i) with optional standard errors σ_i (empty: none) from the
  // initial guess p0.
  FitResult fit(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& sigma,
                const Eigen::VectorXd& p0) const;

  std::size_t parameterCount() const { return names_.size(); }
  const Options& options() const { return options_; }

  // Validation shared with the model-specific fits (throw InputError naming the quantity).
  static void requireFinite(const std::vector<double>& v, const std::string& context, const std::string& name);
  static void requirePositive(const std::vector<double>& v, const std::string& context, const std::string& name);

 private:
  std::vector<std::string> names_;
  Model model_;
  Gradient gradient_;
  Options options_;
};

}  // namespace granlc::stats
