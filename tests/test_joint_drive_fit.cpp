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

#include "calibration/DriveFit.hpp"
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
