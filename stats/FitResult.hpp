#pragma once
// Result of a least-squares fit of a continuum closure to DEM output (docs/calibration.md).
//
// Standard errors are the square roots of the diagonal of the covariance matrix
// C = (JᵀWJ)⁻¹ at the optimum (gsl_multifit_nlinear_covar):
//   * measurement errors σ_i given (weights 1/σ_i²): C is used as is (errorsScaled = false);
//   * no measurement errors: C is multiplied by χ²/dof, i.e. σ is estimated from the
//     residuals (errorsScaled = true).
// Confidence intervals are value ± q·error. With errors estimated from the residuals q is the
// Student t quantile with dof degrees of freedom (gsl_cdf_tdist_Pinv); with known σ the
// variance is not estimated and q is the normal quantile (the t quantile with dof → ∞):
// using t with a handful of degrees of freedom there would over-cover (dof = 4 gives
// q = 2.78 instead of 1.96, ≈ 99.4 % coverage for a nominal 95 %).
//
// Parameters derived from the fitted ones (μt = exp(log μt), D̃_r = (1 − A∞)/(4γ_r), ...)
// are propagated with the delta method, C' = J C Jᵀ (transformed()).
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

namespace granlc::stats {

struct FitResult {
  std::vector<std::string> names;  // parameter names, in order
  Eigen::VectorXd values;          // best-fit values
  Eigen::VectorXd errors;          // standard errors (√diag covariance)
  Eigen::MatrixXd covariance;      // parameter covariance (scaled, see above)
  double chi2 = 0.0;               // Σ w_i r_i² (w_i = 1 without measurement errors)
  int dof = 0;                     // number of points − number of fitted parameters
  bool converged = false;          // the GSL driver returned GSL_SUCCESS
  int iterations = 0;              // GSL iterations
  bool errorsScaled = false;       // covariance scaled by χ²/dof (no σ given)

  std::size_t size() const { return names.size(); }
  // Index of a named parameter; granlc::InputError if there is none.
  std::size_t index(const std::string& name) const;
  double value(const std::string& name) const { return values(static_cast<Eigen::Index>(index(name))); }
  double error(const std::string& name) const { return errors(static_cast<Eigen::Index>(index(name))); }
  // χ²/dof (NaN when dof = 0).
  double reducedChi2() const;

  // Two-sided quantile q used for a confidence interval at `level` (e.g. 0.95).
  double intervalQuantile(double level = 0.95) const;
  // [value − q·error, value + q·error].
  std::pair<double, double> confidenceInterval(std::size_t i, double level = 0.95) const;
  std::pair<double, double> confidenceInterval(const std::string& name, double level = 0.95) const {
    return confidenceInterval(index(name), level);
  }

  // Delta method: a result for parameters q = h(p) with the given values h(p̂) and
  // Jacobian ∂q/∂p (rows: new parameters, columns: current ones). χ², dof, converged,
  // iterations and errorsScaled are kept.
  FitResult transformed(std::vector<std::string> newNames, const Eigen::VectorXd& newValues,
                        const Eigen::MatrixXd& jacobian) const;
};

}  // namespace granlc::stats
