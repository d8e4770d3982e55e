#include "solver/model/DrivingFlux.hpp"

#include <cmath>
#include <numbers>

#include "solver/model/ExcludedVolumeKernel.hpp"

namespace granlc::solver {

DrivingFlux DrivingFlux::none() { return DrivingFlux(Eigen::Matrix3d::Zero()); }

DrivingFlux DrivingFlux::empirical(const DriveCoefficients& c) {
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  M(0, 0) = -c.s2;
  M(1, 1) = c.s2;
  M(0, 1) = c.c2 - c.c0;
  M(1, 0) = c.c0 + c.c2;
  return DrivingFlux(M);
}

DrivingFlux DrivingFlux::jeffery(double alpha) {
  return empirical({-0.5, 0.5 * brethertonBeta(alpha), 0.0});
}

DrivingFlux DrivingFlux::screenedJeffery(double alpha, double eta0_deg) {
  const double beta = brethertonBeta(alpha);
  const double eta0 = eta0_deg * std::numbers::pi / 180.0;
  return empirical({-0.5 * beta * std::cos(2.0 * eta0), 0.5 * beta, 0.0});
}

DrivingFlux DrivingFlux::general(const Eigen::Matrix3d& M) { return DrivingFlux(M); }

DriveCoefficients DrivingFlux::coefficients() const {
  return {0.5 * (M_(1, 0) - M_(0, 1)), 0.5 * (M_(1, 0) + M_(0, 1)), -M_(0, 0)};
}

bool DrivingFlux::preservesReflection() const {
  return M_(0, 2) == 0.0 && M_(1, 2) == 0.0 && M_(2, 0) == 0.0 && M_(2, 1) == 0.0;
}

Eigen::Vector3d DrivingFlux::velocity(const Eigen::Vector3d& u) const {
  const Eigen::Vector3d Mu = M_ * u;
  return Mu - u.dot(Mu) * u;
}

}  // namespace granlc::solver
