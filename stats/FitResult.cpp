#include "stats/FitResult.hpp"

#include <cmath>
#include <limits>

#include <gsl/gsl_cdf.h>

#include "core/Error.hpp"

namespace granlc::stats {

std::size_t FitResult::index(const std::string& name) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return i;
  throw InputError("fit result: no parameter named '" + name + "'");
}

double FitResult::reducedChi2() const {
  return dof > 0 ? chi2 / dof : std::numeric_limits<double>::quiet_NaN();
}

double FitResult::intervalQuantile(double level) const {
  if (!(level > 0.0 && level < 1.0))
    throw ParameterError("confidence level", "in (0, 1)", std::to_string(level));
  const double p = 0.5 * (1.0 + level);
  if (errorsScaled) {
    if (dof <= 0) return std::numeric_limits<double>::infinity();
    return gsl_cdf_tdist_Pinv(p, static_cast<double>(dof));
  }
  return gsl_cdf_ugaussian_Pinv(p);
}

std::pair<double, double> FitResult::confidenceInterval(std::size_t i, double level) const {
  if (i >= names.size())
    throw InputError("fit result: parameter index " + std::to_string(i) + " out of range");
  const double q = intervalQuantile(level);
  const auto k = static_cast<Eigen::Index>(i);
  return {values(k) - q * errors(k), values(k) + q * errors(k)};
}

FitResult FitResult::transformed(std::vector<std::string> newNames, const Eigen::VectorXd& newValues,
                                 const Eigen::MatrixXd& jacobian) const {
  const auto m = static_cast<Eigen::Index>(newNames.size());
  if (newValues.size() != m || jacobian.rows() != m || jacobian.cols() != values.size())
    throw InputError("fit result: inconsistent sizes in a parameter transformation");
  FitResult r = *this;
  r.names = std::move(newNames);
  r.values = newValues;
  r.covariance = jacobian * covariance * jacobian.transpose();
  r.errors = r.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
  return r;
}

}  // namespace granlc::stats
