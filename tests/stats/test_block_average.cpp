// stats/BlockAverage: standard error of the mean of correlated series, against the
// analytic variance of the mean of white noise and of an AR(1) process.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "core/Error.hpp"
#include "stats/BlockAverage.hpp"

using granlc::stats::BlockAverage;

namespace {

// x_t = ρ x_{t−1} + σ_ε ε_t, started from the stationary distribution.
std::vector<double> ar1(std::size_t n, double rho, double sigmaX, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  const double sigmaE = sigmaX * std::sqrt(1.0 - rho * rho);
  std::vector<double> x(n);
  x[0] = sigmaX * g(rng);
  for (std::size_t t = 1; t < n; ++t) x[t] = rho * x[t - 1] + sigmaE * g(rng);
  return x;
}

// Exact standard error of the mean of n values of a stationary AR(1) process:
// Var(x̄) = σ_x²/n [1 + 2 Σ_{k=1}^{n−1} (1 − k/n) ρ^k].
double ar1Error(std::size_t n, double rho, double sigmaX) {
  double sum = 1.0, rk = 1.0;
  const double nd = static_cast<double>(n);
  for (std::size_t k = 1; k < n; ++k) {
    rk *= rho;
    if (rk < 1e-18) break;
    sum += 2.0 * (1.0 - static_cast<double>(k) / nd) * rk;
  }
  return sigmaX * std::sqrt(sum / nd);
}

}  // namespace

TEST(BlockAverage, WhiteNoiseEqualsSigmaOverRootN) {
  std::mt19937_64 rng(12345);
  std::normal_distribution<double> g(3.0, 2.0);
  const std::size_t n = 1 << 16;
  int levelZero = 0, covered = 0;
  const int replicates = 200;
  double meanRatio = 0.0;
  for (int rep = 0; rep < replicates; ++rep) {
    std::vector<double> x(n);
    for (auto& v : x) v = g(rng);
    const auto r = BlockAverage::compute(x);
    EXPECT_TRUE(r.converged);
    if (r.level == 0) {
      ++levelZero;
      // At level 0 the error is exactly the sample standard deviation over √n.
      double ss = 0.0;
      for (double v : x) ss += (v - r.mean) * (v - r.mean);
      const double sd = std::sqrt(ss / static_cast<double>(n - 1));
      EXPECT_NEAR(r.error, sd / std::sqrt(static_cast<double>(n)), 1e-12 * sd);
    }
    meanRatio += r.error / (2.0 / std::sqrt(static_cast<double>(n)));
    if (std::abs(r.mean - 3.0) < 1.959964 * r.error) ++covered;
  }
  meanRatio /= replicates;
  std::printf("white noise, n = %zu, %d replicates: level 0 chosen %d times, <error>/(sigma/sqrt n) = %.4f, "
              "95%% coverage %.3f\n",
              n, replicates, levelZero, meanRatio, covered / double(replicates));
  // α = 0.01: level 0 should be chosen ≈ 99 % of the time.
  EXPECT_GE(levelZero, 190);
  EXPECT_NEAR(meanRatio, 1.0, 0.02);
  EXPECT_GE(covered, 180);  // 90 %
  EXPECT_LE(covered, 198);  // 99 %
}

TEST(BlockAverage, Ar1MatchesAnalyticError) {
  // Tolerance stated: the mean of the blocked error over 20 replicates within 10 % of the
  // exact value, every single replicate within 25 % (the blocking estimate at the chosen
  // level has a relative scatter of 1/sqrt(2 n_k) ≈ 3–6 % and a small downward bias of
  // order τ/blockSize).
  const std::size_t n = 1 << 17;
  for (double rho : {0.5, 0.9, 0.98}) {
    std::mt19937_64 rng(777 + static_cast<unsigned>(rho * 100));
    const double exact = ar1Error(n, rho, 1.5);
    const int replicates = 20;
    double mean = 0.0, worst = 0.0;
    int covered = 0;
    std::size_t lvlMin = 100, lvlMax = 0;
    for (int rep = 0; rep < replicates; ++rep) {
      const auto x = ar1(n, rho, 1.5, rng);
      const auto r = BlockAverage::compute(x);
      EXPECT_TRUE(r.converged) << "rho " << rho;
      const double rel = r.error / exact - 1.0;
      mean += r.error / exact;
      worst = std::max(worst, std::abs(rel));
      lvlMin = std::min(lvlMin, r.level);
      lvlMax = std::max(lvlMax, r.level);
      if (std::abs(r.mean) < 1.959964 * r.error) ++covered;
    }
    mean /= replicates;
    std::printf("AR(1) rho = %.2f, n = %zu: exact error %.5g, <blocked/exact> = %.4f, worst |rel| = %.3f, "
                "levels %zu..%zu, coverage %d/%d\n",
                rho, n, exact, mean, worst, lvlMin, lvlMax, covered, replicates);
    EXPECT_NEAR(mean, 1.0, 0.10) << "rho " << rho;
    EXPECT_LT(worst, 0.25) << "rho " << rho;
    // The naive error would be off by sqrt((1+ρ)/(1−ρ)); make sure we are not there.
    EXPECT_GT(lvlMin, 0u) << "rho " << rho;
  }
}

TEST(BlockAverage, SeriesShorterThanItsCorrelationTimeIsALowerBound) {
  // 64 values of a process with τ ≈ 400: no test can see a correlation longer than the
  // series (the documented limitation); the error is then only a lower bound.
  std::mt19937_64 rng(5);
  const auto x = ar1(64, 0.995, 1.0, rng);
  const auto r = BlockAverage::compute(x);
  std::printf("short AR(1): converged = %d, level %zu, error %.4g (exact %.4g)\n", r.converged, r.level, r.error,
              ar1Error(64, 0.995, 1.0));
  EXPECT_LT(r.error, ar1Error(64, 0.995, 1.0));  // a lower bound
}

TEST(BlockAverage, SpecialCasesAndBadInput) {
  const auto c = BlockAverage::compute(std::vector<double>(100, 2.5));
  EXPECT_DOUBLE_EQ(c.mean, 2.5);
  EXPECT_EQ(c.error, 0.0);
  EXPECT_TRUE(c.converged);

  const auto one = BlockAverage::compute({4.0});
  EXPECT_DOUBLE_EQ(one.mean, 4.0);
  EXPECT_TRUE(std::isnan(one.error));
  EXPECT_FALSE(one.converged);

  const auto three = BlockAverage::compute({1.0, 2.0, 3.0});
  EXPECT_NEAR(three.error, std::sqrt(1.0 / 3.0), 1e-12);  // sd 1 over √3

  EXPECT_THROW(BlockAverage::compute(std::vector<double>{}), granlc::InputError);
  EXPECT_THROW(BlockAverage::compute({1.0, std::numeric_limits<double>::quiet_NaN()}), granlc::InputError);
  BlockAverage::Options bad;
  bad.significance = 1.5;
  EXPECT_THROW(BlockAverage::compute({1.0, 2.0}, bad), granlc::InputError);
}
