// Joint drive fit (calibration/JointDriveFit.hpp): four synthetic "runs" at switch weights
// S = 0.02, 0.3, 0.7, 0.98, each with its own closures (D̃_r differs), whose profiles ω̃(ϑ)
// and director (S2, η) are the continuum model's at c_i = (1 − S_i) c_low + S_i c_high
// plus Gaussian noise of known σ, are fitted back: both states within 3 standard errors,
// and 95 % intervals covering the truth 90–99 % of the time over many replicates. No mean
// field (kernel none) and L = 16 keep a steady solve at about a millisecond.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

#include "calibration/DriveFit.hpp"
#include "calibration/DriveSwitchFit.hpp"
#include "calibration/JointDriveFit.hpp"
#include "core/Error.hpp"

using granlc::calibration::DriveFit;
using granlc::calibration::JointDriveFit;
using granlc::solver::DriveCoefficients;
using granlc::solver::SolveConfig;

namespace {

constexpr int kBins = 15;
constexpr double kSigma = 0.01, kS2Err = 0.005, kEtaErr = 0.5;
const double kLow[3] = {-0.10, 0.15, 0.02};
const double kHigh[3] = {-0.40, 0.45, 0.08};
const double kS[4] = {0.02, 0.3, 0.7, 0.98};
const double kDr[4] = {0.03, 0.04, 0.05, 0.06};

SolveConfig base(int run) {
  SolveConfig c;
  c.kernel = "none";
  c.shape = "spheroid";
  c.alpha = 3.0;
  c.phi = 0.5;
  c.diffusivity = "constant";
  c.dr = kDr[run];
  c.L = 16;
  c.tail_tol = 1e-3;  // L is fixed; the tail is only reported
  c.profile_bins = kBins;
  return c;
}

DriveCoefficients coefficients(int run) {
  const double s = kS[run];
  return {(1 - s) * kLow[0] + s * kHigh[0], (1 - s) * kLow[1] + s * kHigh[1], (1 - s) * kLow[2] + s * kHigh[2]};
}

// the clean model vectors (profile, S2, η) of the four runs
std::vector<std::vector<double>> cleanRuns() {
  std::vector<std::vector<double>> out;
  for (int r = 0; r < 4; ++r) {
    DriveFit gen(base(r));
    out.push_back(gen.modelProfile(coefficients(r)));
  }
  return out;
}

std::vector<JointDriveFit::Run> noisyRuns(const std::vector<std::vector<double>>& clean, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<JointDriveFit::Run> runs;
  for (int r = 0; r < 4; ++r) {
    JointDriveFit::Run run;
    run.name = "synthetic run " + std::to_string(r);
    run.base = base(r);
    run.S = kS[r];
    for (int i = 0; i < kBins; ++i) {
      run.profile.theta_deg.push_back(-90.0 + (i + 0.5) * 180.0 / kBins);
      run.profile.omega.push_back(clean[static_cast<std::size_t>(r)][static_cast<std::size_t>(i)] + kSigma * g(rng));
      run.profile.sigma.push_back(kSigma);
    }
    run.profile.S2 = clean[static_cast<std::size_t>(r)][kBins] + kS2Err * g(rng);
    run.profile.S2_err = kS2Err;
    run.profile.eta_deg = clean[static_cast<std::size_t>(r)][kBins + 1] + kEtaErr * g(rng);
    run.profile.eta_err = kEtaErr;
    runs.push_back(std::move(run));
  }
  return runs;
}

Eigen::Matrix<double, 6, 1> truth() {
  Eigen::Matrix<double, 6, 1> t;
  t << kLow[0], kLow[1], kLow[2], kHigh[0], kHigh[1], kHigh[2];
  return t;
}

}  // namespace

TEST(JointDriveFit, RecoversBothStatesWithinThreeSigma) {
  const auto clean = cleanRuns();
  std::mt19937_64 rng(4242);
  const auto runs = noisyRuns(clean, rng);
  Eigen::Matrix<double, 6, 1> start = truth();
  start += Eigen::Matrix<double, 6, 1>::Constant(0.03);  // away from the truth
  const JointDriveFit::Result res = JointDriveFit::fit(runs, start, "test");
  const auto t = truth();
  for (Eigen::Index j = 0; j < 6; ++j) {
    std::printf("%s: fitted %.5f +- %.5f, truth %.5f, |dev|/err = %.2f\n", res.fit.names[static_cast<std::size_t>(j)].c_str(),
                res.fit.values(j), res.fit.errors(j), t(j), std::abs(res.fit.values(j) - t(j)) / res.fit.errors(j));
    EXPECT_LT(std::abs(res.fit.values(j) - t(j)), 3.0 * res.fit.errors(j));
    EXPECT_GT(res.fit.errors(j), 0.0);
  }
  std::printf("chi2/dof %.3f (dof %d), %d iterations, %d steady solves\n", res.fit.reducedChi2(), res.fit.dof,
              res.fit.iterations, res.solves);
  EXPECT_TRUE(res.fit.converged);
  EXPECT_TRUE(res.excluded.empty());
  EXPECT_FALSE(res.fit.errorsScaled);
  EXPECT_EQ(res.fit.dof, 4 * (kBins + 2) - 6);
}

TEST(JointDriveFit, NinetyFivePercentIntervalsCoverTheTruth) {
  const auto clean = cleanRuns();
  constexpr int kReplicates = 60;  // 360 intervals: binomial sd ≈ 1.1 %
  std::mt19937_64 rng(99);
  const auto t = truth();
  int covered = 0, intervals = 0;
  double z2 = 0.0;
  for (int rep = 0; rep < kReplicates; ++rep) {
    const auto runs = noisyRuns(clean, rng);
    // started at the truth (the start from elsewhere is tested above): fewer iterations
    const JointDriveFit::Result res = JointDriveFit::fit(runs, t, "coverage");
    ASSERT_TRUE(res.fit.converged) << "replicate " << rep;
    for (Eigen::Index j = 0; j < 6; ++j) {
      const auto [lo, hi] = res.fit.confidenceInterval(static_cast<std::size_t>(j), 0.95);
      covered += lo <= t(j) && t(j) <= hi;
      ++intervals;
      const double z = (res.fit.values(j) - t(j)) / res.fit.errors(j);
      z2 += z * z;
    }
  }
  const double frac = static_cast<double>(covered) / intervals;
  std::printf("%d replicates: 95%% intervals cover the truth in %.1f%% of %d; rms (fit - truth)/err = %.3f\n",
              kReplicates, 100.0 * frac, intervals, std::sqrt(z2 / intervals));
  EXPECT_GE(frac, 0.90);
  EXPECT_LE(frac, 0.99);
}

TEST(JointDriveFit, RejectsBadInput) {
  const auto clean = cleanRuns();
  std::mt19937_64 rng(1);
  auto runs = noisyRuns(clean, rng);
  const std::vector<JointDriveFit::Run> one(runs.begin(), runs.begin() + 1);
  EXPECT_THROW(JointDriveFit::fit(one, truth(), "test"), granlc::InputError);
  runs[2].S = 1.5;
  try {
    JointDriveFit::fit(runs, truth(), "test");
    FAIL() << "S = 1.5 accepted";
  } catch (const granlc::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("synthetic run 2"), std::string::npos) << e.what();
  }
}

// ---- anchors: runs entering by their drive-fit coefficients ----------------------------
// Runs 2 and 3 (S = 0.7, 0.98) enter as anchors — their coefficients c(S) plus correlated
// Gaussian noise of a known covariance C, whitened by DriveSwitchFit::whitening — and runs
// 0 and 1 (S = 0.02, 0.3) by their noisy profiles and directors through the model, as the
// anchored drive states of `granlc calibrate` combine identified and screening runs.

namespace {

Eigen::Matrix3d anchorCovariance(int run) {
  Eigen::Matrix3d C;
  C << 4e-4, 1e-4, 0.0, 1e-4, 3e-4, -5e-5, 0.0, -5e-5, 2e-4;
  return (run == 2 ? 1.0 : 1.5) * C;
}

std::vector<JointDriveFit::Anchor> noisyAnchors(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<JointDriveFit::Anchor> out;
  for (int r = 2; r < 4; ++r) {
    const Eigen::Matrix3d C = anchorCovariance(r);
    const Eigen::Matrix3d L = C.llt().matrixL();
    const DriveCoefficients c = coefficients(r);
    granlc::stats::FitResult f;
    f.names = {"c0", "c2", "s2"};
    f.values = Eigen::Vector3d(c.c0, c.c2, c.s2) + L * Eigen::Vector3d(g(rng), g(rng), g(rng));
    f.covariance = C;
    f.errors = C.diagonal().cwiseSqrt();
    const auto W = granlc::calibration::DriveSwitchFit::whitening(f);
    out.push_back({"anchor " + std::to_string(r), granlc::calibration::DriveSwitchFit::coefficients(f), *W, kS[r]});
  }
  return out;
}

std::vector<JointDriveFit::Run> firstTwo(std::vector<JointDriveFit::Run> runs) {
  runs.resize(2);
  return runs;
}

}  // namespace

TEST(JointDriveFit, AnchorsAndModelRunsRecoverBothStatesFromAnyStart) {
  const auto clean = cleanRuns();
  std::mt19937_64 rng(777);
  const auto runs = firstTwo(noisyRuns(clean, rng));
  const auto anchors = noisyAnchors(rng);
  const auto t = truth();
  Eigen::Matrix<double, 6, 1> a = t, b = t;
  a += Eigen::Matrix<double, 6, 1>::Constant(0.03);
  b -= Eigen::Matrix<double, 6, 1>::Constant(0.03);
  b(2) += 0.06;
  const JointDriveFit::Result ra = JointDriveFit::fit(runs, anchors, a, "anchored", JointDriveFit::Options{});
  const JointDriveFit::Result rb = JointDriveFit::fit(runs, anchors, b, "anchored", JointDriveFit::Options{});
  ASSERT_TRUE(ra.fit.converged);
  ASSERT_TRUE(rb.fit.converged);
  EXPECT_TRUE(ra.excluded.empty());
  EXPECT_EQ(ra.fit.dof, 2 * (kBins + 2) + 2 * 3 - 6);
  for (Eigen::Index j = 0; j < 6; ++j) {
    std::printf("%s: %.5f +- %.5f (other start %.5f), truth %.5f\n", ra.fit.names[static_cast<std::size_t>(j)].c_str(),
                ra.fit.values(j), ra.fit.errors(j), rb.fit.values(j), t(j));
    EXPECT_LT(std::abs(ra.fit.values(j) - t(j)), 3.0 * ra.fit.errors(j));
    EXPECT_LT(std::abs(ra.fit.values(j) - rb.fit.values(j)), 1e-3 * ra.fit.errors(j)) << "depends on the start";
  }
  // the anchors carry information: without them the two model runs alone fit worse
  const JointDriveFit::Result alone = JointDriveFit::fit(runs, t, "two runs", JointDriveFit::Options{});
  EXPECT_GT(alone.fit.errors(5), ra.fit.errors(5));
}

TEST(JointDriveFit, AnchoredNinetyFivePercentIntervalsCoverTheTruth) {
  const auto clean = cleanRuns();
  constexpr int kReplicates = 60;
  std::mt19937_64 rng(2024);
  const auto t = truth();
  int covered = 0, intervals = 0;
  for (int rep = 0; rep < kReplicates; ++rep) {
    const auto runs = firstTwo(noisyRuns(clean, rng));
    const auto anchors = noisyAnchors(rng);
    const JointDriveFit::Result res = JointDriveFit::fit(runs, anchors, t, "coverage", JointDriveFit::Options{});
    ASSERT_TRUE(res.fit.converged) << "replicate " << rep;
    for (Eigen::Index j = 0; j < 6; ++j) {
      const auto [lo, hi] = res.fit.confidenceInterval(static_cast<std::size_t>(j), 0.95);
      covered += lo <= t(j) && t(j) <= hi;
      ++intervals;
    }
  }
  const double frac = static_cast<double>(covered) / intervals;
  std::printf("anchored: 95%% intervals cover the truth in %.1f%% of %d\n", 100.0 * frac, intervals);
  EXPECT_GE(frac, 0.90);
  EXPECT_LE(frac, 0.99);
}

TEST(JointDriveFit, RejectsBadAnchors) {
  const auto clean = cleanRuns();
  std::mt19937_64 rng(5);
  auto runs = firstTwo(noisyRuns(clean, rng));
  auto anchors = noisyAnchors(rng);
  anchors[1].S = -0.1;
  try {
    JointDriveFit::fit(runs, anchors, truth(), "test", JointDriveFit::Options{});
    FAIL() << "S = -0.1 accepted";
  } catch (const granlc::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("anchor 3"), std::string::npos) << e.what();
  }
  // one anchor alone is too little; one anchor and one run are enough
  EXPECT_THROW(JointDriveFit::fit({}, {anchors[0]}, truth(), "test", JointDriveFit::Options{}), granlc::InputError);
  anchors[1].S = kS[3];
  runs.resize(1);
  EXPECT_NO_THROW(JointDriveFit::fit(runs, {anchors[0]}, truth(), "test", JointDriveFit::Options{}));
}
