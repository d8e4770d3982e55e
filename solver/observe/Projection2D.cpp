#include "solver/observe/Projection2D.hpp"

#include <cmath>
#include <exception>
#include <memory>
#include <numbers>

#include <fmt/format.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include "core/Error.hpp"
#include "solver/basis/GaussLegendreRule.hpp"

namespace granlc::solver {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr std::size_t kLimit = 1000;

struct WorkspaceDeleter {
  void operator()(gsl_integration_workspace* w) const { gsl_integration_workspace_free(w); }
};

// Carries a std::function through GSL's C callback; exceptions are stored, not thrown
// through C frames.
struct Trampoline {
  const std::function<double(double)>* f;
  std::exception_ptr error;
  static double call(double x, void* p) {
    auto* t = static_cast<Trampoline*>(p);
    if (t->error) return 0.0;
    try {
      return (*t->f)(x);
    } catch (...) {
      t->error = std::current_exception();
      return 0.0;
    }
  }
};

// Wrap into [−π/2, π/2).
double wrapHalfTurn(double x) {
  double y = std::fmod(x + 0.5 * kPi, kPi);
  if (y < 0.0) y += kPi;
  return y - 0.5 * kPi;
}

}  // namespace

Projection2D::Projection2D(std::function<double(double)> fbar, double relTol)
    : fbar_(std::move(fbar)), relTol_(relTol) {
  if (!fbar_) throw InputError("2D projection: no distribution given");
  if (!(relTol_ > 0.0) || relTol_ >= 1.0) {
    throw InputError(fmt::format("2D projection: tolerance must be in (0, 1), got {}", relTol_));
  }
  gsl_set_error_handler_off();
  h_ = integrate([this](double t) { return fbar_(t) * std::sin(t); }, 0.0, 0.5 * kPi);
  if (!(h_ > 0.0) || !std::isfinite(h_)) {
    throw NumericalError(fmt::format("2D projection: distribution has no positive mass "
                                     "(integral of fbar sin(theta) = {})", h_));
  }
}

double Projection2D::integrate(const std::function<double(double)>& f, double a, double b) const {
  std::unique_ptr<gsl_integration_workspace, WorkspaceDeleter> ws(
      gsl_integration_workspace_alloc(kLimit));
  if (!ws) throw NumericalError("2D projection: cannot allocate GSL integration workspace");
  Trampoline tr{&f, nullptr};
  gsl_function fn;
  fn.function = &Trampoline::call;
  fn.params = &tr;
  double result = 0.0;
  double abserr = 0.0;
  // Absolute tolerance relative to the distribution's mass H (zero while H is computed):
  // near-zero projected integrals of an under-resolved f̄ must not demand relative accuracy.
  const double absTol = relTol_ * std::abs(h_);
  const int status = gsl_integration_qag(&fn, a, b, absTol, relTol_, kLimit, GSL_INTEG_GAUSS31,
                                         ws.get(), &result, &abserr);
  if (tr.error) std::rethrow_exception(tr.error);
  const bool acceptableRoundoff =
      status == GSL_EROUND && abserr <= 10.0 * std::max(absTol, relTol_ * std::abs(result));
  if (status != GSL_SUCCESS && !acceptableRoundoff) {
    throw NumericalError(fmt::format("2D projection: integral on [{}, {}] failed: {}", a, b,
                                     gsl_strerror(status)));
  }
  if (!std::isfinite(result)) throw NumericalError("2D projection: fbar is not finite");
  return result;
}

double Projection2D::projectedIntegral(double theta2d) const {
  const double c = std::abs(std::cos(theta2d));
  return integrate(
      [this, c](double s) {
        const double t = std::min(1.0, c * std::sin(s));
        return std::sin(s) * fbar_(std::acos(t));
      },
      0.0, 0.5 * kPi);
}

double Projection2D::density(double theta2d) const {
  if (!std::isfinite(theta2d)) throw InputError("2D projection: angle is not finite");
  return projectedIntegral(theta2d) / (kPi * h_);
}

double Projection2D::densityShifted(double theta2d, double mean) const {
  return density(wrapHalfTurn(theta2d - mean));
}

std::vector<double> Projection2D::densityPerDegree(const std::vector<double>& theta2dDeg,
                                                   double meanDeg) const {
  constexpr double deg = kPi / 180.0;
  std::vector<double> out;
  out.reserve(theta2dDeg.size());
  for (const double t : theta2dDeg) out.push_back(densityShifted(t * deg, meanDeg * deg) * deg);
  return out;
}

std::vector<double> Projection2D::binAverages(const std::vector<double>& edges, double mean,
                                              int nodesPerBin) const {
  if (edges.size() < 2) throw InputError("2D projection: need at least one bin");
  if (nodesPerBin < 1) throw InputError("2D projection: nodesPerBin must be >= 1");
  for (std::size_t i = 1; i < edges.size(); ++i) {
    if (!(edges[i] > edges[i - 1])) throw InputError("2D projection: edges not strictly increasing");
  }
  if (edges.back() - edges.front() > kPi + 1e-9) {
    throw InputError("2D projection: bins span more than 180 degrees");
  }
  const GaussLegendreRule gl = GaussLegendreRule::on(nodesPerBin, 0.0, 1.0);
  std::vector<double> out(edges.size() - 1);
  for (std::size_t i = 0; i + 1 < edges.size(); ++i) {
    const double a = edges[i];
    const double w = edges[i + 1] - a;
    double s = 0.0;
    for (std::size_t k = 0; k < gl.x.size(); ++k) s += gl.w[k] * densityShifted(a + w * gl.x[k], mean);
    out[i] = s;
  }
  return out;
}

}  // namespace granlc::solver
