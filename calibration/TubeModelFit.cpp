#include "calibration/TubeModelFit.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "stats/NonlinearLeastSquares.hpp"
#include "core/Error.hpp"

namespace granlc::calibration {
using stats::NonlinearLeastSquares;
namespace {

const char* kContext = "tube-model fit";

void check(bool ok, std::size_t i, const std::string& what, double v) {
  if (!ok)
    throw InputError(std::string(kContext) + ": point " + std::to_string(i) + ": " + what + ", got " +
                     std::to_string(v));
}

}  // namespace

double TubeModelFit::crowding(double alpha, double phi, double S2) {
  const double pi = std::numbers::pi;
  const double g = (1.0 + pi / alpha) + (2.0 * pi / alpha - 1.0) * S2 * S2;
  return 6.0 * phi * alpha * alpha / pi * g;
}

double TubeModelFit::model(double alpha, double phi, double S2, double cD, double nu) {
  return cD * std::pow(crowding(alpha, phi, S2), -nu);
}

FitResult TubeModelFit::fit(const std::vector<Point>& points) {
  const std::size_t n = points.size();
  if (n < 3)
    throw InputError(std::string(kContext) + ": too few points (" + std::to_string(n) +
                     ") for the two parameters (C_D, nu); need at least 3");
  const bool withSigma = points.front().sigma.has_value();
  std::vector<double> logX(n), logD(n), sigmaLog;
  for (std::size_t i = 0; i < n; ++i) {
    const Point& p = points[i];
    check(std::isfinite(p.alpha) && p.alpha > 0.0, i, "alpha must be finite and > 0", p.alpha);
    check(std::isfinite(p.phi) && p.phi > 0.0 && p.phi < 1.0, i, "phi must be in (0, 1)", p.phi);
    check(std::isfinite(p.S2) && p.S2 >= -0.5 && p.S2 <= 1.0, i, "S2 must be in [-0.5, 1]", p.S2);
    check(std::isfinite(p.dr) && p.dr > 0.0, i, "D_r must be finite and > 0", p.dr);
    if (p.sigma.has_value() != withSigma)
      throw InputError(std::string(kContext) + ": point " + std::to_string(i) +
                       ": sigma must be given for all points or for none");
    if (withSigma) {
      check(std::isfinite(*p.sigma) && *p.sigma > 0.0, i, "sigma of D_r must be finite and > 0", *p.sigma);
      sigmaLog.push_back(*p.sigma / p.dr);
    }
    logX[i] = std::log(crowding(p.alpha, p.phi, p.S2));
    logD[i] = std::log(p.dr);
  }
  const auto [lo, hi] = std::minmax_element(logX.begin(), logX.end());
  if (!(*hi - *lo > 1e-12 * std::max(1.0, std::abs(*hi))))
    throw InputError(std::string(kContext) +
                     ": all points have the same crowding (6 phi alpha^2/pi) g(alpha, S2); nu is undetermined");

  // Initial guess: unweighted straight line through the data (the fit is linear, so LM
  // converges from anywhere; this only saves iterations).
  double mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < n; ++i) mx += logX[i], my += logD[i];
  mx /= static_cast<double>(n), my /= static_cast<double>(n);
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < n; ++i) sxx += (logX[i] - mx) * (logX[i] - mx), sxy += (logX[i] - mx) * (logD[i] - my);
  const double slope = sxy / sxx;
  Eigen::VectorXd p0(2);
  p0 << my - slope * mx, -slope;

  auto model = [](double x, const Eigen::VectorXd& p) { return p(0) - p(1) * x; };
  auto gradient = [](double x, const Eigen::VectorXd&, Eigen::Ref<Eigen::VectorXd> d) { d << 1.0, -x; };
  const NonlinearLeastSquares::Options opt{.context = kContext, .xName = "log crowding", .yName = "log D_r"};
  const NonlinearLeastSquares nlls({"log_C_D", "nu"}, model, gradient, opt);
  const FitResult raw = nlls.fit(logX, logD, sigmaLog, p0);

  const double cD = std::exp(raw.values(0));
  Eigen::VectorXd values(2);
  values << cD, raw.values(1);
  Eigen::MatrixXd jac = Eigen::MatrixXd::Identity(2, 2);
  jac(0, 0) = cD;
  return raw.transformed({"C_D", "nu"}, values, jac);
}

}  // namespace granlc::calibration
