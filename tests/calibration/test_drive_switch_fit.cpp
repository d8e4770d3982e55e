// Joint two-state switch of the drive coefficients (calibration/DriveSwitchFit.hpp):
// synthetic drive fits c_i = (1 − S_i) c_low + S_i c_high + correlated Gaussian noise of
// known covariance C_i — at low friction one sharp direction and two loose ones, as the
// director-constrained drive fits give — are fitted back: recovery within 3 standard
// errors, 95 % intervals covering the truth 90–99 % of the time, the sharp combination kept
// sharp, and clear errors for unusable input.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "calibration/DriveSwitchFit.hpp"
#include "core/Error.hpp"

using granlc::calibration::DriveSwitchFit;
using granlc::stats::FitResult;

namespace {

const Eigen::Vector3d kLow(-0.003, 0.004, 0.002);
const Eigen::Vector3d kHigh(-0.50, 0.45, 0.12);
const std::vector<double> kS{0.0, 0.001, 0.006, 0.2, 0.5, 0.9, 0.99, 1.0};
const char* kNames[6] = {"c0_low", "c2_low", "s2_low", "c0_high", "c2_high", "s2_high"};

// The sharp direction at low friction: the rotation rate at a director near 20°.
Eigen::Vector3d sharpDirection() { return Eigen::Vector3d(1.0, 0.75, 0.66).normalized(); }

Eigen::Matrix3d covarianceFor(double S, std::mt19937_64& rng) {
  Eigen::Matrix3d V;
  if (S < 0.1) {
    // sharp along the director's rotation rate, loose in the plane orthogonal to it
    const Eigen::Vector3d a = sharpDirection();
    Eigen::Vector3d b = a.unitOrthogonal();
    V.col(0) = a;
    V.col(1) = b;
    V.col(2) = a.cross(b);
    return V * Eigen::Vector3d(1e-12, 1e-3, 4e-2).asDiagonal() * V.transpose();
  }
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Matrix3d M;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) M(i, j) = g(rng);
  const Eigen::HouseholderQR<Eigen::Matrix3d> qr(M);
  V = qr.householderQ();
  return V * Eigen::Vector3d(1e-4, 2e-4, 5e-4).asDiagonal() * V.transpose();
}

FitResult driveFit(const Eigen::Vector3d& c, const Eigen::Matrix3d& C) {
  FitResult f;
  f.names = {"c0", "c2", "s2"};
  f.values = c;
  f.covariance = C;
  f.errors = C.diagonal().cwiseMax(0.0).cwiseSqrt();
  f.converged = true;
  return f;
}

std::vector<FitResult> replicate(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<FitResult> out;
  for (double S : kS) {
    const Eigen::Matrix3d C = covarianceFor(S, rng);
    const Eigen::Matrix3d L = C.llt().matrixL();
    const Eigen::Vector3d z(g(rng), g(rng), g(rng));
    out.push_back(driveFit((1.0 - S) * kLow + S * kHigh + L * z, C));
  }
  return out;
}

double truth(int p) { return p < 3 ? kLow(p) : kHigh(p - 3); }

}  // namespace

TEST(DriveSwitchFit, RecoversLowAndHighWithinThreeSigma) {
  std::mt19937_64 rng(11);
  const auto drives = replicate(rng);
  const auto r = DriveSwitchFit::fit(kS, drives, "test");
  EXPECT_TRUE(r.diagonalFallback.empty());
  for (int p = 0; p < 6; ++p) {
    const double v = r.fit.value(kNames[p]), e = r.fit.error(kNames[p]);
    EXPECT_GT(e, 0.0) << kNames[p];
    EXPECT_LT(std::abs(v - truth(p)), 3.0 * e) << kNames[p] << " = " << v << " +- " << e << ", truth " << truth(p);
  }
}

TEST(DriveSwitchFit, NinetyFivePercentIntervalsCoverTheTruth) {
  std::mt19937_64 rng(12);
  const int reps = 400;
  std::vector<int> covered(6, 0);
  for (int k = 0; k < reps; ++k) {
    const auto r = DriveSwitchFit::fit(kS, replicate(rng), "test");
    for (int p = 0; p < 6; ++p) {
      const auto [lo, hi] = r.fit.confidenceInterval(kNames[p], 0.95);
      covered[static_cast<std::size_t>(p)] += lo <= truth(p) && truth(p) <= hi;
    }
  }
  for (int p = 0; p < 6; ++p) {
    const double f = static_cast<double>(covered[static_cast<std::size_t>(p)]) / reps;
    EXPECT_GE(f, 0.90) << kNames[p];
    EXPECT_LE(f, 0.99) << kNames[p];
  }
}

TEST(DriveSwitchFit, KeepsTheSharpLowFrictionCombinationSharp) {
  std::mt19937_64 rng(13);
  auto drives = replicate(rng);
  // one low-friction covariance as GSL returns it near the soft mode: the sharp eigenvalue
  // at round-off, slightly negative
  {
    const Eigen::Vector3d a = sharpDirection();
    Eigen::Matrix3d C = drives[1].covariance;
    C -= (a.dot(C * a) + 1e-19) * a * a.transpose();
    drives[1].covariance = C;
  }
  const auto r = DriveSwitchFit::fit(kS, drives, "test");
  EXPECT_TRUE(r.diagonalFallback.empty()) << "a round-off-negative eigenvalue must not force the diagonal fallback";
  const Eigen::Vector3d a = sharpDirection();
  const Eigen::Matrix3d Clow = r.fit.covariance.topLeftCorner(3, 3);
  const Eigen::Vector3d low(r.fit.value("c0_low"), r.fit.value("c2_low"), r.fit.value("s2_low"));
  const double sigmaSharp = std::sqrt(a.dot(Clow * a));
  const double sigmaMin = std::min({r.fit.error("c0_low"), r.fit.error("c2_low"), r.fit.error("s2_low")});
  EXPECT_LT(sigmaSharp, 1e-2 * sigmaMin) << "the sharp combination lost its precision";
  EXPECT_LT(std::abs(a.dot(low - kLow)), 3.0 * sigmaSharp + 1e-12);
}

TEST(DriveSwitchFit, FallsBackToErrorsAndRejectsUnusableInput) {
  std::mt19937_64 rng(14);
  auto drives = replicate(rng);
  drives[4].covariance(0, 1) = std::nan("");
  const auto r = DriveSwitchFit::fit(kS, drives, "test");
  ASSERT_EQ(r.diagonalFallback.size(), 1u);
  EXPECT_EQ(r.diagonalFallback[0], 4u);
  drives[4].errors(2) = 0.0;
  EXPECT_THROW(DriveSwitchFit::fit(kS, drives, "test"), granlc::InputError);
  EXPECT_THROW(DriveSwitchFit::fit({0.0, 1.0}, replicate(rng), "test"), granlc::InputError);
  FitResult wrong = drives[0];
  wrong.names = {"a", "b", "c"};
  EXPECT_THROW(DriveSwitchFit::fit({0.0, 1.0}, {wrong, drives[7]}, "test"), granlc::InputError);
}

// The whitening of a drive fit makes its covariance the identity; identification compares
// |c| with the largest standard error in coefficient space: the low-friction fits of this
// file (|c| ≈ 0.005, loose directions σ = 0.2) are not identified, the high-friction ones
// (|c| ≈ 0.68, σ ≤ 0.022) are; an unusable covariance is neither whitened nor identified.
TEST(DriveSwitchFit, WhitensAndTellsIdentifiedDrivesFromUnidentifiedOnes) {
  std::mt19937_64 rng(15);
  const auto drives = replicate(rng);
  for (std::size_t r = 0; r < drives.size(); ++r) {
    const auto W = DriveSwitchFit::whitening(drives[r]);
    ASSERT_TRUE(W.has_value()) << r;
    const Eigen::Matrix3d I = *W * drives[r].covariance * W->transpose();
    // the sharp low-friction eigenvalue (1e-12) is not floored (floor 1e-12 λ_max = 4e-14)
    EXPECT_LT((I - Eigen::Matrix3d::Identity()).norm(), 1e-3) << r;
    EXPECT_EQ(DriveSwitchFit::identified(drives[r], 3.0), kS[r] >= 0.1) << "run " << r << ", S = " << kS[r];
  }
  EXPECT_NEAR((DriveSwitchFit::coefficients(drives[7]) - kHigh).norm(), 0.0, 0.1);
  // the threshold is the ratio: |c| / sqrt(lambda_max) of the S = 0.2 run is between 3 and its own value
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(drives[3].covariance);
  const double ratio = DriveSwitchFit::coefficients(drives[3]).norm() / std::sqrt(es.eigenvalues().maxCoeff());
  EXPECT_TRUE(DriveSwitchFit::identified(drives[3], 0.99 * ratio));
  EXPECT_FALSE(DriveSwitchFit::identified(drives[3], 1.01 * ratio));
  FitResult bad = drives[7];
  bad.covariance(0, 0) = std::nan("");
  EXPECT_FALSE(DriveSwitchFit::whitening(bad).has_value());
  EXPECT_FALSE(DriveSwitchFit::identified(bad, 3.0));
  bad.covariance = Eigen::Matrix3d::Zero();
  EXPECT_FALSE(DriveSwitchFit::whitening(bad).has_value());
  EXPECT_FALSE(DriveSwitchFit::identified(bad, 3.0));
}
