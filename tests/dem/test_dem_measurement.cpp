// DEM measurements (dem/measure/OrientationStatistics, RotationStatistics, OrientationalAutocorrelation,
// SteadyWindow, DemMeasurement, RunFileReader) on synthetic trajectories with known answers.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include <Eigen/Dense>
#include <gsl/gsl_cdf.h>

#include "core/Error.hpp"
#include "core/ParameterSet.hpp"
#include "dem/measure/DemMeasurement.hpp"
#include "dem/measure/OrientationStatistics.hpp"
#include "dem/measure/OrientationalAutocorrelation.hpp"
#include "dem/measure/RotationStatistics.hpp"
#include "dem/io/RunFileReader.hpp"
#include "dem/measure/SteadyWindow.hpp"
#include "io/H5Input.hpp"
#include "io/H5Output.hpp"

using namespace granlc::dem;
using granlc::InputError;

namespace {

constexpr double kPi = std::numbers::pi;
double P2(double x) { return 0.5 * (3 * x * x - 1); }
double P4(double x) { return (35 * x * x * x * x - 30 * x * x + 3) / 8; }

// ∫_{-1}^{1} g(x) e^{U P2(x)} dx / ∫ e^{U P2(x)} dx by composite Simpson (independent of the code under test).
template <class G>
double maierSaupeAverage(double U, G g, int n = 20000) {
  double num = 0, den = 0;
  for (int i = 0; i <= n; ++i) {
    const double x = -1.0 + 2.0 * i / n;
    const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    const double f = std::exp(U * (P2(x) - 1.0));
    num += w * g(x) * f;
    den += w * f;
  }
  return num / den;
}

// Probability mass of θ = arccos|x| in [a, b] (radians) under f ∝ e^{U P2(cos θ)}.
double maierSaupeMass(double U, double a, double b) {
  // x = cos θ ∈ [cos b, cos a]; density in x ∝ e^{U P2(x)} on [0, 1] (folded).
  auto integ = [&](double lo, double hi) {
    const int n = 200;
    double s = 0;
    for (int i = 0; i <= n; ++i) {
      const double x = lo + (hi - lo) * i / n;
      const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
      s += w * std::exp(U * (P2(x) - 1.0));
    }
    return s * (hi - lo) / (3.0 * n);
  };
  static double cachedU = -1, total = 0;
  if (U != cachedU) {
    total = 0;
    for (int k = 0; k < 100; ++k) total += integ(k / 100.0, (k + 1) / 100.0);
    cachedU = U;
  }
  return integ(std::cos(b), std::cos(a)) / total;
}

// u from f ∝ exp(U P2(u·n)) by rejection on x = u·n, uniform azimuth.
Eigen::Vector3d sampleMaierSaupe(double U, const Eigen::Vector3d& n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  double x;
  do {
    x = 2.0 * uni(rng) - 1.0;
  } while (uni(rng) > std::exp(U * (P2(x) - 1.0)));
  const double phi = 2 * kPi * uni(rng);
  Eigen::Vector3d a = n.unitOrthogonal(), b = n.cross(a);
  const double s = std::sqrt(std::max(0.0, 1 - x * x));
  Eigen::Vector3d u = x * n + s * (std::cos(phi) * a + std::sin(phi) * b);
  if (uni(rng) < 0.5) u = -u;  // head–tail sign arbitrary
  return u;
}

SnapshotSeries makeSeries(std::size_t frames, std::size_t grains, double dgamma) {
  SnapshotSeries s;
  s.grains = grains;
  s.strain.resize(frames);
  for (std::size_t k = 0; k < frames; ++k) s.strain[k] = 20.0 + dgamma * static_cast<double>(k);
  s.orientation.assign(frames * grains * 3, 0.0f);
  s.omega.assign(frames * grains * 3, 0.0f);
  return s;
}

void setU(SnapshotSeries& s, std::size_t k, std::size_t i, const Eigen::Vector3d& u) {
  float* p = &s.orientation[(k * s.grains + i) * 3];
  for (int c = 0; c < 3; ++c) p[c] = static_cast<float>(u(c));
}
void setW(SnapshotSeries& s, std::size_t k, std::size_t i, const Eigen::Vector3d& w) {
  float* p = &s.omega[(k * s.grains + i) * 3];
  for (int c = 0; c < 3; ++c) p[c] = static_cast<float>(w(c));
}

Eigen::Vector3d isotropic(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  Eigen::Vector3d v(g(rng), g(rng), g(rng));
  return v.normalized();
}

struct MaierSaupeCase {
  double U = 8.0, etaDeg = 23.0;
  SnapshotSeries s;
  MaierSaupeCase() : s(makeSeries(50, 2000, 0.01)) {
    std::mt19937_64 rng(2024);
    const double e = etaDeg * kPi / 180;
    const Eigen::Vector3d n(std::cos(e), std::sin(e), 0.0);
    for (std::size_t k = 0; k < s.frames(); ++k)
      for (std::size_t i = 0; i < s.grains; ++i) setU(s, k, i, sampleMaierSaupe(U, n, rng));
  }
};

const MaierSaupeCase& maierSaupe() {
  static const MaierSaupeCase c;
  return c;
}

}  // namespace

TEST(OrientationStatistics, RecoversMaierSaupeS2S4Eta) {
  const auto& c = maierSaupe();
  const auto r = OrientationStatistics::compute(c.s);
  const double M = static_cast<double>(c.s.frames() * c.s.grains);
  const double S2 = maierSaupeAverage(c.U, P2), S4 = maierSaupeAverage(c.U, P4);
  const double varP2 = maierSaupeAverage(c.U, [](double x) { return P2(x) * P2(x); }) - S2 * S2;
  const double varP4 = maierSaupeAverage(c.U, [](double x) { return P4(x) * P4(x); }) - S4 * S4;
  const double seS2 = std::sqrt(varP2 / M), seS4 = std::sqrt(varP4 / M);
  std::printf("Maier-Saupe U = %.1f: S2 = %.5f +- %.5f (exact %.5f, sampling SE %.5f); S4 = %.5f +- %.5f (exact %.5f, SE "
              "%.5f); eta = %.3f +- %.3f deg (true %.1f); r = %.5f +- %.5f\n",
              c.U, r.order.S2, r.S2_err, S2, seS2, r.S4, r.S4_err, S4, seS4, r.order.eta_deg, r.eta_deg_err, c.etaDeg,
              r.order.r, r.r_err);
  EXPECT_LT(std::abs(r.order.S2 - S2), 4 * seS2);
  EXPECT_LT(std::abs(r.S4 - S4), 4 * seS4);
  EXPECT_LT(std::abs(r.order.eta_deg - c.etaDeg), 4 * r.eta_deg_err);
  // The block-averaged errors agree with the analytic sampling errors (independent frames).
  EXPECT_NEAR(r.S2_err / seS2, 1.0, 0.25);
  EXPECT_NEAR(r.S4_err / seS4, 1.0, 0.25);
  // Uniaxial: r is only sampling noise, O(1/√M) (finite-sample biaxiality ~ 2√(var/M)).
  EXPECT_LT(r.order.r, 10 * seS2);
  EXPECT_EQ(r.strain.size(), c.s.frames());
  EXPECT_NEAR(r.order.director.z(), 0.0, 0.01);
}

TEST(OrientationStatistics, BiaxialMixtureOfFixedDirections) {
  // Directions e_x', e_y', e_z (rotated by η = −30° in the x–y plane) with probabilities p:
  // Q has eigenvalues p_i − 1/3, so r = λ2 − λ3 = p2 − p3, S2 = 3/2 (p1 − 1/3), η = −30°.
  const double p[3] = {0.55, 0.30, 0.15};
  const double e = -30.0 * kPi / 180;
  const Eigen::Vector3d d[3] = {{std::cos(e), std::sin(e), 0}, {-std::sin(e), std::cos(e), 0}, {0, 0, 1}};
  auto s = makeSeries(40, 2000, 0.01);
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> uni(0, 1);
  for (std::size_t k = 0; k < s.frames(); ++k)
    for (std::size_t i = 0; i < s.grains; ++i) {
      const double x = uni(rng);
      const int j = x < p[0] ? 0 : (x < p[0] + p[1] ? 1 : 2);
      setU(s, k, i, uni(rng) < 0.5 ? d[j] : Eigen::Vector3d(-d[j]));
    }
  const auto r = OrientationStatistics::compute(s);
  const double M = static_cast<double>(s.frames() * s.grains);
  const double rTrue = p[1] - p[2];
  const double seR = std::sqrt((p[1] + p[2] - rTrue * rTrue) / M);
  const double seS2 = 1.5 * std::sqrt(p[0] * (1 - p[0]) / M);
  std::printf("biaxial mixture: r = %.5f +- %.5f (true %.5f, SE %.5f), S2 = %.5f (true %.5f), eta = %.3f\n", r.order.r,
              r.r_err, rTrue, seR, r.order.S2, 1.5 * (p[0] - 1.0 / 3), r.order.eta_deg);
  EXPECT_LT(std::abs(r.order.r - rTrue), 4 * seR);
  EXPECT_LT(std::abs(r.order.S2 - 1.5 * (p[0] - 1.0 / 3)), 4 * seS2);
  EXPECT_NEAR(r.order.eta_deg, -30.0, 1e-4);  // fixed directions: exact up to float rounding
  EXPECT_NEAR(r.r_err / seR, 1.0, 0.3);
}

TEST(OrientationStatistics, PolarPdfMatchesMaierSaupeChiSquare) {
  const auto& c = maierSaupe();
  const auto r = OrientationStatistics::compute(c.s);
  const double M = static_cast<double>(c.s.frames() * c.s.grains);
  ASSERT_EQ(r.f_tilde.size(), 90u);
  double mass = 0, massBar = 0;
  for (std::size_t b = 0; b < 90; ++b) {
    const double a = r.theta_edges_deg[b] * kPi / 180, e = r.theta_edges_deg[b + 1] * kPi / 180;
    mass += r.f_tilde[b] * (e - a);
    massBar += r.f_bar[b] * 4 * kPi * (std::cos(a) - std::cos(e));
  }
  EXPECT_NEAR(mass, 1.0, 1e-12);
  EXPECT_NEAR(massBar, 1.0, 1e-12);
  // χ² of the counts against the exact bin masses (bins with expectation < 5 pooled).
  double chi2 = 0, pooledO = 0, pooledE = 0;
  int dof = -1;
  for (std::size_t b = 0; b < 90; ++b) {
    const double a = r.theta_edges_deg[b] * kPi / 180, e = r.theta_edges_deg[b + 1] * kPi / 180;
    const double E = M * maierSaupeMass(c.U, a, e);
    const double O = r.f_tilde[b] * (e - a) * M;
    if (E < 5) {
      pooledO += O;
      pooledE += E;
      continue;
    }
    chi2 += (O - E) * (O - E) / E;
    ++dof;
  }
  if (pooledE > 0) {
    chi2 += (pooledO - pooledE) * (pooledO - pooledE) / std::max(pooledE, 1e-300);
    ++dof;
  }
  // The window director is estimated from the same samples: two fewer degrees of freedom.
  dof -= 2;
  const double q999 = gsl_cdf_chisq_Pinv(0.999, dof);
  std::printf("f_tilde vs exact pdf: chi2 = %.2f with %d dof (p = %.3f; 0.999 quantile %.1f)\n", chi2, dof,
              gsl_cdf_chisq_Q(chi2, dof), q999);
  EXPECT_LT(chi2, q999);
  // f̄ is the density per solid angle: at small θ it approaches e^{U P2}/(2π ∫ e^{U P2} dx).
  double Z = 0;
  for (int i = 0; i <= 20000; ++i) {
    const double x = -1.0 + i / 10000.0;
    Z += ((i == 0 || i == 20000) ? 1 : (i % 2 ? 4 : 2)) * std::exp(c.U * (P2(x) - 1.0));
  }
  Z *= (1.0 / 10000.0) / 3.0 * 2 * kPi;
  const double th = r.theta_deg[10] * kPi / 180;
  const double fbarExact = std::exp(c.U * (P2(std::cos(th)) - 1.0)) / Z;
  std::printf("f_bar(%.1f deg) = %.4f, exact %.4f\n", r.theta_deg[10], r.f_bar[10], fbarExact);
  EXPECT_NEAR(r.f_bar[10] / fbarExact, 1.0, 0.05);
}

TEST(OrientationalAutocorrelation, FreeRotationalDiffusionWithinTwoPercent) {
  const double D = 0.05;  // D̃_r: C = 1/3 + (2/3) e^{−6 D Δγ}, γ_r = 1/(6D) = 3.33
  const std::size_t frames = 1200, N = 2000, sub = 10;
  const double dg = 0.05;
  auto s = makeSeries(frames, N, dg);
  std::mt19937_64 rng(31415);
  std::normal_distribution<double> g;
  const double sd = std::sqrt(2.0 * D * dg / sub);  // per component of the rotation vector
  std::vector<Eigen::Vector3d> u(N);
  for (auto& v : u) v = isotropic(rng);
  for (std::size_t k = 0; k < frames; ++k) {
    for (std::size_t i = 0; i < N; ++i) {
      if (k > 0)
        for (std::size_t j = 0; j < sub; ++j) {
          const Eigen::Vector3d phi(sd * g(rng), sd * g(rng), sd * g(rng));
          u[i] = Eigen::AngleAxisd(phi.norm(), phi.normalized()) * u[i];
        }
      setU(s, k, i, u[i]);
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = OrientationalAutocorrelation::compute(s, AutocorrelationOptions{});
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("free diffusion D = %.4f: D_r = %.5f +- %.5f (fit's own +- %.5f), rel. error %.2f %%; A_inf = %.4f +- "
              "%.4f (1/3), gamma_r = %.4f +- %.4f (%.4f); chi2/dof = %.2f, rms = %.2e, %zu lags x %zu origins, %.3f s\n",
              D, r.dr, r.dr_err, r.dr_exp_fit_err, 100 * (r.dr / D - 1), r.A_inf, r.A_inf_err, r.gamma_r, r.gamma_r_err,
              1 / (6 * D), r.reduced_chi2, r.rms_residual, r.C.size() - 1, r.origins, secs);
  ASSERT_TRUE(r.fitted) << r.message;
  EXPECT_LT(std::abs(r.dr / D - 1), 0.02);
  EXPECT_LT(std::abs(r.dr - D), 4 * r.dr_err);
  EXPECT_NEAR(r.A_inf, 1.0 / 3, 0.02);
  EXPECT_NEAR(r.gamma_r * 6 * D, 1.0, 0.04);
  // The measured points agree with the analytic C(Δγ) within their errors.
  double chi2 = 0;
  for (std::size_t k = 1; k < r.C.size(); ++k) {
    const double exact = 1.0 / 3 + 2.0 / 3 * std::exp(-6 * D * r.dgamma[k]);
    chi2 += std::pow((r.C[k] - exact) / r.C_err[k], 2);
  }
  std::printf("C points vs analytic: chi2 = %.1f over %zu points\n", chi2, r.C.size() - 1);
  EXPECT_LT(chi2 / static_cast<double>(r.C.size() - 1), 5.0);
  EXPECT_DOUBLE_EQ(r.C[0], 1.0);
  EXPECT_NEAR(r.dgamma.back(), 0.25 * (frames - 1) * dg, dg);
}

TEST(OrientationalAutocorrelation, JackknifeErrorMatchesReplicateScatter) {
  // 16 independent small replicates: the scatter of D_r about the truth against the
  // reported (jackknife) error. The fit's own error is expected to be far too small.
  const double D = 0.05, dg = 0.05;
  const std::size_t frames = 600, N = 300, sub = 5;
  const int replicates = 16;
  std::mt19937_64 rng(4242);
  std::normal_distribution<double> g;
  const double sd = std::sqrt(2.0 * D * dg / sub);
  double z2 = 0, errSum = 0, fitErrSum = 0, dev2 = 0;
  for (int rep = 0; rep < replicates; ++rep) {
    auto s = makeSeries(frames, N, dg);
    std::vector<Eigen::Vector3d> u(N);
    for (auto& v : u) v = isotropic(rng);
    for (std::size_t k = 0; k < frames; ++k)
      for (std::size_t i = 0; i < N; ++i) {
        if (k > 0)
          for (std::size_t j = 0; j < sub; ++j) {
            const Eigen::Vector3d phi(sd * g(rng), sd * g(rng), sd * g(rng));
            u[i] = Eigen::AngleAxisd(phi.norm(), phi.normalized()) * u[i];
          }
        setU(s, k, i, u[i]);
      }
    const auto r = OrientationalAutocorrelation::compute(s, AutocorrelationOptions{});
    ASSERT_TRUE(r.fitted) << r.message;
    z2 += std::pow((r.dr - D) / r.dr_err, 2);
    dev2 += std::pow(r.dr - D, 2);
    errSum += r.dr_err;
    fitErrSum += r.dr_exp_fit_err;
  }
  const double rmsDev = std::sqrt(dev2 / replicates), meanErr = errSum / replicates;
  std::printf("D_r over %d replicates (N = %zu, %zu frames): rms deviation %.5f, mean jackknife error %.5f (ratio %.2f), "
              "mean fit error %.5f, <z^2> = %.2f\n",
              replicates, N, frames, rmsDev, meanErr, rmsDev / meanErr, fitErrSum / replicates, z2 / replicates);
  // With 16 replicates the rms deviation itself scatters by ≈ ±18 %; the jackknife over 8
  // blocks by ≈ ±25 %: accept a factor 2 either way.
  EXPECT_GT(rmsDev / meanErr, 0.5);
  EXPECT_LT(rmsDev / meanErr, 2.0);
}

TEST(OrientationalAutocorrelation, TooShortWindowIsReportedNotThrown) {
  auto s = makeSeries(8, 10, 0.1);
  std::mt19937_64 rng(1);
  for (std::size_t k = 0; k < 8; ++k)
    for (std::size_t i = 0; i < 10; ++i) setU(s, k, i, isotropic(rng));
  const auto r = OrientationalAutocorrelation::compute(s, AutocorrelationOptions{});
  EXPECT_FALSE(r.fitted);
  EXPECT_TRUE(std::isnan(r.dr));
  EXPECT_FALSE(r.message.empty());
  AutocorrelationOptions bad;
  bad.maxLagFraction = 1.5;
  EXPECT_THROW(OrientationalAutocorrelation::compute(s, bad), granlc::ParameterError);
}

// A bin whose samples all fall in a few frames, or come from a few grains, gets a NaN error,
// not the ratio estimator's (near) zero; with samples from enough grains over enough frames
// it gets a finite error, and its value is the pooled mean either way.
TEST(RotationStatistics, BinsWithSamplesInTooFewFramesHaveNoError) {
  auto s = makeSeries(100, 50, 0.01);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  const Eigen::Vector3d along(1.0, 0.0, 0.0);  // ϑ = 0: the middle bin
  const double c = std::cos(70.0 * kPi / 180.0), sn = std::sin(70.0 * kPi / 180.0);
  const Eigen::Vector3d rare(c, sn, 0.0);  // ϑ = 70°: bin 13 of 15
  std::size_t rareGrains = 4;
  auto fill = [&](std::size_t rareFrames) {
    double sum = 0.0;
    int n = 0;
    for (std::size_t k = 0; k < s.frames(); ++k)
      for (std::size_t i = 0; i < s.grains; ++i) {
        const bool r = k < rareFrames && i < rareGrains;  // grains at 70° in the first frames
        setU(s, k, i, r ? rare : along);
        const double wz = 0.1 * g(rng);
        setW(s, k, i, Eigen::Vector3d(0.0, 0.0, wz));
        if (r) {
          sum += -2.0 * static_cast<double>(static_cast<float>(wz));
          ++n;
        }
      }
    return sum / n;
  };
  const double mean1 = fill(1);
  auto r = RotationStatistics::compute(s);
  EXPECT_EQ(r.count[13], 4);
  EXPECT_NEAR(r.omega_tilde_profile[13], mean1, 1e-6);
  EXPECT_TRUE(std::isnan(r.omega_tilde_profile_err[13])) << r.omega_tilde_profile_err[13];
  EXPECT_TRUE(std::isfinite(r.omega_tilde_profile_err[7]));
  fill(RotationStatistics::kMinFramesForError - 1);
  EXPECT_TRUE(std::isnan(RotationStatistics::compute(s).omega_tilde_profile_err[13]));
  fill(40);
  r = RotationStatistics::compute(s);
  EXPECT_EQ(r.count[13], 160);
  // four grains (< kMinGrainsForError): still no error, however many frames
  EXPECT_TRUE(std::isnan(r.omega_tilde_profile_err[13])) << r.omega_tilde_profile_err[13];
  rareGrains = RotationStatistics::kMinGrainsForError;
  fill(40);
  r = RotationStatistics::compute(s);
  EXPECT_EQ(r.count[13], static_cast<std::int64_t>(40 * rareGrains));
  EXPECT_GT(r.omega_tilde_profile_err[13], 0.005);  // sd 0.2 / sqrt(200) = 0.014
  EXPECT_LT(r.omega_tilde_profile_err[13], 0.05);
}

// A bin visited in bursts whose samples scatter within each burst but average out over it —
// six grains, each for four consecutive frames, rattling between ω_z = 0.3 ± 0.5 — has an
// error no smaller than the uncorrelated sd/√n of its 24 samples. Blocking alone, from the
// level where every block holds whole bursts, gives nearly zero here (block means vanish).
TEST(RotationStatistics, BurstyBinErrorIsNotBelowTheUncorrelatedError) {
  auto s = makeSeries(128, 20, 0.01);
  const Eigen::Vector3d along(1.0, 0.0, 0.0);
  const Eigen::Vector3d rare(std::cos(70.0 * kPi / 180.0), std::sin(70.0 * kPi / 180.0), 0.0);
  std::vector<double> x;
  for (std::size_t k = 0; k < s.frames(); ++k)
    for (std::size_t i = 0; i < s.grains; ++i) {
      const bool r = i < 6 && k >= 20 * i + 4 && k < 20 * i + 8;  // grain i: frames 20i+4 .. 20i+7
      setU(s, k, i, r ? rare : along);
      const double wz = r ? 0.3 + (k % 2 ? 0.5 : -0.5) : 0.0;
      setW(s, k, i, Eigen::Vector3d(0.0, 0.0, wz));
      if (r) x.push_back(-2.0 * static_cast<double>(static_cast<float>(wz)));
    }
  const auto r = RotationStatistics::compute(s);
  ASSERT_EQ(r.count[13], 24);
  const double n = static_cast<double>(x.size());
  double m = 0.0, ss = 0.0;
  for (double v : x) m += v / n;
  for (double v : x) ss += (v - m) * (v - m);
  const double naive = std::sqrt(ss / (n - 1.0) / n);
  std::printf("bursty bin: error %.4f, uncorrelated sd/sqrt(n) %.4f\n", r.omega_tilde_profile_err[13], naive);
  EXPECT_GT(r.omega_tilde_profile_err[13], 0.8 * naive);
  EXPECT_LT(r.omega_tilde_profile_err[13], 3.0 * naive);
}

TEST(RotationStatistics, JefferyLikeProfileAndMeanRotation) {
  // ω = u × (M u) + s0 u_z u: the axis rotates with (u × u̇)_z = (1 − u_z²)(c0 + c2 cos 2ϑ)
  // (docs/model.md §2.3), the spin s0 u_z about the axis (§1.5, §4.6) adds s0 u_z² to ω_z only.
  const double beta = 24.0 / 26.0, c0 = -0.5, c2 = beta / 2, s0 = 0.8;
  Eigen::Matrix3d Mg = Eigen::Matrix3d::Zero();
  Mg(1, 0) = c0 + c2;  // m_yx
  Mg(0, 1) = c2 - c0;  // m_xy
  auto s = makeSeries(200, 1000, 0.01);
  std::mt19937_64 rng(7);
  double sumWz = 0;
  for (std::size_t k = 0; k < s.frames(); ++k)
    for (std::size_t i = 0; i < s.grains; ++i) {
      const Eigen::Vector3d u = isotropic(rng);
      const Eigen::Vector3d w = u.cross(Mg * u) + s0 * u.z() * u;
      setU(s, k, i, u);
      setW(s, k, i, w);
      sumWz += static_cast<double>(static_cast<float>(w.z()));
    }
  const auto r = RotationStatistics::compute(s);
  const double M = static_cast<double>(s.frames() * s.grains);
  std::printf("omega_tilde = %.5f +- %.5f (analytic %.5f, -2<w_z> of the samples %.5f); axis %.5f +- %.5f (analytic "
              "%.5f)\n",
              r.omega_tilde, r.omega_tilde_err, -2 * (2.0 / 3 * c0 + s0 / 3), -2 * sumWz / M, r.omega_tilde_axis,
              r.omega_tilde_axis_err, -2 * 2.0 / 3 * c0);
  EXPECT_NEAR(r.omega_tilde, -2 * sumWz / M, 1e-6);
  EXPECT_LT(std::abs(r.omega_tilde - (-2 * (2.0 / 3 * c0 + s0 / 3))), 4 * r.omega_tilde_err);
  EXPECT_LT(std::abs(r.omega_tilde_axis - (-4.0 / 3 * c0)), 4 * r.omega_tilde_axis_err);
  ASSERT_EQ(r.theta_deg.size(), 15u);
  double chi2 = 0;
  std::int64_t total = 0;
  for (std::size_t b = 0; b < 15; ++b) {
    const double a = r.theta_edges_deg[b] * kPi / 180, e = r.theta_edges_deg[b + 1] * kPi / 180;
    const double cos2 = (std::sin(2 * e) - std::sin(2 * a)) / (2 * (e - a));
    const double exact = -2 * (2.0 / 3) * (c0 + c2 * cos2);  // ⟨1 − u_z²⟩ = 2/3 at every ϑ
    const double z = (r.omega_tilde_profile[b] - exact) / r.omega_tilde_profile_err[b];
    chi2 += z * z;
    total += r.count[b];
    std::printf("  theta %6.1f: %.4f +- %.4f (exact %.4f, z = %+.2f, n = %lld)\n", r.theta_deg[b],
                r.omega_tilde_profile[b], r.omega_tilde_profile_err[b], exact, z, static_cast<long long>(r.count[b]));
    EXPECT_LT(std::abs(z), 4.0) << "bin " << b;
  }
  EXPECT_EQ(total, static_cast<std::int64_t>(M));
  EXPECT_LT(chi2, gsl_cdf_chisq_Pinv(0.999, 15));
  // Independent error check for the middle bin: sample sd / √n of the bin's samples.
  {
    const std::size_t b = 7;
    double sum = 0, sum2 = 0, n = 0;
    for (std::size_t k = 0; k < s.frames(); ++k)
      for (std::size_t i = 0; i < s.grains; ++i) {
        const float* pu = s.u(k, i);
        const float* pw = s.w(k, i);
        const double th = RotationStatistics::foldedAzimuthDeg(pu[0], pu[1]);
        if (th < r.theta_edges_deg[b] || th >= r.theta_edges_deg[b + 1]) continue;
        Eigen::Vector3d u(pu[0], pu[1], pu[2]);
        u.normalize();
        const Eigen::Vector3d w(pw[0], pw[1], pw[2]);
        const double x = -2 * (w.z() - w.dot(u) * u.z());
        sum += x;
        sum2 += x * x;
        n += 1;
      }
    const double sdv = std::sqrt((sum2 - sum * sum / n) / (n - 1));
    std::printf("  bin 7: ratio-estimator error %.5f, naive sd/sqrt(n) %.5f\n", r.omega_tilde_profile_err[b],
                sdv / std::sqrt(n));
    EXPECT_NEAR(r.omega_tilde_profile_err[b] / (sdv / std::sqrt(n)), 1.0, 0.2);
    EXPECT_NEAR(r.omega_tilde_profile[b], sum / n, 1e-9);
  }
  EXPECT_DOUBLE_EQ(RotationStatistics::foldedAzimuthDeg(-1.0, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(RotationStatistics::foldedAzimuthDeg(0.0, 1.0), -90.0);
  EXPECT_NEAR(RotationStatistics::foldedAzimuthDeg(-1.0, -1.0), 45.0, 1e-12);
}

namespace {

// A time series with an exponential approach to a plateau plus white noise.
TimeSeriesColumns approachSeries(double tau, double noise, unsigned seed, double drift = 0.0) {
  TimeSeriesColumns ts;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, noise);
  for (int i = 0; i <= 3000; ++i) {
    const double gam = 0.01 * i;
    ts["strain"].push_back(gam);
    ts["time"].push_back(gam / 0.1);
    ts["stage"].push_back(2.0);
    ts["S2"].push_back(0.8 - 0.3 * std::exp(-gam / tau) + drift * gam + g(rng));
    ts["eta_deg"].push_back(10.0 + 20.0 * std::exp(-gam / tau) + 50 * g(rng));
    ts["phi"].push_back(0.6 + 0.02 * std::exp(-gam / tau) + 0.1 * g(rng));
    ts["r"].push_back(0.05 + g(rng));
    ts["mu_eff"].push_back(0.3 + g(rng));
    ts["Pyy"].push_back(1.0 + g(rng));
    ts["coordination"].push_back(4.0 + g(rng));
  }
  return ts;
}

}  // namespace

TEST(SteadyWindow, DetectsThePlateauAfterAnExponentialApproach) {
  SteadyWindowOptions o;
  o.mode = SteadyWindowOptions::Mode::Detect;
  const auto w = SteadyWindow::find(approachSeries(2.0, 0.01, 3), o);
  std::printf("approach tau = 2, noise 0.01: %s; window [%.2f, %.2f]\n", w.message.c_str(), w.start, w.end);
  EXPECT_TRUE(w.detected);
  // The drift 0.3 e^{−γ/2} falls below the noise of a third-mean (~0.01/√300·3) near γ ≈ 12.
  EXPECT_GT(w.start, 3.0);
  EXPECT_LT(w.start, 16.0);
  EXPECT_DOUBLE_EQ(w.end, 30.0);
  // Pure noise: the whole series is a plateau.
  const auto flat = SteadyWindow::find(approachSeries(1e-9, 0.01, 4), o);
  EXPECT_TRUE(flat.detected);
  EXPECT_DOUBLE_EQ(flat.start, 0.0);
  // A steady linear drift never settles.
  const auto drift = SteadyWindow::find(approachSeries(1e-9, 0.01, 5, 0.002), o);
  std::printf("linear drift: %s\n", drift.message.c_str());
  EXPECT_FALSE(drift.detected);
  // Range mode and frame selection.
  SteadyWindowOptions r;
  r.start = 20.0;
  const auto rw = SteadyWindow::find(approachSeries(2.0, 0.01, 3), r);
  EXPECT_EQ(rw.mode, "range");
  EXPECT_DOUBLE_EQ(rw.end, 30.0);
  const auto [a, b] = SteadyWindow::frameRange({18.0, 19.0, 20.0, 21.0, 22.0}, rw);
  EXPECT_EQ(a, 2u);
  EXPECT_EQ(b, 5u);
  r.start = 40.0;
  r.end = 50.0;
  EXPECT_THROW(SteadyWindow::frameRange({18.0, 19.0}, SteadyWindow::find({}, r)), InputError);
  EXPECT_THROW(SteadyWindow::find({}, o), InputError);  // detection needs a time series
}

namespace {

// A small complete run: Maier–Saupe orientations with independent frames, Jeffery-like ω.
SnapshotSeries smallRun(std::size_t frames, std::size_t grains, unsigned seed) {
  auto s = makeSeries(frames, grains, 0.01);
  std::mt19937_64 rng(seed);
  const Eigen::Vector3d n(std::cos(0.2), std::sin(0.2), 0.0);
  for (std::size_t k = 0; k < frames; ++k)
    for (std::size_t i = 0; i < grains; ++i) {
      const Eigen::Vector3d u = sampleMaierSaupe(6.0, n, rng);
      setU(s, k, i, u);
      setW(s, k, i, Eigen::Vector3d(0.1 * u.x(), 0.0, -0.5 + 0.4 * std::cos(2 * std::atan2(u.y(), u.x()))));
    }
  return s;
}

// Element-wise equality with NaN == NaN.
bool sameValues(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!(a[i] == b[i] || (std::isnan(a[i]) && std::isnan(b[i])))) return false;
  return true;
}

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (name + "." + std::to_string(::getpid()) + ".h5")).string();
}

}  // namespace

TEST(DemMeasurement, WriterProducesEveryDocumentedDataset) {
  const auto s = smallRun(100, 300, 11);
  const auto ts = approachSeries(0.5, 0.01, 8);
  // strain 0..30 in the time series; the snapshots cover 20..20.99
  MeasurementOptions opt;
  opt.window.start = 20.0;
  const auto m = measure(s, ts, opt);
  EXPECT_EQ(m.frames(), 100u);
  const std::string path = tempPath("granlc-test-measurement");
  {
    granlc::io::H5Output out(path);
    writeMeasurement(out, m);
    out.commit();
  }
  const granlc::io::H5Input in(path);
  const char* scalars[] = {"S2", "S4", "eta_deg", "r", "phi", "mu_eff", "Pyy", "inertial_number", "coordination",
                           "omega_tilde", "omega_tilde_axis", "dr", "dr_exp", "A_inf", "gamma_r"};
  for (const char* x : scalars) {
    EXPECT_TRUE(in.isDataset(std::string("/observables/") + x)) << x;
    EXPECT_TRUE(in.isDataset(std::string("/observables/") + x + "_err")) << x;
  }
  EXPECT_DOUBLE_EQ(in.readDouble("/observables/S2"), m.orientation.order.S2);
  EXPECT_DOUBLE_EQ(in.readDouble("/observables/omega_tilde_err"), m.rotation.omega_tilde_err);
  // Time-series means over the window [20, 21] and I = γ̇/√P_yy with γ̇ = 0.1 from strain/time.
  EXPECT_NEAR(in.readDouble("/observables/phi"), 0.6, 0.01);
  EXPECT_NEAR(in.readDouble("/observables/Pyy"), 1.0, 0.01);
  EXPECT_NEAR(in.readDouble("/observables/inertial_number"), 0.1, 0.002);
  EXPECT_GT(in.readDouble("/observables/phi_err"), 0.0);
  for (const char* d : {"/distribution/theta_deg", "/distribution/f_tilde", "/distribution/f_bar"})
    EXPECT_EQ(in.dims(d), std::vector<std::size_t>{90}) << d;
  for (const char* d : {"/profile/theta_deg", "/profile/omega_tilde", "/profile/omega_tilde_err", "/profile/count"})
    EXPECT_EQ(in.dims(d), std::vector<std::size_t>{15}) << d;
  const auto ng = in.dims("/autocorrelation/dgamma");
  ASSERT_EQ(ng.size(), 1u);
  for (const char* d : {"/autocorrelation/C", "/autocorrelation/C_fit"}) EXPECT_EQ(in.dims(d), ng) << d;
  // The D̃_r estimator's name, window and error (docs/dem.md).
  const std::string ir = "/autocorrelation/initial_rate";
  EXPECT_EQ(in.attributeString(ir, "estimator"), "initial-rate");
  EXPECT_EQ(in.attributeDouble(ir, "window_start"), m.autocorrelation.initialRate.window_start);
  EXPECT_EQ(in.attributeDouble(ir, "window_end"), m.autocorrelation.initialRate.window_end);
  EXPECT_EQ(in.readDouble("/observables/dr"), m.autocorrelation.dr);
  EXPECT_EQ(in.readDouble("/observables/dr_err"), m.autocorrelation.dr_err);
  EXPECT_EQ(in.readDouble("/observables/dr_exp"), m.autocorrelation.dr_exp);
  for (const char* d : {"/dgamma", "/C", "/C_local"})
    EXPECT_EQ(in.dims(ir + d), std::vector<std::size_t>{m.autocorrelation.initialRate.points}) << d;
  const auto nt = in.dims("/transients/strain");
  EXPECT_EQ(nt, std::vector<std::size_t>{3001});
  for (const char* d : {"/transients/S2", "/transients/eta_deg", "/transients/r"}) EXPECT_EQ(in.dims(d), nt) << d;
  EXPECT_TRUE(sameValues(in.readDoubles("/profile/omega_tilde_err"), m.rotation.omega_tilde_profile_err));
  EXPECT_TRUE(sameValues(in.readDoubles("/autocorrelation/C_fit"), m.autocorrelation.C_fit));
  EXPECT_TRUE(sameValues(in.readDoubles("/distribution/f_tilde"), m.orientation.f_tilde));
  EXPECT_EQ(in.attributeString("/observables", "window_mode"), "range");
  nlohmann::json j;
  j["warnings"] = nlohmann::json::array({"earlier"});
  addToSummary(j, m);
  EXPECT_DOUBLE_EQ(j["S2"].get<double>(), m.orientation.order.S2);
  EXPECT_EQ(j["warnings"][0], "earlier");
  std::filesystem::remove(path);
}

// I = γ̇ d √(ρ/⟨P_yy⟩) from the window mean of a strongly fluctuating P_yy (uniform on
// [0.5, 1.5]: var/P² = 1/12), computed here independently from the same samples; the mean of
// the per-sample γ̇ d/√P would be larger by ≈ (3/8) var/P² ≈ 3 %.
TEST(DemMeasurement, InertialNumberFromTheMeanPressure) {
  const auto s = smallRun(100, 50, 5);
  auto ts = approachSeries(0.5, 0.01, 9);  // γ̇ = 0.1 (time = strain / 0.1)
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.5, 1.5);
  for (auto& p : ts["Pyy"]) p = u(rng);
  MeasurementOptions opt;
  opt.window.start = 20.0;
  opt.diameter = 2.0;
  const auto m = measure(s, ts, opt);
  double sum = 0.0, sumI = 0.0, sum2 = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < ts["strain"].size(); ++i) {
    const double g = ts["strain"][i];
    if (g < m.window.start || g > m.window.end) continue;
    const double p = ts["Pyy"][i];
    sum += p;
    sum2 += p * p;
    sumI += 0.1 * 2.0 / std::sqrt(p);
    ++n;
  }
  ASSERT_GT(n, 50u);
  const double meanP = sum / static_cast<double>(n);
  const double varP = sum2 / static_cast<double>(n) - meanP * meanP;
  const double expected = 0.1 * 2.0 / std::sqrt(meanP);
  EXPECT_NEAR(m.Pyy.value, meanP, 1e-12);
  EXPECT_NEAR(m.inertial_number.value, expected, 1e-12 * expected);
  // The per-sample mean is biased upwards by about (3/8) var/P² (here ≈ 3 %).
  const double perSample = sumI / static_cast<double>(n);
  EXPECT_GT(perSample / expected - 1.0, 0.5 * 0.375 * varP / (meanP * meanP));
  // δI = I δ⟨P⟩ / (2⟨P⟩), and δ⟨P⟩ is of the order of the i.i.d. value sd/√n.
  EXPECT_NEAR(m.inertial_number.error, 0.5 * expected * m.Pyy.error / m.Pyy.value, 1e-12);
  const double iid = std::sqrt(varP / static_cast<double>(n));
  EXPECT_GT(m.Pyy.error, 0.5 * iid);
  EXPECT_LT(m.Pyy.error, 2.0 * iid);
}

TEST(RunFileReader, RoundTripAndRemeasure) {
  const auto s = smallRun(60, 200, 12);
  const auto ts = approachSeries(0.5, 0.01, 9);
  const std::string path = tempPath("granlc-test-runfile");
  {
    granlc::io::H5Output out(path);
    out.attribute("/config", "command", std::string("dem"));
    out.write("/snapshots/strain", s.strain);
    out.write("/snapshots/orientation", s.orientation, {s.frames(), s.grains, 3});
    out.write("/snapshots/omega", s.omega, {s.frames(), s.grains, 3});
    for (const auto& [k, v] : ts) out.write("/timeseries/" + k, v);
    out.commit();
  }
  const auto run = RunFileReader::read(path);
  EXPECT_EQ(run.snapshots.grains, s.grains);
  EXPECT_EQ(run.snapshots.strain, s.strain);
  EXPECT_EQ(run.snapshots.orientation, s.orientation);
  EXPECT_EQ(run.snapshots.omega, s.omega);
  EXPECT_EQ(run.timeSeries, ts);
  MeasurementOptions opt;
  opt.window.start = 20.1;
  const auto a = measure(s, ts, opt), b = measure(run.snapshots, run.timeSeries, opt);
  EXPECT_EQ(a.frames(), b.frames());
  EXPECT_EQ(a.orientation.order.S2, b.orientation.order.S2);
  EXPECT_TRUE(sameValues(a.rotation.omega_tilde_profile, b.rotation.omega_tilde_profile));
  EXPECT_TRUE(sameValues(a.autocorrelation.C, b.autocorrelation.C));
  std::filesystem::remove(path);

  // A file of another command is refused, naming the file.
  {
    granlc::io::H5Output out(path);
    out.attribute("/config", "command", std::string("solve"));
    out.write("/observables/S2", 0.5);
    out.commit();
  }
  try {
    RunFileReader::read(path);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not a granlc dem run"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
  EXPECT_THROW(RunFileReader::read(path), InputError);  // missing file
}

TEST(DemMeasurement, BadInputAndMissingColumns) {
  SnapshotSeries empty;
  EXPECT_THROW(measure(empty, {}, MeasurementOptions{}), InputError);
  const auto s = smallRun(20, 50, 13);
  MeasurementOptions bad;
  bad.thetaBins = 0;
  EXPECT_THROW(measure(s, {}, bad), granlc::ParameterError);
  MeasurementOptions outside;
  outside.window.start = 100.0;
  EXPECT_THROW(measure(s, {}, outside), InputError);
  TimeSeriesColumns uneven{{"strain", {0.0, 1.0}}, {"phi", {0.5}}};
  EXPECT_THROW(measure(s, uneven, MeasurementOptions{}), InputError);
  // No time series: the orientation and rotation are measured, the rest is NaN with a warning.
  const auto m = measure(s, {}, MeasurementOptions{});
  EXPECT_TRUE(std::isnan(m.phi.value));
  EXPECT_FALSE(m.warnings.empty());
  EXPECT_TRUE(std::isfinite(m.orientation.order.S2));
}

TEST(DemMeasurement, ThousandFramesTwoThousandGrainsIsFast) {
  // 1000 frames × 2000 grains (slowly diffusing axes so the autocorrelation is meaningful).
  const std::size_t frames = 1000, N = 2000;
  auto s = makeSeries(frames, N, 0.01);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g;
  std::vector<Eigen::Vector3d> u(N);
  for (auto& v : u) v = isotropic(rng);
  for (std::size_t k = 0; k < frames; ++k)
    for (std::size_t i = 0; i < N; ++i) {
      u[i] = (u[i] + 0.03 * Eigen::Vector3d(g(rng), g(rng), g(rng))).normalized();
      setU(s, k, i, u[i]);
      setW(s, k, i, Eigen::Vector3d(0.0, 0.0, -0.5));
    }
  const auto t0 = std::chrono::steady_clock::now();
  const auto m = measure(s, {}, MeasurementOptions{});
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("measure(1000 frames x 2000 grains): %.3f s (S2 = %.4f, omega_tilde = %.4f, D_r = %.4g)\n", secs,
              m.orientation.order.S2, m.rotation.omega_tilde, m.autocorrelation.dr);
  EXPECT_LT(secs, 3.0);
  EXPECT_NEAR(m.rotation.omega_tilde, 1.0, 1e-6);
}

TEST(DemMeasurement, ConfigKeysMapToOptions) {
  MeasurementConfig c;
  granlc::ParameterSet ps("analyze");
  c.describe(ps);
  ps.set("window", "detect");
  ps.set("acf-max-lags", "32");
  ps.set("window-start", "5");
  ps.set("window-end", "15");
  ps.checkAll();
  const auto o = c.options();
  EXPECT_EQ(o.window.mode, SteadyWindowOptions::Mode::Detect);
  EXPECT_EQ(o.autocorrelation.maxLags, 32u);
  EXPECT_DOUBLE_EQ(o.window.start, 5.0);
  EXPECT_DOUBLE_EQ(o.window.end, 15.0);
  EXPECT_THROW(ps.set("acf-max-lags", "2"), granlc::ParameterError);
  EXPECT_THROW(ps.set("window", "auto"), granlc::InputError);
  c.window_end = 3.0;
  EXPECT_THROW(c.validate(), granlc::ParameterError);
  granlc::ParameterSet ps2("dem");
  MeasurementConfig d;
  d.describe(ps2, false);
  EXPECT_EQ(ps2.find("window-start"), nullptr);
  EXPECT_TRUE(std::isinf(d.options().window.end));
}
