// D̃_r from the initial decay rate of the orientational autocorrelation
// (dem/measure/OrientationalAutocorrelation, stats/InitialDecayRate; docs/rotational-diffusion.md):
// Brownian rotation simulated here with its own integrator, and the high-friction DEM run of
// tests/data/drot-a3-mu10 where the exponential fit does not converge.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "dem/measure/OrientationalAutocorrelation.hpp"
#include "dem/measure/SnapshotSeries.hpp"
#include "stats/InitialDecayRate.hpp"

using namespace granlc::dem;
using granlc::stats::InitialDecayRate;

namespace {

struct V3 {
  double x, y, z;
};
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator*(double s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 unit(V3 a) { return (1.0 / std::sqrt(dot(a, a))) * a; }

// Brownian rotation of N unit vectors with diffusivity D (per unit strain) in the potential
// V(u) = −U0 (u·ẑ)², by Euler–Maruyama in the tangent plane and renormalisation (whose
// second-order term is the Itô drift −2D u dt of the sphere): u ← (u + D F⊥ dt + √(2D dt) P⊥ ξ)/|…|,
// F = −∇V = 2 U0 (u·ẑ) ẑ. Frames every dgamma of strain, `sub` steps per frame, after a
// burn-in of `burn` frames.
SnapshotSeries brownian(std::size_t frames, std::size_t N, double D, double U0, double dgamma, int sub,
                        std::size_t burn, std::uint64_t seed) {
  SnapshotSeries s;
  s.grains = N;
  s.orientation.resize(frames * N * 3);
  s.omega.assign(frames * N * 3, 0.0f);
  for (std::size_t k = 0; k < frames; ++k) s.strain.push_back(static_cast<double>(k) * dgamma);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  const double dt = dgamma / sub, amp = std::sqrt(2 * D * dt);
  const V3 z{0, 0, 1};
  std::vector<V3> u(N);
  for (auto& v : u) v = unit({g(rng), g(rng), g(rng)});
  for (std::size_t k = 0; k < frames + burn; ++k) {
    for (std::size_t i = 0; i < N; ++i) {
      V3 v = u[i];
      for (int j = 0; j < sub; ++j) {
        const double c = dot(v, z);
        const V3 force = (2 * U0 * c) * (z + (-c) * v);  // F⊥
        V3 xi{g(rng), g(rng), g(rng)};
        xi = xi + (-dot(xi, v)) * v;  // P⊥ ξ
        v = unit(v + (D * dt) * force + amp * xi);
      }
      u[i] = v;
      if (k >= burn) {
        float* p = &s.orientation[((k - burn) * N + i) * 3];
        p[0] = static_cast<float>(v.x);
        p[1] = static_cast<float>(v.y);
        p[2] = static_cast<float>(v.z);
      }
    }
  }
  return s;
}

std::string dataDir() { return std::string(GRANLC_SOURCE_DIR) + "/tests/data/drot-a3-mu10/"; }

// The high-friction run's snapshots: every 4th grain, u quantised to int16 (README there).
SnapshotSeries realSubset() {
  SnapshotSeries s;
  std::ifstream st(dataDir() + "strain.txt");
  std::string line;
  while (std::getline(st, line))
    if (!line.empty() && line[0] != '#') s.strain.push_back(std::stod(line));
  std::ifstream bin(dataDir() + "orientation_subset.i16", std::ios::binary);
  std::vector<char> raw((std::istreambuf_iterator<char>(bin)), std::istreambuf_iterator<char>());
  const std::size_t values = raw.size() / 2;
  s.grains = values / (3 * s.strain.size());
  EXPECT_EQ(s.grains * 3 * s.strain.size(), values);
  s.orientation.resize(values);
  for (std::size_t k = 0; k < values; ++k) {
    const auto lo = static_cast<unsigned char>(raw[2 * k]), hi = static_cast<unsigned char>(raw[2 * k + 1]);
    const auto v = static_cast<std::int16_t>(static_cast<std::uint16_t>(lo | (hi << 8)));
    s.orientation[k] = static_cast<float>(v / 32767.0);
  }
  s.omega.assign(values, 0.0f);
  return s;
}

// The per-origin autocorrelation of all 600 grains: row ℓ − 1 holds origins 0 .. frames − 1 − ℓ.
std::vector<std::vector<double>> realPerOrigin(std::size_t& frames) {
  std::ifstream in(dataDir() + "oacf_per_origin.txt");
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream is(line);
    std::size_t lag = 0;
    is >> lag;
    std::vector<double> v;
    double x;
    while (is >> x) v.push_back(x);
    EXPECT_EQ(lag, rows.size() + 1);
    rows.push_back(v);
  }
  frames = rows.empty() ? 0 : rows[0].size() + 1;
  return rows;
}

AutocorrelationOptions withFraction(double f) {
  AutocorrelationOptions o;
  o.maxLagFraction = f;
  return o;
}

}  // namespace

TEST(DrotEstimator, BrownianRotationRecoversD) {
  // Free rotation (C a single exponential) and a nematic potential (C not one exponential,
  // A∞ > 1/3): the initial rate is 4 D in both.
  const double D = 0.05;
  for (double U0 : {0.0, 3.0, 8.0}) {
    const auto s = brownian(600, 600, D, U0, 0.05, 10, U0 > 0 ? 100 : 0, 99 + static_cast<std::uint64_t>(U0));
    const auto r = OrientationalAutocorrelation::compute(s, AutocorrelationOptions{});
    const auto& ir = r.initialRate;
    std::printf("Brownian D = %.3f, U0 = %.0f: D_r = %.5f +- %.5f (%.2f %%; %.1f sigma), window %.2f..%.2f (%zu lags, "
                "%zu origins), c0 %.5f; exponential fit %s: D = %.5f +- %.5f (%.2f %%), A_inf %.4f\n",
                D, U0, r.dr, r.dr_err, 100 * (r.dr / D - 1), (r.dr - D) / r.dr_err, ir.window_start, ir.window_end,
                ir.points, ir.origins, ir.intercept, r.fitted ? "converged" : "failed", r.dr_exp, r.dr_exp_err,
                100 * (r.dr_exp / D - 1), r.A_inf);
    ASSERT_TRUE(ir.measured) << ir.message;
    EXPECT_FALSE(ir.truncated);
    EXPECT_EQ(ir.lag_first, 1u);  // no ballistic regime in Brownian motion
    EXPECT_LT(std::abs(r.dr - D), 3 * r.dr_err);
    EXPECT_LT(std::abs(r.dr / D - 1), 0.03);
    EXPECT_GT(r.dr_err, 0.0);
    EXPECT_LT(r.dr_err / D, 0.03);
  }
}

TEST(DrotEstimator, HighFrictionRunIsMeasuredAndStableInTheLargestLag) {
  // tests/data/drot-a3-mu10: α = 3, μp = 10, 120 snapshots over γ 6–12 (the paper's failing
  // case): the exponential fit does not converge at the default largest lag; the initial
  // rate is measured with a finite error and changes by less than 1σ from ×0.5 to ×2 of it.
  const auto s = realSubset();
  ASSERT_EQ(s.frames(), 120u);
  ASSERT_EQ(s.grains, 150u);
  AutocorrelationResult r[3];
  const double fractions[3] = {0.125, 0.25, 0.5};
  for (int k = 0; k < 3; ++k) {
    r[k] = OrientationalAutocorrelation::compute(s, withFraction(fractions[k]));
    const auto& ir = r[k].initialRate;
    std::printf("max lag x%.1f (%.3f of the window): D_r = %.5f +- %.5f (blocking/jackknife of the rate), window "
                "%.2f..%.2f (lags %zu..%zu)%s, c0 %.4f, delay %.4f; exponential fit: %s D = %.5f +- %.5f\n",
                fractions[k] / 0.25, fractions[k], r[k].dr, r[k].dr_err, ir.window_start, ir.window_end, ir.lag_first,
                ir.lag_last, ir.truncated ? " (truncated)" : "", ir.intercept, ir.delay,
                r[k].fitted ? "converged" : ("'" + r[k].message + "'").c_str(), r[k].dr_exp, r[k].dr_exp_err);
    ASSERT_TRUE(ir.measured) << ir.message;
    EXPECT_TRUE(std::isfinite(r[k].dr_err));
    EXPECT_GT(r[k].dr_err, 0.0);
    EXPECT_LT(r[k].dr_err / r[k].dr, 0.2);
    EXPECT_GT(ir.lag_first, 1u);  // the ballistic start is skipped
  }
  EXPECT_FALSE(r[1].fitted);  // today's fit: "did not converge" at the default
  for (int k : {0, 2}) EXPECT_LT(std::abs(r[k].dr - r[1].dr), r[1].dr_err) << "max lag x" << fractions[k] / 0.25;
}

TEST(DrotEstimator, HighFrictionRunAllGrainsAgreesWithTheSubset) {
  // The per-origin C of all 600 grains of the same run through stats/InitialDecayRate with the
  // DEM's origin rule (every origin of the window; fewer than maxOrigins here).
  std::size_t frames = 0;
  const auto rows = realPerOrigin(frames);
  ASSERT_EQ(frames, 120u);
  ASSERT_EQ(rows.size(), 59u);
  std::vector<double> strain;
  {
    std::ifstream st(dataDir() + "strain.txt");
    std::string line;
    while (std::getline(st, line))
      if (!line.empty() && line[0] != '#') strain.push_back(std::stod(line));
  }
  const double spacing = (strain.back() - strain.front()) / static_cast<double>(frames - 1);
  auto estimateWith = [&](std::size_t L) {
    std::vector<double> available;
    for (std::size_t l = 1; l <= L; ++l) available.push_back(static_cast<double>(l) * spacing);
    auto data = [&](std::size_t a, std::size_t b) {
      InitialDecayRate::WindowData d;
      const std::size_t hi = b + 1, origins = frames - hi;
      d.origins = origins;
      for (std::size_t l = a + 1; l <= hi; ++l) {
        double dg = 0;
        for (std::size_t o = 0; o < origins; ++o) {
          d.perOrigin.push_back(rows[l - 1][o]);
          dg += strain[o + l] - strain[o];
        }
        d.x.push_back(dg / static_cast<double>(origins));
      }
      return d;
    };
    return InitialDecayRate::estimate(available, data, InitialDecayRate::Options{});
  };
  const auto sub = OrientationalAutocorrelation::compute(realSubset(), withFraction(0.25));
  for (std::size_t L : {14, 29, 59}) {
    const auto r = estimateWith(L);
    std::printf("all 600 grains, largest lag %zu frames: D_r = %.5f +- %.5f, window %.2f..%.2f%s; subset of 150: "
                "%.5f +- %.5f\n",
                L, r.rate / 4, r.rate_err / 4, r.x_lo, r.x_hi, r.truncated ? " (truncated)" : "", sub.dr, sub.dr_err);
    ASSERT_TRUE(r.measured) << r.message;
    EXPECT_LT(r.rate_err / r.rate, 0.1);
    EXPECT_LT(std::abs(r.rate / 4 - sub.dr), 2 * std::hypot(r.rate_err / 4, sub.dr_err));
    if (L != 29) {
      EXPECT_LT(std::abs(r.rate - estimateWith(29).rate), estimateWith(29).rate_err);
    }
  }
}

TEST(DrotEstimator, ReproducibleWhenTheStrainsChangeByRoundOff) {
  // The exponential fit's D̃_r moved by 1e-7–1e-5 relative when the snapshot strains changed by
  // 1e-15 (a flat A∞/γ_r direction); the initial rate has no flat direction (κ by a 1-D
  // search, c0 and s linear).
  const auto s = realSubset();
  auto t = s;
  for (std::size_t k = 0; k < t.strain.size(); ++k) t.strain[k] *= 1.0 + (k % 2 ? 1e-15 : -1e-15);
  for (double f : {0.125, 0.25, 0.5}) {
    const auto a = OrientationalAutocorrelation::compute(s, withFraction(f));
    const auto b = OrientationalAutocorrelation::compute(t, withFraction(f));
    std::printf("max lag fraction %.3f: D_r %.15g vs %.15g (relative %.1e); exponential fit %.15g vs %.15g\n", f, a.dr,
                b.dr, std::abs(a.dr / b.dr - 1), a.dr_exp, b.dr_exp);
    ASSERT_TRUE(a.initialRate.measured && b.initialRate.measured);
    EXPECT_EQ(a.initialRate.lag_first, b.initialRate.lag_first);
    EXPECT_EQ(a.initialRate.lag_last, b.initialRate.lag_last);
    EXPECT_LT(std::abs(a.dr / b.dr - 1), 1e-9);
    EXPECT_LT(std::abs(a.dr_err / b.dr_err - 1), 1e-6);
  }
}
