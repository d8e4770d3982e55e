// The 2D projection g(θ_2d) against direct sampling of a Maier–Saupe distribution projected
// onto a plane containing the director, against analytic cases, and against the docs/model.md
// formula evaluated with its endpoint singularity (GSL QAWS, an independent quadrature).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Dense>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include "core/Error.hpp"
#include "solver/observe/Projection2D.hpp"

namespace {

using granlc::solver::Projection2D;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

double maierSaupe(double a, double theta) {
  const double c = std::cos(theta);
  return std::exp(a * 0.5 * (3.0 * c * c - 1.0));
}

struct SamplingCase {
  double a;        // U2 S2
  double etaDeg;   // director angle in the projection plane (x–y)
  unsigned seed;
};

// Samples u from f ∝ exp(a P2(u·n)) with n = (cos η, sin η, 0) by rejection from the
// isotropic distribution, projects onto the x–y plane (which contains n) and histograms
// the in-plane angle of the projected axis, atan2(u_y, u_x) folded into [−90°, 90°).
void checkAgainstSampling(const SamplingCase& sc) {
  const Eigen::Vector3d n(std::cos(sc.etaDeg * kDeg), std::sin(sc.etaDeg * kDeg), 0.0);
  const Eigen::Vector3d m(-n.y(), n.x(), 0.0);
  const Eigen::Vector3d k(0.0, 0.0, 1.0);
  std::mt19937_64 rng(sc.seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const int bins = 60;
  const std::size_t samples = 1000000;
  std::vector<double> counts(bins, 0.0);
  std::size_t accepted = 0;
  while (accepted < samples) {
    const double x = uni(rng);  // |u·n|, uniform for the isotropic proposal
    if (uni(rng) >= std::exp(sc.a * (0.5 * (3.0 * x * x - 1.0) - 1.0))) continue;
    const double phi = 2.0 * kPi * uni(rng);
    const double s = std::sqrt(1.0 - x * x);
    Eigen::Vector3d u = x * n + s * (std::cos(phi) * m + std::sin(phi) * k);
    if (uni(rng) < 0.5) u = -u;  // head–tail
    double ang = std::atan2(u.y(), u.x());  // in-plane angle of the projection
    if (ang >= 0.5 * kPi) ang -= kPi;
    if (ang < -0.5 * kPi) ang += kPi;
    const auto b = std::min(bins - 1, static_cast<int>((ang + 0.5 * kPi) / kPi * bins));
    counts[static_cast<std::size_t>(b)] += 1.0;
    ++accepted;
  }
  const Projection2D proj([a = sc.a](double t) { return maierSaupe(a, t); });
  std::vector<double> edges(bins + 1);
  for (int i = 0; i <= bins; ++i) edges[static_cast<std::size_t>(i)] = -0.5 * kPi + kPi * i / bins;
  const std::vector<double> g = proj.binAverages(edges, sc.etaDeg * kDeg, 10);
  double chi2 = 0.0;
  const double width = kPi / bins;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    const double p = g[i] * width;
    const double expected = p * static_cast<double>(samples);
    const double sigma = std::sqrt(expected * (1.0 - p));
    EXPECT_LT(std::abs(counts[i] - expected), 4.0 * sigma + 1.0)
        << "a " << sc.a << " eta " << sc.etaDeg << " bin " << i << " obs " << counts[i]
        << " exp " << expected;
    chi2 += (counts[i] - expected) * (counts[i] - expected) / std::max(expected, 1.0);
  }
  const double dof = bins - 1;
  const double limit = dof + 5.0 * std::sqrt(2.0 * dof);
  EXPECT_LT(chi2, limit) << "a " << sc.a << " eta " << sc.etaDeg;

  // Negative control: the same statistic rejects a plausible wrong projection (the docs/model.md
  // formula without its 1/|cos θ_2d| factor), so the comparison has power.
  std::vector<double> wrong(counts.size());
  double norm = 0.0;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    const double mid = 0.5 * (edges[i] + edges[i + 1]) - sc.etaDeg * kDeg;
    wrong[i] = std::abs(std::cos(mid)) * proj.projectedIntegral(mid);
    norm += wrong[i];
  }
  double chi2Wrong = 0.0;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    const double expected = wrong[i] / norm * static_cast<double>(samples);
    chi2Wrong += (counts[i] - expected) * (counts[i] - expected) / std::max(expected, 1.0);
  }
  EXPECT_GT(chi2Wrong, 10.0 * limit) << "a " << sc.a;
}

TEST(Projection2D, MatchesSampledMaierSaupe) {
  checkAgainstSampling({6.0, 0.0, 12345});   // n = x, plane x–y
  checkAgainstSampling({2.0, 25.0, 777});    // tilted director: the shifted version
}

TEST(Projection2D, DesignFormulaWithSingularEndpoint) {
  // (1/c) ∫₀^c t f̄(arccos t) (c − t)^{−1/2} (c + t)^{−1/2} dt via QAWS (weight (c − t)^{−½}).
  gsl_set_error_handler_off();
  const double a = 4.0;
  const Projection2D proj([a](double t) { return maierSaupe(a, t); });
  gsl_integration_workspace* ws = gsl_integration_workspace_alloc(200);
  for (const double deg : {0.0, 10.0, 37.0, 60.0, 85.0}) {
    const double c = std::cos(deg * kDeg);
    gsl_integration_qaws_table* tab = gsl_integration_qaws_table_alloc(0.0, -0.5, 0, 0);
    struct P {
      double a, c;
    } prm{a, c};
    gsl_function fn;
    fn.function = [](double t, void* p) {
      const auto& q = *static_cast<P*>(p);
      return t * maierSaupe(q.a, std::acos(t)) / std::sqrt(q.c + t);
    };
    fn.params = &prm;
    double result = 0.0, err = 0.0;
    ASSERT_EQ(gsl_integration_qaws(&fn, 0.0, c, tab, 0.0, 1e-12, 200, ws, &result, &err), GSL_SUCCESS);
    gsl_integration_qaws_table_free(tab);
    EXPECT_NEAR(proj.projectedIntegral(deg * kDeg), result / c, 1e-9 * result / c) << deg;
  }
  gsl_integration_workspace_free(ws);
}

TEST(Projection2D, AnalyticCasesAndNormalisation) {
  // Isotropic: uniform 1/π.
  const Projection2D iso([](double) { return 2.5; });
  for (const double t : {-1.5, -0.3, 0.0, 0.9, 1.5}) EXPECT_NEAR(iso.density(t), 1.0 / kPi, 1e-12);
  // f ∝ (u·n)²: g = (2/π) cos²θ_2d.
  const Projection2D quad([](double t) { return std::cos(t) * std::cos(t); });
  for (const double t : {-1.4, -0.5, 0.0, 0.4, 1.2}) {
    EXPECT_NEAR(quad.density(t), 2.0 / kPi * std::cos(t) * std::cos(t), 1e-12);
  }
  // A sharp Maier–Saupe g integrates to 1 over [−90°, 90°] (independent GL sum).
  const Projection2D sharp([](double t) { return maierSaupe(14.0, t); });
  double total = 0.0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) total += sharp.density(-0.5 * kPi + kPi * (i + 0.5) / n) * kPi / n;
  EXPECT_NEAR(total, 1.0, 1e-8);
  // Shift: periodic with period π, peak at the mean.
  EXPECT_NEAR(sharp.densityShifted(0.3, 0.3), sharp.density(0.0), 1e-13);
  EXPECT_NEAR(sharp.densityShifted(0.3 + kPi, 0.3), sharp.density(0.0), 1e-12);
  EXPECT_NEAR(sharp.densityShifted(-1.4, 0.3), sharp.density(-1.7 + kPi), 1e-12);
  const std::vector<double> perDeg = sharp.densityPerDegree({10.0}, 10.0);
  EXPECT_NEAR(perDeg[0], sharp.density(0.0) * kDeg, 1e-14);
  EXPECT_THROW(Projection2D([](double) { return 0.0; }), granlc::NumericalError);
}

}  // namespace
