// The initial decay rate of a correlation function (stats/InitialDecayRate; definition and
// window rule: docs/rotational-diffusion.md) on synthetic C(Δγ) with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include "core/Error.hpp"
#include "stats/InitialDecayRate.hpp"

using granlc::stats::InitialDecayRate;

namespace {

constexpr double kFrame = 0.05;  // snapshot spacing in strain, as in the DEM runs

std::vector<double> lags(std::size_t n) {
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = static_cast<double>(i + 1) * kFrame;
  return x;
}

// One "origin" per lag: the noiseless curve as a 1-origin matrix.
InitialDecayRate::Result exact(const std::function<double(double)>& C, std::size_t n,
                               const InitialDecayRate::Options& o = {}) {
  const auto x = lags(n);
  std::vector<double> c;
  for (double v : x) c.push_back(C(v));
  return InitialDecayRate::estimate(x, c, 1, o);
}

// The local model fitted by brute force over κ on the given window (independent of the
// grid-plus-golden-section search): the rate s − max(c0 − 1, 0) κ of the best κ.
double bruteForceRate(const std::vector<double>& x, const std::vector<double>& c) {
  double best = std::numeric_limits<double>::infinity(), rate = 0.0;
  const double xh = x.back();
  for (int k = -40000; k <= 300000; ++k) {
    const double kappa = k * 1e-4 / xh;
    // Least squares of c on (1, E) by the normal equations.
    double n = 0, se = 0, sc = 0, see = 0, sec = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double e = std::abs(kappa) < 1e-12 ? x[i] : (1 - std::exp(-kappa * x[i])) / kappa;
      n += 1;
      se += e;
      sc += c[i];
      see += e * e;
      sec += e * c[i];
    }
    const double det = n * see - se * se;
    const double c0 = (see * sc - se * sec) / det, b = (n * sec - se * sc) / det;  // c = c0 + b E
    double rss = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double e = std::abs(kappa) < 1e-12 ? x[i] : (1 - std::exp(-kappa * x[i])) / kappa;
      rss += std::pow(c[i] - c0 - b * e, 2);
    }
    if (rss < best) {
      best = rss;
      rate = -b - std::max(c0 - 1.0, 0.0) * kappa;
    }
  }
  return rate;
}

// Per-origin data with a known noise: C_o(x_l) = C(x_l) + σ_w w + σ_rw Σ_{j ≤ l} ξ_j √Δγ
// (white plus a random walk over the lags, as the accumulated displacement noise of one
// origin), AR(1) with coefficient ρ from one origin to the next (overlapping origins).
struct NoisyData {
  std::vector<double> x, perOrigin;
  std::size_t origins = 0;
};

NoisyData noisy(const std::function<double(double)>& C, std::size_t n, std::size_t origins, double sw, double srw,
                double rho, std::mt19937_64& rng) {
  NoisyData d;
  d.x = lags(n);
  d.origins = origins;
  d.perOrigin.assign(n * origins, 0.0);
  std::normal_distribution<double> g;
  std::vector<double> w(n, 0.0), xi(n, 0.0);
  const double a = std::sqrt(1 - rho * rho);
  for (std::size_t o = 0; o < origins; ++o) {
    double walk = 0;
    for (std::size_t l = 0; l < n; ++l) {
      w[l] = o == 0 ? g(rng) : rho * w[l] + a * g(rng);
      xi[l] = o == 0 ? g(rng) : rho * xi[l] + a * g(rng);
      walk += xi[l] * std::sqrt(kFrame);
      d.perOrigin[l * origins + o] = C(d.x[l]) + sw * w[l] + srw * walk;
    }
  }
  return d;
}

double singleExp(double x, double a, double g) { return a + (1 - a) * std::exp(-x / g); }

}  // namespace

TEST(InitialDecayRate, SingleExponentialWithPlateauGivesThePapersDiffusivity) {
  // (A∞, γ_r): the paper's D̃_r = (1 − A∞)/(4 γ_r) = rate/4, on any window.
  for (auto [a, g] : {std::pair{1.0 / 3, 10.0 / 3}, {0.8, 2.0}, {0.45, 1.8}, {0.9, 12.0}, {0.3, 0.4}}) {
    const auto r = exact([&](double x) { return singleExp(x, a, g); }, 120);
    const double dPaper = (1 - a) / (4 * g);
    std::printf("A_inf %.3f gamma_r %.3f: D = %.8f (paper %.8f), window %.2f..%.2f (%zu lags), c0 %.6f, 1/kappa %.4f\n",
                a, g, r.rate / 4, dPaper, r.x_lo, r.x_hi, r.points, r.c0, 1 / r.kappa);
    ASSERT_TRUE(r.measured) << r.message;
    EXPECT_NEAR(r.rate / 4 / dPaper, 1.0, 1e-6);
    EXPECT_NEAR(r.c0, 1.0, 1e-6);
    EXPECT_NEAR(r.kappa * g, 1.0, 1e-4);
    EXPECT_EQ(r.first, 0u);  // no ballistic regime
    // The window rule: the rate falls by e^{−0.2} over the window (to the lag grid).
    if (r.points > 6) {
      EXPECT_LE(r.x_hi - r.x_lo, 0.2 * g + 1e-9);
      EXPECT_GT(r.x_hi - r.x_lo + kFrame, 0.2 * g - 1e-9);
    } else {
      EXPECT_EQ(r.points, 6u);  // the fewest lags of a window
    }
  }
}

TEST(InitialDecayRate, SumOfTwoExponentialsGivesTheDefinedInitialRate) {
  // C = 1 − a1 (1 − e^{−x/τ1}) − a2 (1 − e^{−x/τ2}): −C′(0) = a1/τ1 + a2/τ2.
  struct Case {
    double a1, t1, a2, t2;
  };
  for (const Case k : {Case{0.2, 0.5, 0.4, 5.0}, Case{0.1, 0.3, 0.5, 3.0}, Case{0.3, 1.0, 0.3, 4.0}}) {
    auto C = [&](double x) { return 1 - k.a1 * (1 - std::exp(-x / k.t1)) - k.a2 * (1 - std::exp(-x / k.t2)); };
    const auto r = exact(C, 120);
    ASSERT_TRUE(r.measured) << r.message;
    const double brute = bruteForceRate(r.x, r.c);
    const double trueRate = k.a1 / k.t1 + k.a2 / k.t2;
    std::printf("two exponentials (%.1f, %.1f; %.1f, %.1f): rate %.6f, brute force on the window %.6f, -C'(0) %.6f "
                "(%.2f %%), window %.2f..%.2f\n",
                k.a1, k.t1, k.a2, k.t2, r.rate, brute, trueRate, 100 * (r.rate / trueRate - 1), r.x_lo, r.x_hi);
    // The estimator evaluates its definition (the local model on the rule's window)...
    EXPECT_NEAR(r.rate / brute, 1.0, 2e-4);
    // ... which is the true initial rate to the resolution of the lag grid (the fastest
    // time here is 6 to 20 lags; the shortest window is 6 lags).
    EXPECT_NEAR(r.rate / trueRate, 1.0, 0.03);
  }
}

TEST(InitialDecayRate, StretchedExponentialGivesTheDefinedInitialRate) {
  // C = A + (1 − A) exp(−(x/τ)^β), β < 1: −C′(0) is infinite, so the initial rate is the one
  // the definition gives on the lag grid (finite, between the secant slopes of the window).
  for (double beta : {0.5, 0.7, 0.9}) {
    auto C = [&](double x) { return 0.4 + 0.6 * std::exp(-std::pow(x / 2.0, beta)); };
    const auto r = exact(C, 120);
    ASSERT_TRUE(r.measured) << r.message;
    const double brute = bruteForceRate(r.x, r.c);
    const double secantFirst = (1 - C(kFrame)) / kFrame;        // from 0 to the first lag
    const double secantWindow = (C(r.x_lo) - C(r.x_hi)) / (r.x_hi - r.x_lo);
    std::printf("stretched beta %.1f: rate %.6f, brute force %.6f, secants %.6f (0..first) %.6f (window), window "
                "%.2f..%.2f\n",
                beta, r.rate, brute, secantFirst, secantWindow, r.x_lo, r.x_hi);
    EXPECT_NEAR(r.rate / brute, 1.0, 2e-4);
    EXPECT_GT(r.rate, secantWindow);
    EXPECT_LT(r.rate, 2 * secantFirst);
    // β → 1 approaches the exponential's (1 − A)/τ.
  }
}

TEST(InitialDecayRate, BallisticStartIsSkippedAndItsDelayRemoved) {
  // Persistent rotation: 1 − C ∝ Δ − τ(1 − e^{−Δ/τ}) inside an exponential relaxation
  // (angular velocity correlated over the strain τ): the diffusive rate is 4 D = (1 − A) κ.
  const double a = 0.4, kappa = 0.5, tau = 0.1;
  auto C = [&](double x) { return a + (1 - a) * std::exp(-kappa * (x - tau * (1 - std::exp(-x / tau)))); };
  const auto r = exact(C, 120);
  ASSERT_TRUE(r.measured) << r.message;
  const double truth = (1 - a) * kappa;
  std::printf("ballistic start tau %.2f: first lag used %.2f, rate %.5f (truth %.5f, %.2f %%), slope %.5f, delay %.4f\n",
              tau, r.x_lo, r.rate, truth, 100 * (r.rate / truth - 1), r.slope, r.delay);
  EXPECT_GE(r.x_lo, 2 * tau);
  EXPECT_NEAR(r.rate / truth, 1.0, 0.05);
  EXPECT_GT(r.delay, 0.5 * tau);
  EXPECT_LT(r.delay, 1.5 * tau);
}

TEST(InitialDecayRate, ErrorCoversTheTruthAtTheStatedRate) {
  // Known noise, 300 replicates: the jackknife error over 8 blocks of origins is a
  // Student-t error with 7 degrees of freedom: |z| < 1 in 65 %, < 2 in 91 % of cases.
  const double a = 0.45, g = 1.8;
  auto C = [&](double x) { return singleExp(x, a, g); };
  const double truth = (1 - a) / g;
  std::mt19937_64 rng(20261220);
  const int reps = 300;
  int in1 = 0, in2 = 0, in1b = 0, in1j = 0;
  double z2 = 0, errSum = 0, dev2 = 0, errB = 0, errJ = 0;
  for (int k = 0; k < reps; ++k) {
    const auto d = noisy(C, 60, 200, 0.004, 0.01, 0.7, rng);
    InitialDecayRate::Options o;
    const auto r = InitialDecayRate::estimate(d.x, d.perOrigin, d.origins, o);
    ASSERT_TRUE(r.measured) << r.message;
    const double z = (r.rate - truth) / r.rate_err;
    in1 += std::abs(z) < 1;
    in2 += std::abs(z) < 2;
    in1b += std::abs(r.rate - truth) < r.rate_err_blocking;
    in1j += std::abs(r.rate - truth) < r.rate_err_jackknife;
    errB += r.rate_err_blocking;
    errJ += r.rate_err_jackknife;
    z2 += z * z;
    errSum += r.rate_err;
    dev2 += std::pow(r.rate - truth, 2);
  }
  const double f1 = double(in1) / reps, f2 = double(in2) / reps;
  std::printf("coverage over %d replicates: |z|<1 %.1f %% (t7: 65.1), |z|<2 %.1f %% (t7: 91.4); rms deviation %.5f, "
              "mean error %.5f (relative %.2f %%)\n",
              reps, 100 * f1, 100 * f2, std::sqrt(dev2 / reps), errSum / reps, 100 * errSum / reps / truth);
  std::printf("  blocking alone: mean error %.5f, |z|<1 %.1f %%; jackknife alone: mean error %.5f, |z|<1 %.1f %%\n",
              errB / reps, 100.0 * in1b / reps, errJ / reps, 100.0 * in1j / reps);
  EXPECT_GT(f1, 0.56);
  EXPECT_LT(f1, 0.75);
  EXPECT_GT(f2, 0.85);
  EXPECT_LT(f2, 0.97);
}

TEST(InitialDecayRate, StableWhenTheLargestLagChangesByHalfOrTwice) {
  // The same per-origin data offered with n/2, n and 2n lags: the rule's window lies within
  // the shortest, so the estimate is identical; a window cut short by too few lags is
  // flagged truncated and still agrees within its error.
  const double a = 0.45, g = 1.8;
  auto C = [&](double x) { return singleExp(x, a, g) - 0.03 * x * x * std::exp(-x); };  // not a single exponential
  std::mt19937_64 rng(7);
  const auto d = noisy(C, 120, 200, 0.004, 0.01, 0.7, rng);
  auto with = [&](std::size_t n) {
    std::vector<double> x(d.x.begin(), d.x.begin() + static_cast<std::ptrdiff_t>(n));
    std::vector<double> m(d.perOrigin.begin(), d.perOrigin.begin() + static_cast<std::ptrdiff_t>(n * d.origins));
    return InitialDecayRate::estimate(x, m, d.origins, InitialDecayRate::Options{});
  };
  const auto half = with(15), one = with(30), twice = with(60);
  for (const auto* r : {&half, &one, &twice})
    std::printf("max lag %.2f: rate %.5f +- %.5f, window %.2f..%.2f%s\n", r == &half ? 0.75 : r == &one ? 1.5 : 3.0,
                r->rate, r->rate_err, r->x_lo, r->x_hi, r->truncated ? " (truncated)" : "");
  ASSERT_TRUE(half.measured && one.measured && twice.measured);
  EXPECT_FALSE(half.truncated);
  EXPECT_EQ(half.rate, one.rate);
  EXPECT_EQ(one.rate, twice.rate);
  EXPECT_EQ(half.rate_err, twice.rate_err);
  // Only 8 lags: the rule wants more; flagged, and within 1σ.
  const auto short8 = with(8);
  std::printf("max lag 0.40: rate %.5f +- %.5f, window %.2f..%.2f%s\n", short8.rate, short8.rate_err, short8.x_lo,
              short8.x_hi, short8.truncated ? " (truncated)" : "");
  EXPECT_TRUE(short8.truncated);
  EXPECT_LT(std::abs(short8.rate - one.rate), std::max(short8.rate_err, one.rate_err));
}

TEST(InitialDecayRate, BadInput) {
  EXPECT_THROW(InitialDecayRate::fitLocal({0.1, 0.2}, {0.9, 0.8}), granlc::InputError);
  EXPECT_THROW(InitialDecayRate::fitLocal({0.1, 0.2, 0.3}, {0.9, 0.8}), granlc::InputError);
  EXPECT_THROW(InitialDecayRate::fitLocal({0.1, 0.1, 0.3}, {0.9, 0.8, 0.7}), granlc::InputError);
  EXPECT_THROW(InitialDecayRate::fitLocal({0.1, 0.2, 0.3}, {0.9, NAN, 0.7}), granlc::InputError);
  EXPECT_THROW(InitialDecayRate::estimate({0.1, 0.2}, {0.9}, 1, {}), granlc::InputError);
  const auto r = InitialDecayRate::estimate({0.1, 0.2, 0.3}, {0.9, 0.8, 0.7}, 1, {});
  EXPECT_FALSE(r.measured);
  EXPECT_NE(r.message.find("too few lags"), std::string::npos) << r.message;
}
