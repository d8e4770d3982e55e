// Spherical-harmonic basis and transforms: closed forms, orthonormality, round trips,
// gradient/divergence and the Laplacian's spectrum.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "solver/basis/SphericalHarmonicBasis.hpp"
#include "solver/basis/SphericalTransform.hpp"

using namespace granlc::solver;

namespace {
std::vector<double> randomCoeffs(const SphericalHarmonicBasis& b, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<double> c(b.size());
  for (auto& v : c) v = n(rng);
  return c;
}
class TransformTest : public ::testing::TestWithParam<Symmetry> {};
}  // namespace

TEST(SphericalHarmonicBasis, OrderingAndSize) {
  SphericalHarmonicBasis full(8, Symmetry::Full), refl(8, Symmetry::Reflection);
  EXPECT_EQ(full.size(), 1u + 5 + 9 + 13 + 17);
  EXPECT_EQ(refl.size(), 1u + 3 + 5 + 7 + 9);
  std::size_t k = 0;
  for (int l = 0; l <= 8; l += 2)
    for (int m = -l; m <= l; ++m) {
      EXPECT_EQ(full.index(l, m), k);
      EXPECT_EQ(full.degreeOf(k), l);
      EXPECT_EQ(full.orderOf(k), m);
      ++k;
    }
  EXPECT_FALSE(refl.contains(2, 1));
  EXPECT_TRUE(refl.contains(4, -2));
  EXPECT_THROW(SphericalHarmonicBasis(7, Symmetry::Full), std::exception);
}

TEST(SphericalHarmonicBasis, ClosedForms) {
  SphericalHarmonicBasis b(4, Symmetry::Full);
  const double pi = std::numbers::pi;
  for (auto u : {std::array<double, 3>{0.3, -0.5, 0.0}, std::array<double, 3>{0.1, 0.7, 0.4}}) {
    const double n = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    for (auto& c : u) c /= n;
    const auto y = b.evaluate(u);
    const double x = u[0], yy = u[1], z = u[2];
    EXPECT_NEAR(y[b.index(0, 0)], 1.0 / std::sqrt(4 * pi), 1e-15);
    EXPECT_NEAR(y[b.index(2, 0)], std::sqrt(5.0 / (16 * pi)) * (3 * z * z - 1), 1e-14);
    EXPECT_NEAR(y[b.index(2, 2)], std::sqrt(15.0 / (16 * pi)) * (x * x - yy * yy), 1e-14);
    EXPECT_NEAR(y[b.index(2, -2)], std::sqrt(15.0 / (4 * pi)) * x * yy, 1e-14);
    EXPECT_NEAR(y[b.index(2, 1)], std::sqrt(15.0 / (4 * pi)) * x * z, 1e-14);
    EXPECT_NEAR(y[b.index(2, -1)], std::sqrt(15.0 / (4 * pi)) * yy * z, 1e-14);
    EXPECT_NEAR(y[b.index(4, 0)], 3.0 / (16 * std::sqrt(pi)) * (35 * z * z * z * z - 30 * z * z + 3), 1e-14);
  }
}

TEST_P(TransformTest, OrthonormalOnGrid) {
  SphericalHarmonicBasis b(24, GetParam());
  SphericalTransform t(b, SphericalGrid::forDegree(2 * 24));
  std::vector<double> e(b.size(), 0.0), g(t.gridSize()), c(b.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    std::fill(e.begin(), e.end(), 0.0);
    e[i] = 1.0;
    t.synthesize(e.data(), g.data());
    t.analyze(g.data(), c.data());
    for (std::size_t k = 0; k < b.size(); ++k) worst = std::max(worst, std::abs(c[k] - (k == i ? 1.0 : 0.0)));
  }
  EXPECT_LT(worst, 1e-13);
}

TEST_P(TransformTest, RoundTripAndPointEvaluation) {
  const int L = 64;
  SphericalHarmonicBasis b(L, GetParam());
  SphericalTransform t(b, SphericalGrid::forDegree(2 * L + 4));
  auto c = randomCoeffs(b, 7);
  std::vector<double> g(t.gridSize()), back(b.size());
  t.synthesize(c.data(), g.data());
  t.analyze(g.data(), back.data());
  double err = 0.0, norm = 0.0;
  for (std::size_t k = 0; k < b.size(); ++k) {
    err = std::max(err, std::abs(back[k] - c[k]));
    norm = std::max(norm, std::abs(c[k]));
  }
  EXPECT_LT(err / norm, 1e-13);
  // Synthesised grid values equal direct evaluation of the series.
  for (int r : {0, t.rings() / 2, t.rings() - 1}) {
    for (int j : {0, 5, t.nPhi() - 1}) {
      const auto y = b.evaluate(t.grid().point(r, j));
      double v = 0.0;
      for (std::size_t k = 0; k < b.size(); ++k) v += c[k] * y[k];
      EXPECT_NEAR(g[static_cast<std::size_t>(r) * t.nPhi() + j], v, 1e-11 * norm * L);
    }
  }
}

TEST_P(TransformTest, LaplacianEigenvaluesFromGradientAndDivergence) {
  const int L = 40;
  SphericalHarmonicBasis b(L, GetParam());
  SphericalTransform t(b, SphericalGrid::forDegree(2 * L + 2));
  auto c = randomCoeffs(b, 11);
  std::vector<double> gt(t.gridSize()), gp(t.gridSize()), lap(b.size());
  t.synthesizeGradient(c.data(), gt.data(), gp.data());
  t.analyzeDivergence(gt.data(), gp.data(), lap.data());
  for (std::size_t k = 0; k < b.size(); ++k) {
    const int l = b.degreeOf(k);
    EXPECT_NEAR(lap[k], -l * (l + 1.0) * c[k], 1e-10 * l * (l + 1.0) + 1e-12) << "l=" << l;
  }
}

TEST_P(TransformTest, GradientOfKnownFunction) {
  // f = x² (= sin²θ cos²φ): ∂θ f = 2 sinθ cosθ cos²φ, (1/sinθ)∂φ f = −2 sinθ cosφ sinφ.
  SphericalHarmonicBasis b(2, GetParam());
  SphericalTransform t(b, SphericalGrid::forDegree(8));
  std::vector<double> g(t.gridSize()), c(b.size()), gt(t.gridSize()), gp(t.gridSize());
  for (int r = 0; r < t.rings(); ++r)
    for (int j = 0; j < t.nPhi(); ++j) {
      const auto u = t.grid().point(r, j);
      g[static_cast<std::size_t>(r) * t.nPhi() + j] = u[0] * u[0];
    }
  t.analyze(g.data(), c.data());
  t.synthesizeGradient(c.data(), gt.data(), gp.data());
  for (int r = 0; r < t.rings(); ++r)
    for (int j = 0; j < t.nPhi(); ++j) {
      const double s = t.grid().sinTheta(r), x = t.grid().cosTheta(r), p = t.grid().phi(j);
      const auto k = static_cast<std::size_t>(r) * t.nPhi() + j;
      EXPECT_NEAR(gt[k], 2 * s * x * std::cos(p) * std::cos(p), 1e-13);
      EXPECT_NEAR(gp[k], -2 * s * std::cos(p) * std::sin(p), 1e-13);
    }
}

TEST_P(TransformTest, IntegralOfNormalisedConstant) {
  SphericalHarmonicBasis b(8, GetParam());
  SphericalTransform t(b, SphericalGrid::forDegree(16));
  std::vector<double> g(t.gridSize(), 1.0);
  EXPECT_NEAR(t.integrate(g.data()), 4 * std::numbers::pi, 1e-13);
}

INSTANTIATE_TEST_SUITE_P(Symmetries, TransformTest,
                         ::testing::Values(Symmetry::Full, Symmetry::Reflection));
