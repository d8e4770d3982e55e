// NematicTensor on constructed tensors and vector sets with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/Geometry>

#include "core/Error.hpp"
#include "stats/NematicTensor.hpp"

namespace {

using granlc::stats::nematicOrder;
using granlc::stats::NematicOrder;
constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Matrix3d rotation(double angleDeg, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(angleDeg * kDeg, axis.normalized()).toRotationMatrix();
}

// ⟨uu⟩ = R diag(λ + 1/3) Rᵀ.
Eigen::Matrix3d fromEigen(const Eigen::Matrix3d& R, const Eigen::Vector3d& lambda) {
  return R * (lambda + Eigen::Vector3d::Constant(1.0 / 3.0)).asDiagonal() * R.transpose();
}

void expectParallel(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol) {
  EXPECT_NEAR(std::abs(a.dot(b)), 1.0, tol) << a.transpose() << " vs " << b.transpose();
}

TEST(Nematic, UniaxialInFlowGradientPlane) {
  for (const double eta : {0.0, 12.0, 45.0, -30.0, 89.0}) {
    const double S = 0.7;
    const Eigen::Vector3d n(std::cos(eta * kDeg), std::sin(eta * kDeg), 0.0);
    const Eigen::Matrix3d uu = (1.0 - S) / 3.0 * Eigen::Matrix3d::Identity() + S * n * n.transpose();
    const granlc::stats::NematicOrder o = granlc::stats::nematicOrder(uu);
    EXPECT_NEAR(o.S2, S, 1e-12);
    EXPECT_NEAR(o.r, 0.0, 1e-12);
    EXPECT_NEAR(o.eta_deg, eta, 1e-9);
    EXPECT_NEAR(o.eigenvalues(0), 2.0 * S / 3.0, 1e-12);
    EXPECT_NEAR(o.eigenvalues(1), -S / 3.0, 1e-12);
    EXPECT_NEAR(o.eigenvalues(2), -S / 3.0, 1e-12);
    EXPECT_LT((o.director - n).norm(), 1e-9);
    EXPECT_NEAR(o.Q.trace(), 0.0, 1e-14);
  }
}

TEST(Nematic, DirectorSignConvention) {
  // A director pointing to −x, +y (η = 120° as a vector) is reported as its negative.
  const Eigen::Vector3d n(std::cos(120.0 * kDeg), std::sin(120.0 * kDeg), 0.0);
  const Eigen::Matrix3d uu = 0.1 * Eigen::Matrix3d::Identity() + 0.7 * n * n.transpose();
  const granlc::stats::NematicOrder o = granlc::stats::nematicOrder(uu);
  EXPECT_GE(o.director.x(), 0.0);
  EXPECT_NEAR(o.eta_deg, -60.0, 1e-9);
  // n_x = 0: tie broken by n_y ≥ 0, then n_z ≥ 0.
  const Eigen::Vector3d z(0.0, 0.0, 1.0);
  const granlc::stats::NematicOrder oz = granlc::stats::nematicOrder(0.1 * Eigen::Matrix3d::Identity() + 0.7 * z * z.transpose());
  EXPECT_LT((oz.director - z).norm(), 1e-12);
}

TEST(Nematic, BiaxialKnownRotation) {
  const Eigen::Matrix3d R = rotation(37.0, Eigen::Vector3d(0.3, -0.5, 0.8));
  const Eigen::Vector3d lambda(0.4, -0.05, -0.35);
  const granlc::stats::NematicOrder o = granlc::stats::nematicOrder(fromEigen(R, lambda));
  EXPECT_LT((o.eigenvalues - lambda).norm(), 1e-12);
  EXPECT_NEAR(o.S2, 0.6, 1e-12);
  EXPECT_NEAR(o.r, 0.3, 1e-12);
  for (int i = 0; i < 3; ++i) expectParallel(o.eigenvectors.col(i), R.col(i), 1e-12);
  EXPECT_NEAR(o.eigenvectors.determinant(), 1.0, 1e-12);
  EXPECT_LT((o.eigenvectors * o.eigenvalues.asDiagonal() * o.eigenvectors.transpose() - o.Q)
                .cwiseAbs()
                .maxCoeff(),
            1e-12);
  const Eigen::Vector3d e1 = R.col(0) * (R(0, 0) < 0 ? -1.0 : 1.0);
  EXPECT_NEAR(o.eta_deg, std::atan2(e1.y(), e1.x()) / kDeg, 1e-9);
}

TEST(Nematic, ShearedStateWithVorticityAxis) {
  // e1, e2 in the flow–gradient plane, e3 = z (the SI biaxiality geometry).
  const Eigen::Matrix3d R = rotation(20.0, Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d lambda(0.5, -0.2, -0.3);
  const granlc::stats::NematicOrder o = granlc::stats::nematicOrder(fromEigen(R, lambda));
  EXPECT_NEAR(o.eta_deg, 20.0, 1e-9);
  EXPECT_NEAR(o.r, 0.1, 1e-12);
  expectParallel(o.eigenvectors.col(2), Eigen::Vector3d::UnitZ(), 1e-12);
}

TEST(Nematic, FromVectors) {
  // Two perpendicular directions with weights 3 : 1 → ⟨uu⟩ = diag(3/4, 1/4, 0).
  const std::vector<Eigen::Vector3d> u{Eigen::Vector3d(2.0, 0.0, 0.0), Eigen::Vector3d(0.0, -1.0, 0.0)};
  const granlc::stats::NematicOrder o = granlc::stats::nematicOrder(u, {3.0, 1.0});
  EXPECT_NEAR(o.eigenvalues(0), 0.75 - 1.0 / 3.0, 1e-14);
  EXPECT_NEAR(o.eigenvalues(1), 0.25 - 1.0 / 3.0, 1e-14);
  EXPECT_NEAR(o.eigenvalues(2), -1.0 / 3.0, 1e-14);
  EXPECT_NEAR(o.S2, 0.625, 1e-14);
  EXPECT_NEAR(o.r, 0.25, 1e-14);
  // Unweighted repetition gives the same.
  const std::vector<Eigen::Vector3d> rep{u[0], u[0], u[0], u[1]};
  EXPECT_NEAR(granlc::stats::nematicOrder(rep).S2, 0.625, 1e-14);
  // Head–tail: u and −u are the same orientation.
  const Eigen::Vector3d a(std::cos(30.0 * kDeg), std::sin(30.0 * kDeg), 0.0);
  const granlc::stats::NematicOrder oa = granlc::stats::nematicOrder(std::vector<Eigen::Vector3d>{a, -a, a});
  EXPECT_NEAR(oa.S2, 1.0, 1e-13);
  EXPECT_NEAR(oa.eta_deg, 30.0, 1e-9);
  EXPECT_NEAR(granlc::stats::orderParameterS4({a, -a}, oa.director), 1.0, 1e-13);
}

TEST(Nematic, NearIsotropicPointSet) {
  // Fibonacci sphere points: ⟨uu⟩ → I/3, ⟨P4⟩ → 0.
  std::vector<Eigen::Vector3d> u;
  const int n = 20000;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n;
    const double s = std::sqrt(1.0 - z * z);
    u.emplace_back(s * std::cos(golden * i), s * std::sin(golden * i), z);
  }
  const granlc::stats::NematicOrder o = granlc::stats::nematicOrder(u);
  EXPECT_LT(o.S2, 1e-3);
  EXPECT_LT(std::abs(granlc::stats::orderParameterS4(u, Eigen::Vector3d::UnitX())), 1e-3);
}

TEST(Nematic, RejectsBadInput) {
  Eigen::Matrix3d bad = Eigen::Matrix3d::Identity() / 2.0;  // trace 1.5
  EXPECT_THROW(granlc::stats::nematicOrder(bad), granlc::InputError);
  Eigen::Matrix3d asym = Eigen::Matrix3d::Identity() / 3.0;
  asym(0, 1) = 0.1;
  EXPECT_THROW(granlc::stats::nematicOrder(asym), granlc::InputError);
  Eigen::Matrix3d nan = Eigen::Matrix3d::Identity() / 3.0;
  nan(2, 2) = std::nan("");
  EXPECT_THROW(granlc::stats::nematicOrder(nan), granlc::InputError);
  EXPECT_THROW(granlc::stats::nematicOrder(std::vector<Eigen::Vector3d>{}), granlc::InputError);
  EXPECT_THROW(granlc::stats::nematicOrder(std::vector<Eigen::Vector3d>{Eigen::Vector3d::Zero()}), granlc::InputError);
  EXPECT_THROW(granlc::stats::nematicOrder(std::vector<Eigen::Vector3d>{Eigen::Vector3d::UnitX()}, {-1.0}), granlc::InputError);
  EXPECT_THROW(granlc::stats::nematicOrder(std::vector<Eigen::Vector3d>{Eigen::Vector3d::UnitX()}, {0.0}), granlc::InputError);
  EXPECT_THROW(granlc::stats::nematicOrder(std::vector<Eigen::Vector3d>{Eigen::Vector3d::UnitX()}, {1.0, 2.0}), granlc::InputError);
}

}  // namespace
