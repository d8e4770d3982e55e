#pragma once
// Driving flux J̃(u) = M u − (u·M u) u (docs/model.md §2.3): an effective velocity gradient M,
// divided by γ̇, projected on the tangent plane. Frame of docs/model.md §1.
//
// The in-plane rotation rate of the axis of an in-plane grain at angle ϑ is
//   ω_z/γ̇ = (u × M u)_z = c0 + c2 cos 2ϑ + s2 sin 2ϑ,
// with M = [[−s2, c2 − c0, 0], [c0 + c2, s2, 0], [0, 0, 0]]  (m_yx = c0 + c2, m_xy = c2 − c0,
// m_xx = −s2). Jeffery: c0 = −1/2, c2 = β/2, s2 = 0, i.e. M = Ω̃ + β Ẽ.
#include <array>

#include <Eigen/Dense>

namespace granlc::solver {

struct DriveCoefficients {
  double c0 = 0.0, c2 = 0.0, s2 = 0.0;
};

class DrivingFlux {
 public:
  static DrivingFlux none();
  static DrivingFlux jeffery(double alpha);
  static DrivingFlux empirical(const DriveCoefficients& c);
  // Pre-calibration "screened Jeffery": c0 = −β cos(2η0)/2, c2 = β/2, s2 = 0, so an in-plane
  // grain at ϑ = η0 does not rotate (docs/model.md §2.3).
  static DrivingFlux screenedJeffery(double alpha, double eta0_deg);
  // An arbitrary effective velocity gradient (need not be in the flow–gradient block).
  static DrivingFlux general(const Eigen::Matrix3d& M);

  const Eigen::Matrix3d& M() const { return M_; }
  DriveCoefficients coefficients() const;  // of the flow–gradient block
  bool isZero() const { return M_.isZero(0.0); }
  // True when M leaves the reflection z → −z invariant (m_xz = m_yz = m_zx = m_zy = 0).
  bool preservesReflection() const;
  Eigen::Vector3d velocity(const Eigen::Vector3d& u) const;

 private:
  explicit DrivingFlux(const Eigen::Matrix3d& M) : M_(M) {}
  Eigen::Matrix3d M_;
};

}  // namespace granlc::solver
