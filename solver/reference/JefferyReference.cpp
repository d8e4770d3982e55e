#include "solver/reference/JefferyReference.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>

#include <fmt/format.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_sf_ellint.h>

#include "core/Error.hpp"
#include "solver/basis/GaussLegendreRule.hpp"

namespace granlc::solver {
namespace {

constexpr double kPi = std::numbers::pi;

struct WorkspaceDeleter {
  void operator()(gsl_integration_workspace* w) const { gsl_integration_workspace_free(w); }
};

double p4FromMoments(double m4, double m2) { return (35.0 * m4 - 30.0 * m2 + 3.0) / 8.0; }

int argMax(const Eigen::Vector3d& v) {
  int k = 0;
  for (int i = 1; i < 3; ++i) {
    if (v(i) > v(k)) k = i;
  }
  return k;
}

// ⟨w_k⁴⟩ of the angular central Gaussian w = Σv/|Σv|, λ = σ²:
// (3/4) λ_k² ∫₀^∞ x (1 + x λ_k)^{−5/2} Π_{j≠k} (1 + x λ_j)^{−1/2} dx.
double acgFourthMoment(const Eigen::Vector3d& lambda, int k) {
  struct Params {
    Eigen::Vector3d lambda;
    int k;
  } params{lambda, k};
  gsl_function fn;
  fn.function = [](double x, void* p) -> double {
    const auto& prm = *static_cast<const Params*>(p);
    double v = x * std::pow(1.0 + x * prm.lambda(prm.k), -2.5);
    for (int j = 0; j < 3; ++j) {
      if (j != prm.k) v /= std::sqrt(1.0 + x * prm.lambda(j));
    }
    return v;
  };
  fn.params = &params;
  constexpr std::size_t limit = 500;
  std::unique_ptr<gsl_integration_workspace, WorkspaceDeleter> ws(
      gsl_integration_workspace_alloc(limit));
  if (!ws) throw NumericalError("jeffery: cannot allocate GSL integration workspace");
  double result = 0.0;
  double abserr = 0.0;
  const int status = gsl_integration_qagiu(&fn, 0.0, 0.0, 1e-11, limit, ws.get(), &result, &abserr);
  if (status != GSL_SUCCESS) {
    throw NumericalError(fmt::format("jeffery: fourth-moment integral failed: {}",
                                     gsl_strerror(status)));
  }
  return 0.75 * lambda(k) * lambda(k) * result;
}

double carlsonRD(double x, double y, double z) {
  gsl_sf_result r;
  const int status = gsl_sf_ellint_RD_e(x, y, z, GSL_PREC_DOUBLE, &r);
  if (status != GSL_SUCCESS) {
    throw NumericalError(fmt::format("jeffery: Carlson R_D({}, {}, {}) failed: {}", x, y, z,
                                     gsl_strerror(status)));
  }
  return r.val;
}

}  // namespace

JefferyReference::JefferyReference(double alpha, int quadNodes) : alpha_(alpha) {
  JefferyConfig cfg;
  cfg.alpha = alpha;
  cfg.quad_nodes = quadNodes;
  cfg.validate();
  gsl_set_error_handler_off();
  beta_ = (alpha * alpha - 1.0) / (alpha * alpha + 1.0);
  nodes_ = cfg.resolvedQuadNodes();
}

JefferyReference::JefferyReference(const JefferyConfig& config)
    : JefferyReference(config.alpha, config.quad_nodes) {}

double JefferyReference::period() const { return 2.0 * kPi * (alpha_ + 1.0 / alpha_); }

double JefferyReference::orbitFrequency() const { return alpha_ / (alpha_ * alpha_ + 1.0); }

Eigen::Matrix3d JefferyReference::velocityGradient() const {
  Eigen::Matrix3d omega = Eigen::Matrix3d::Zero();
  omega(0, 1) = 0.5;
  omega(1, 0) = -0.5;
  Eigen::Matrix3d strain = Eigen::Matrix3d::Zero();
  strain(0, 1) = 0.5;
  strain(1, 0) = 0.5;
  return omega + beta_ * strain;
}

Eigen::Vector3d JefferyReference::velocity(const Eigen::Vector3d& u) const {
  const Eigen::Vector3d mu = velocityGradient() * u;
  return mu - u.dot(mu) * u;
}

Eigen::Vector3d JefferyReference::evolve(const Eigen::Vector3d& u0, double strain) const {
  const double w = orbitFrequency() * strain;
  const double c = std::cos(w);
  const double s = std::sin(w);
  const Eigen::Vector3d p(c * u0.x() + alpha_ * s * u0.y(), -s * u0.x() / alpha_ + c * u0.y(),
                          u0.z());
  const double norm = p.norm();
  if (!(norm > 0.0) || !std::isfinite(norm)) {
    throw InputError("jeffery: initial orientation is zero or not finite");
  }
  return p / norm;
}

double JefferyReference::inPlaneRate(double alpha, double vartheta) {
  const double beta = (alpha * alpha - 1.0) / (alpha * alpha + 1.0);
  return -0.5 * (1.0 - beta * std::cos(2.0 * vartheta));
}

double JefferyReference::orbitConstant(const Eigen::Vector3d& u0) const {
  const Eigen::Vector3d u = u0.normalized();
  const double r = std::sqrt(u.x() * u.x() / (alpha_ * alpha_) + u.y() * u.y());
  if (u.z() == 0.0) return std::numeric_limits<double>::infinity();
  return r / std::abs(u.z());
}

double JefferyReference::orbitPhase(const Eigen::Vector3d& u0) const {
  return std::atan2(u0.y(), u0.x() / alpha_);
}

JefferyOrbitMoments JefferyReference::orbitAverage(const Eigen::Vector3d& u0) const {
  const double norm = u0.norm();
  if (!(norm > 0.0) || !std::isfinite(norm)) {
    throw InputError("jeffery: initial orientation is zero or not finite");
  }
  const Eigen::Vector3d u = u0 / norm;
  const double a2 = alpha_ * alpha_;
  const double r2 = u.x() * u.x() / a2 + u.y() * u.y();
  const double z2 = u.z() * u.z();
  const double a = std::sqrt(a2 * r2 + z2);  // √P, P = x² + α²y² + z² ≥ 1
  const double c = std::sqrt(r2 + z2);       // √Q, Q = x²/α² + y² + z² ≥ 1/α²
  const double apc = a + c;
  JefferyOrbitMoments m;
  m.second = Eigen::Vector3d(a2 * r2 / (a * apc), r2 / (c * apc), z2 / (a * c));
  m.fourth = Eigen::Vector3d(a2 * a2 * r2 * r2 * (2.0 * a + c) / (2.0 * a * a * a * apc * apc),
                             r2 * r2 * (2.0 * c + a) / (2.0 * c * c * c * apc * apc),
                             z2 * z2 * (a * a + c * c) / (2.0 * a * a * a * c * c * c));
  // (u × M u)_z = −b u_x² − a_M u_y², a_M = (1 + β)/2, b = (1 − β)/2; spin adds −½ u_z².
  m.omega_z = -0.5 * (1.0 - beta_) * m.second.x() - 0.5 * (1.0 + beta_) * m.second.y();
  m.omega_z_body = m.omega_z - 0.5 * m.second.z();
  return m;
}

double JefferyReference::omegaTildeFromMoments(const Eigen::Matrix3d& uu) const {
  return (1.0 - beta_) * uu(0, 0) + (1.0 + beta_) * uu(1, 1);
}

JefferyStatistics JefferyReference::steady() const {
  const auto n = static_cast<std::size_t>(nodes_);
  const GaussLegendreRule gl = GaussLegendreRule::on(nodes_, 0.0, 1.0);
  Eigen::Vector3d second = Eigen::Vector3d::Zero();
  Eigen::Vector3d fourth = Eigen::Vector3d::Zero();
  double omega_z = 0.0;
  double omega_z_body = 0.0;
  const double dphi = 0.5 * kPi / static_cast<double>(n);
  // Octant x, y, z ≥ 0 with polar axis x: u0 = (t, s cos φ, s sin φ).
  for (std::size_t i = 0; i < n; ++i) {
    const double t = gl.x[i];
    const double wt = gl.w[i];
    const double s = std::sqrt(std::max(0.0, 1.0 - t * t));
    const double w = wt / static_cast<double>(n);
    for (std::size_t j = 0; j < n; ++j) {
      const double phi = (static_cast<double>(j) + 0.5) * dphi;
      const JefferyOrbitMoments m =
          orbitAverage(Eigen::Vector3d(t, s * std::cos(phi), s * std::sin(phi)));
      second += w * m.second;
      fourth += w * m.fourth;
      omega_z += w * m.omega_z;
      omega_z_body += w * m.omega_z_body;
    }
  }
  JefferyStatistics st;
  st.strain = period();
  st.second_moment = second.asDiagonal();
  st.second_moment /= st.second_moment.trace();  // 1 up to quadrature round-off
  st.order = stats::nematicOrder(st.second_moment);
  const int k = argMax(second);
  st.S4 = p4FromMoments(fourth(k), second(k));
  st.omega_tilde = -2.0 * omega_z;
  st.omega_tilde_body = -2.0 * omega_z_body;
  return st;
}

JefferyStatistics JefferyReference::transient(double strain) const {
  if (!std::isfinite(strain) || strain < 0.0) {
    throw ParameterError("strains", "finite and >= 0", fmt::format("{}", strain));
  }
  const double w = orbitFrequency() * strain;
  Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
  A(0, 0) = std::cos(w);
  A(0, 1) = alpha_ * std::sin(w);
  A(1, 0) = -std::sin(w) / alpha_;
  A(1, 1) = std::cos(w);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(A * A.transpose());
  if (es.info() != Eigen::Success) throw NumericalError("jeffery: eigen-decomposition failed");
  Eigen::Vector3d lambda = es.eigenvalues();
  lambda /= std::cbrt(lambda.prod());  // det A = 1 exactly; remove round-off
  Eigen::Vector3d m;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    const int l = (i + 2) % 3;
    m(i) = carlsonRD(1.0 / lambda(j), 1.0 / lambda(l), 1.0 / lambda(i)) / 3.0;
  }
  const Eigen::Matrix3d U = es.eigenvectors();
  JefferyStatistics st;
  st.strain = strain;
  st.second_moment = U * m.asDiagonal() * U.transpose();
  st.second_moment = 0.5 * (st.second_moment + st.second_moment.transpose());
  st.second_moment /= st.second_moment.trace();
  st.order = stats::nematicOrder(st.second_moment);
  const int k = argMax(m);
  st.S4 = p4FromMoments(acgFourthMoment(lambda, k), m(k) / m.sum());
  st.omega_tilde = omegaTildeFromMoments(st.second_moment);
  st.omega_tilde_body = st.omega_tilde + st.second_moment(2, 2);
  return st;
}

std::vector<JefferyStatistics> JefferyReference::transient(const std::vector<double>& strains) const {
  std::vector<JefferyStatistics> out;
  out.reserve(strains.size());
  for (const double g : strains) out.push_back(transient(g));
  return out;
}

JefferyInPlane JefferyReference::inPlane() const {
  const double a = alpha_;
  JefferyInPlane ip;
  ip.period = period();
  ip.omega_tilde = 2.0 * a / (a * a + 1.0);
  ip.order_2d = (a - 1.0) / (a + 1.0);
  ip.second_moment = Eigen::Vector3d(a / (a + 1.0), 1.0 / (a + 1.0), 0.0).asDiagonal();
  ip.order = stats::nematicOrder(ip.second_moment);
  const double m4 = a * (2.0 * a + 1.0) / (2.0 * (a + 1.0) * (a + 1.0));
  ip.S4 = p4FromMoments(m4, a / (a + 1.0));
  return ip;
}

double JefferyReference::timeAveragedDensity(const Eigen::Vector3d& u0) const {
  const double norm = u0.norm();
  if (!(norm > 0.0) || !std::isfinite(norm)) throw InputError("jeffery: orientation is zero");
  const Eigen::Vector3d u = u0 / norm;
  const double a2 = alpha_ * alpha_;
  const double r2 = u.x() * u.x() / a2 + u.y() * u.y();
  const double z2 = u.z() * u.z();
  const double P = a2 * r2 + z2;
  const double Q = r2 + z2;
  // The integrand depends on cos²ψ only: midpoint rule on [0, π/2].
  const int n = std::clamp(nodes_ / 2, 16, 512);
  double s = 0.0;
  for (int k = 0; k < n; ++k) {
    const double psi = 0.5 * kPi * (static_cast<double>(k) + 0.5) / static_cast<double>(n);
    const double c = std::cos(psi);
    const double d = P * c * c + Q * (1.0 - c * c);
    s += 1.0 / (d * std::sqrt(d));
  }
  return s / (static_cast<double>(n) * 4.0 * kPi);
}

double JefferyReference::polarDensity(double theta) const {
  const double ct = std::cos(theta);
  const double st = std::sin(theta);
  // f_avg depends on u_y², u_z² only: midpoint rule over a quarter of the azimuth.
  const int n = std::clamp(nodes_ / 2, 16, 512);
  double s = 0.0;
  for (int k = 0; k < n; ++k) {
    const double phi = 0.5 * kPi * (static_cast<double>(k) + 0.5) / static_cast<double>(n);
    s += timeAveragedDensity(Eigen::Vector3d(ct, st * std::cos(phi), st * std::sin(phi)));
  }
  return s / static_cast<double>(n);
}

PolarDistribution JefferyReference::polarDistribution(int bins) const {
  return polarFromFbar([this](double t) { return polarDensity(t); }, bins, 8);
}

double JefferyReference::inPlaneAnglePdf(double vartheta) const {
  return std::sqrt(1.0 - beta_ * beta_) / (kPi * (1.0 - beta_ * std::cos(2.0 * vartheta)));
}

}  // namespace granlc::solver
