#include "stats/AutocorrelationFit.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <string>

#include "stats/NonlinearLeastSquares.hpp"
#include "core/Error.hpp"

namespace granlc::stats {
namespace {

const char* kContext = "autocorrelation fit";

}  // namespace

double AutocorrelationFit::model(double dgamma, double aInf, double gammaR) {
  return aInf + (1.0 - aInf) * std::exp(-dgamma / gammaR);
}

AutocorrelationFit::Guess AutocorrelationFit::initialGuess(const std::vector<double>& dgamma,
                                                           const std::vector<double>& c) {
  std::vector<std::size_t> order(dgamma.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return dgamma[a] < dgamma[b]; });
  const std::size_t n = order.size();
  const std::size_t tail = std::max<std::size_t>(1, n / 4);
  double a = 0.0;
  for (std::size_t j = n - tail; j < n; ++j) a += c[order[j]];
  a /= static_cast<double>(tail);
  a = std::min(a, 0.99);  // keep 1 − A∞ > 0 for the γ_r estimate
  const double range = dgamma[order.back()] - dgamma[order.front()];
  Guess g{a, range > 0.0 ? range / 3.0 : 1.0};
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t i = order[j];
    if (dgamma[i] > 0.0 && (c[i] - a) / (1.0 - a) < std::exp(-1.0)) {
      g.gammaR = dgamma[i];
      break;
    }
  }
  return g;
}

FitResult AutocorrelationFit::fit(const std::vector<double>& dgamma, const std::vector<double>& c,
                                  const std::vector<double>& sigma, std::optional<Guess> guess) {
  if (dgamma.size() != c.size())
    throw InputError(std::string(kContext) + ": lag and C have different lengths (" +
                     std::to_string(dgamma.size()) + " and " + std::to_string(c.size()) + ")");
  NonlinearLeastSquares::requireFinite(dgamma, kContext, "lag");
  NonlinearLeastSquares::requireFinite(c, kContext, "C");
  for (std::size_t i = 0; i < dgamma.size(); ++i)
    if (dgamma[i] < 0.0)
      throw InputError(std::string(kContext) + ": lag[" + std::to_string(i) + "] must be >= 0, got " +
                       std::to_string(dgamma[i]));
  const std::set<double> distinct(dgamma.begin(), dgamma.end());
  if (dgamma.size() < 4 || distinct.size() < 3)
    throw InputError(std::string(kContext) + ": too few points (" + std::to_string(dgamma.size()) + ", " +
                     std::to_string(distinct.size()) +
                     " distinct lags) for (A_inf, gamma_r); need at least 4 points at 3 distinct lags");
  if (!sigma.empty()) {
    if (sigma.size() != c.size())
      throw InputError(std::string(kContext) + ": sigma has " + std::to_string(sigma.size()) + " entries for " +
                       std::to_string(c.size()) + " points");
    NonlinearLeastSquares::requirePositive(sigma, kContext, "sigma");
  }
  const Guess g = guess ? *guess : initialGuess(dgamma, c);
  if (!(g.gammaR > 0.0) || !std::isfinite(g.gammaR) || !std::isfinite(g.aInf))
    throw ParameterError("autocorrelation fit initial gamma_r", "finite and > 0", std::to_string(g.gammaR));

  // p = (A∞, log γ_r)
  auto model = [](double x, const Eigen::VectorXd& p) { return AutocorrelationFit::model(x, p(0), std::exp(p(1))); };
  auto gradient = [](double x, const Eigen::VectorXd& p, Eigen::Ref<Eigen::VectorXd> d) {
    const double gr = std::exp(p(1));
    const double e = std::exp(-x / gr);
    d << 1.0 - e, (1.0 - p(0)) * e * x / gr;  // ∂/∂log γ_r = γ_r ∂/∂γ_r
  };
  const NonlinearLeastSquares::Options opt{.context = kContext, .xName = "lag", .yName = "C"};
  const NonlinearLeastSquares nlls({"A_inf", "log_gamma_r"}, model, gradient, opt);
  Eigen::VectorXd p0(2);
  p0 << g.aInf, std::log(g.gammaR);
  const FitResult raw = nlls.fit(dgamma, c, sigma, p0);

  const double a = raw.values(0), gr = std::exp(raw.values(1));
  const double dr = diffusivity(a, gr);
  Eigen::VectorXd values(3);
  values << a, gr, dr;
  // Rows: ∂(A∞, γ_r, D̃_r)/∂(A∞, log γ_r).
  Eigen::MatrixXd jac(3, 2);
  jac << 1.0, 0.0,                //
      0.0, gr,                    //
      -1.0 / (4.0 * gr), -dr;     // ∂D/∂log γ_r = −(1 − A)/(4γ_r)
  return raw.transformed({"A_inf", "gamma_r", "D_r"}, values, jac);
}

}  // namespace granlc::stats
