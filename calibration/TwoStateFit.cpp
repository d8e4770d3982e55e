#include "calibration/TwoStateFit.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <string>

#include "stats/NonlinearLeastSquares.hpp"
#include "core/Error.hpp"

namespace granlc::calibration {
using stats::NonlinearLeastSquares;
namespace {

const char* kContext = "two-state fit";

// Logistic σ(z) = 1/(1 + e^(−z)) without overflow.
double logistic(double z) {
  if (z >= 0.0) return 1.0 / (1.0 + std::exp(-z));
  const double e = std::exp(z);
  return e / (1.0 + e);
}

}  // namespace

double TwoStateFit::weight(double mu, double muT, double k) {
  if (mu <= 0.0) return 0.0;
  // (μ/μt)^k / (1 + (μ/μt)^k) = logistic(k log(μ/μt)).
  return logistic(k * (std::log(mu) - std::log(muT)));
}

double TwoStateFit::model(double mu, double omega0, double omegaInf, double muT, double k) {
  const double s = weight(mu, muT, k);
  return (1.0 - s) * omega0 + s * omegaInf;
}

TwoStateFit::Guess TwoStateFit::initialGuess(const std::vector<double>& mu, const std::vector<double>& omega) {
  std::vector<std::size_t> order(mu.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return mu[a] < mu[b]; });
  Guess g{omega[order.front()], omega[order.back()], 0.0, 1.75};
  // μt: where the data, normalised between the two ends, first cross ½ (log-linear
  // interpolation between positive μ); otherwise the geometric mean of the positive μ.
  std::vector<std::size_t> pos;
  for (std::size_t i : order)
    if (mu[i] > 0.0) pos.push_back(i);
  const double span = g.omegaInf - g.omega0;
  g.muT = std::sqrt(mu[pos.front()] * mu[pos.back()]);
  if (span != 0.0) {
    for (std::size_t j = 0; j + 1 < pos.size(); ++j) {
      const double s0 = (omega[pos[j]] - g.omega0) / span, s1 = (omega[pos[j + 1]] - g.omega0) / span;
      if (s0 < 0.5 && s1 >= 0.5) {
        const double t = (0.5 - s0) / (s1 - s0);
        g.muT = std::exp((1.0 - t) * std::log(mu[pos[j]]) + t * std::log(mu[pos[j + 1]]));
        break;
      }
    }
  }
  return g;
}

FitResult TwoStateFit::fit(const std::vector<double>& mu, const std::vector<double>& omega,
                           const std::vector<double>& sigma, std::optional<Guess> guess) {
  if (mu.size() != omega.size())
    throw InputError(std::string(kContext) + ": mu_p and omega have different lengths (" +
                     std::to_string(mu.size()) + " and " + std::to_string(omega.size()) + ")");
  NonlinearLeastSquares::requireFinite(mu, kContext, "mu_p");
  NonlinearLeastSquares::requireFinite(omega, kContext, "omega");
  for (std::size_t i = 0; i < mu.size(); ++i)
    if (mu[i] < 0.0)
      throw InputError(std::string(kContext) + ": mu_p[" + std::to_string(i) + "] must be >= 0, got " +
                       std::to_string(mu[i]));
  const std::set<double> distinct(mu.begin(), mu.end());
  if (distinct.size() < static_cast<std::size_t>(kMinimumFrictionValues))
    throw InputError(std::string(kContext) + ": too few friction values: " + std::to_string(distinct.size()) +
                     " distinct mu_p, need at least " + std::to_string(kMinimumFrictionValues) +
                     " for the four parameters (omega_0, omega_inf, mu_t, k)");
  if (std::count_if(distinct.begin(), distinct.end(), [](double m) { return m > 0.0; }) < 2)
    throw InputError(std::string(kContext) + ": need at least two positive mu_p values");
  if (!sigma.empty()) {
    if (sigma.size() != mu.size())
      throw InputError(std::string(kContext) + ": sigma has " + std::to_string(sigma.size()) + " entries for " +
                       std::to_string(mu.size()) + " points");
    NonlinearLeastSquares::requirePositive(sigma, kContext, "sigma");
  }
  const Guess g = guess ? *guess : initialGuess(mu, omega);
  if (!(g.muT > 0.0) || !std::isfinite(g.muT))
    throw ParameterError("two-state fit initial mu_t", "finite and > 0", std::to_string(g.muT));
  if (!(g.k > 0.0) || !std::isfinite(g.k))
    throw ParameterError("two-state fit initial k", "finite and > 0", std::to_string(g.k));

  // p = (ω̃0, ω̃∞, log μt, log k)
  auto model = [](double m, const Eigen::VectorXd& p) {
    return TwoStateFit::model(m, p(0), p(1), std::exp(p(2)), std::exp(p(3)));
  };
  auto gradient = [](double m, const Eigen::VectorXd& p, Eigen::Ref<Eigen::VectorXd> d) {
    if (m <= 0.0) {
      d << 1.0, 0.0, 0.0, 0.0;
      return;
    }
    const double k = std::exp(p(3));
    const double z = k * (std::log(m) - p(2));
    const double s = logistic(z);
    const double ds = s * (1.0 - s) * (p(1) - p(0));  // ∂ω̃/∂z
    d << 1.0 - s, s, -k * ds, z * ds;
  };
  const NonlinearLeastSquares::Options opt{.context = kContext, .xName = "mu_p", .yName = "omega"};
  const NonlinearLeastSquares nlls({"omega_0", "omega_inf", "log_mu_t", "log_k"}, model, gradient, opt);
  Eigen::VectorXd p0(4);
  p0 << g.omega0, g.omegaInf, std::log(g.muT), std::log(g.k);
  const FitResult raw = nlls.fit(mu, omega, sigma, p0);

  const double muT = std::exp(raw.values(2)), k = std::exp(raw.values(3));
  Eigen::VectorXd values(4);
  values << raw.values(0), raw.values(1), muT, k;
  Eigen::MatrixXd jac = Eigen::MatrixXd::Identity(4, 4);
  jac(2, 2) = muT;
  jac(3, 3) = k;
  return raw.transformed({"omega_0", "omega_inf", "mu_t", "k"}, values, jac);
}

}  // namespace granlc::calibration
