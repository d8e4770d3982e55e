#pragma once
// Nematic order from orientations: Q tensor, eigen-decomposition, S2, η, r (docs/model.md §1).
//
// Shared by the Jeffery reference, the spectral solver and the DEM measurements, so that
// every part of granlc reports the same quantities with the same sign conventions:
//
//   Q = ⟨uu⟩ − I/3                      (traceless, symmetric)
//   eigenvalues λ1 ≥ λ2 ≥ λ3 of Q, eigenvectors e1, e2, e3 (columns of `eigenvectors`)
//   director n = e1, sign chosen with n_x ≥ 0 (ties n_x = 0: n_y ≥ 0, then n_z ≥ 0)
//   S2 = (3/2) λ1
//   η  = atan2(n_y, n_x) in degrees, in [−90°, 90°]; positive = tilted toward the
//        extension axis (+45° in the flow–gradient plane; frame x flow, y gradient, z vorticity)
//   r  = λ2 − λ3 (biaxiality; 0 for a uniaxial distribution)
//
// Sign conventions of the other eigenvectors (they are only defined up to sign):
// e2 follows the same rule as e1 (first non-zero component among x, y, z positive), and
// e3 = e1 × e2, so `eigenvectors` is a proper rotation (det = +1).
//
// Degenerate λ1 = λ2 (e.g. the isotropic state Q = 0, or an oblate distribution): the
// director is then not unique and η is whatever Eigen's decomposition returns, made
// deterministic by the sign rule; S2 and r are still well defined.
//
// Input checks: the second-moment matrix must be finite, symmetric (to 1e-9 absolute)
// and have unit trace (to 1e-6); a vector set must be non-empty, with finite non-zero
// vectors (they are normalised here) and finite non-negative weights of positive sum.
// Violations throw granlc::InputError.
#include <Eigen/Dense>

#include <vector>

namespace granlc::stats {

struct NematicOrder {
  Eigen::Matrix3d Q = Eigen::Matrix3d::Zero();            // ⟨uu⟩ − I/3
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();  // λ1 ≥ λ2 ≥ λ3
  Eigen::Matrix3d eigenvectors = Eigen::Matrix3d::Identity();  // columns e1, e2, e3
  Eigen::Vector3d director = Eigen::Vector3d::UnitX();    // n = e1, n_x ≥ 0
  double S2 = 0.0;       // (3/2) λ1
  double eta_deg = 0.0;  // atan2(n_y, n_x) in degrees
  double r = 0.0;        // λ2 − λ3
};

// From the second-moment matrix ⟨uu⟩ (trace 1).
NematicOrder nematicOrder(const Eigen::Matrix3d& secondMoment);

// From a set of orientations u_k (normalised here) with optional weights w_k
// (empty = equal weights): ⟨uu⟩ = Σ w_k u_k u_kᵀ / Σ w_k.
NematicOrder nematicOrder(const std::vector<Eigen::Vector3d>& u,
                          const std::vector<double>& weights = {});

// ⟨uu⟩ of a weighted vector set (same checks as above).
Eigen::Matrix3d secondMoment(const std::vector<Eigen::Vector3d>& u,
                             const std::vector<double>& weights = {});

// S4 = ⟨P4(u·n)⟩ of a weighted vector set about the unit axis n.
double orderParameterS4(const std::vector<Eigen::Vector3d>& u, const Eigen::Vector3d& n,
                        const std::vector<double>& weights = {});

// Legendre polynomials used for S2, S4.
inline double legendreP2(double x) { return 0.5 * (3.0 * x * x - 1.0); }
inline double legendreP4(double x) {
  const double x2 = x * x;
  return (35.0 * x2 * x2 - 30.0 * x2 + 3.0) / 8.0;
}

}  // namespace granlc::stats
