#include "stats/NematicTensor.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include <fmt/format.h>

#include "core/Error.hpp"

namespace granlc::stats {
namespace {

// First non-zero component (x, then y, then z) made positive.
Eigen::Vector3d canonicalSign(const Eigen::Vector3d& v) {
  constexpr double tiny = 1e-14;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(v(i)) > tiny) return v(i) < 0.0 ? Eigen::Vector3d(-v) : v;
  }
  return v;
}

void checkWeights(std::size_t n, const std::vector<double>& w) {
  if (n == 0) throw InputError("nematic order: empty set of orientations");
  if (!w.empty() && w.size() != n) {
    throw InputError(fmt::format("nematic order: {} weights given for {} orientations",
                                 w.size(), n));
  }
}

double weightAt(const std::vector<double>& w, std::size_t k) {
  if (w.empty()) return 1.0;
  const double wk = w[k];
  if (!std::isfinite(wk) || wk < 0.0) {
    throw InputError(fmt::format("nematic order: weight {} is {}, must be finite and >= 0", k, wk));
  }
  return wk;
}

Eigen::Vector3d unitAt(const std::vector<Eigen::Vector3d>& u, std::size_t k) {
  const double norm = u[k].norm();
  if (!std::isfinite(norm) || norm == 0.0) {
    throw InputError(fmt::format("nematic order: orientation {} is zero or not finite", k));
  }
  return u[k] / norm;
}

}  // namespace

NematicOrder nematicOrder(const Eigen::Matrix3d& m) {
  if (!m.allFinite()) throw InputError("nematic order: second-moment matrix is not finite");
  const double asym = (m - m.transpose()).cwiseAbs().maxCoeff();
  if (asym > 1e-9) {
    throw InputError(fmt::format("nematic order: second-moment matrix is not symmetric "
                                 "(max |M - Mᵀ| = {:.3g})", asym));
  }
  if (std::abs(m.trace() - 1.0) > 1e-6) {
    throw InputError(fmt::format("nematic order: second-moment matrix must have trace 1, "
                                 "got {:.12g}", m.trace()));
  }
  NematicOrder o;
  const Eigen::Matrix3d sym = 0.5 * (m + m.transpose());
  o.Q = sym - Eigen::Matrix3d::Identity() / 3.0;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(o.Q);
  if (es.info() != Eigen::Success) throw NumericalError("nematic order: eigen-decomposition failed");
  // Eigen sorts ascending; we want λ1 ≥ λ2 ≥ λ3.
  for (int i = 0; i < 3; ++i) o.eigenvalues(i) = es.eigenvalues()(2 - i);
  const Eigen::Vector3d e1 = canonicalSign(es.eigenvectors().col(2).normalized());
  const Eigen::Vector3d e2 = canonicalSign(es.eigenvectors().col(1).normalized());
  o.eigenvectors.col(0) = e1;
  o.eigenvectors.col(1) = e2;
  o.eigenvectors.col(2) = e1.cross(e2);
  o.director = e1;
  o.S2 = 1.5 * o.eigenvalues(0);
  o.eta_deg = std::atan2(e1.y(), e1.x()) * 180.0 / std::numbers::pi;
  o.r = o.eigenvalues(1) - o.eigenvalues(2);
  return o;
}

Eigen::Matrix3d secondMoment(const std::vector<Eigen::Vector3d>& u,
                             const std::vector<double>& weights) {
  checkWeights(u.size(), weights);
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  double wsum = 0.0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    const double w = weightAt(weights, k);
    const Eigen::Vector3d v = unitAt(u, k);
    sum += w * v * v.transpose();
    wsum += w;
  }
  if (!(wsum > 0.0)) throw InputError("nematic order: weights sum to zero");
  return sum / wsum;
}

NematicOrder nematicOrder(const std::vector<Eigen::Vector3d>& u,
                          const std::vector<double>& weights) {
  Eigen::Matrix3d m = secondMoment(u, weights);
  m = 0.5 * (m + m.transpose());
  m /= m.trace();  // remove rounding drift; exact 1 up to round-off
  return nematicOrder(m);
}

double orderParameterS4(const std::vector<Eigen::Vector3d>& u, const Eigen::Vector3d& n,
                        const std::vector<double>& weights) {
  checkWeights(u.size(), weights);
  const double nn = n.norm();
  if (!std::isfinite(nn) || nn == 0.0) throw InputError("nematic order: axis n is zero or not finite");
  const Eigen::Vector3d axis = n / nn;
  double sum = 0.0;
  double wsum = 0.0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    const double w = weightAt(weights, k);
    sum += w * legendreP4(unitAt(u, k).dot(axis));
    wsum += w;
  }
  if (!(wsum > 0.0)) throw InputError("nematic order: weights sum to zero");
  return sum / wsum;
}

}  // namespace granlc::stats
