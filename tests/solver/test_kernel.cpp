// Tests of solver/model/ExcludedVolumeKernel (docs/model.md §2.1). Reference numbers are
// independent of the implementation: the worked numbers of docs/model.md §4, closed forms, series
// derived by hand, and 40-digit mpmath quadratures (listed below with their values).
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <gsl/gsl_sf_legendre.h>

#include "core/Error.hpp"
#include "solver/model/ExcludedVolumeKernel.hpp"

using granlc::solver::ExcludedVolumeKernel;
using granlc::solver::KernelKind;

namespace {

double beta(double alpha) { return (alpha * alpha - 1.0) / (alpha * alpha + 1.0); }

// V̄(cos χ) of the Gaussian-overlap kernel, written directly.
double gaussianOverlap(double alpha, double c) {
  const double b = beta(alpha);
  return 8.0 * std::sqrt(1.0 - b * b * c * c) / std::sqrt(1.0 - b * b);
}

}  // namespace

TEST(ParsonsLee, FactorAndRange) {
  EXPECT_DOUBLE_EQ(granlc::solver::parsonsLeeFactor(0.6), 2.0625);
  EXPECT_NEAR(granlc::solver::parsonsLeeFactor(0.55), 0.55 * (1 - 0.4125) / 0.2025, 1e-15);
  for (const double bad : {0.0, 1.0, -0.1, 1.5, std::nan("")})
    EXPECT_THROW(granlc::solver::parsonsLeeFactor(bad), granlc::ParameterError) << bad;
  try {
    granlc::solver::parsonsLeeFactor(1.2);
    FAIL();
  } catch (const granlc::ParameterError& e) {
    EXPECT_EQ(e.name(), "phi");
    EXPECT_STREQ(e.what(), "phi: must be in (0, 1), got 1.2");
  }
}

TEST(KernelKind, NamesRoundTripAndUnknown) {
  for (const std::string name : {"none", "spheroid-bp", "rod-onsager", "gaussian-overlap"})
    EXPECT_EQ(granlc::solver::kernelKindName(granlc::solver::parseKernelKind(name)), name);
  EXPECT_EQ(granlc::solver::parseKernelKind("spheroid-bp"), KernelKind::SpheroidBernePechukas);
  try {
    granlc::solver::parseKernelKind("onsager");
    FAIL();
  } catch (const granlc::ParameterError& e) {
    EXPECT_EQ(e.name(), "kernel");
    EXPECT_STREQ(e.what(), "kernel: must be one of none, spheroid-bp, rod-onsager, gaussian-overlap, got onsager");
  }
}

TEST(Kernel, AlphaBelowOneIsRejected) {
  for (const KernelKind k : {KernelKind::None, KernelKind::SpheroidBernePechukas, KernelKind::RodOnsager,
                             KernelKind::GaussianOverlap}) {
    try {
      ExcludedVolumeKernel kern(k, 0.9, 8);
      FAIL();
    } catch (const granlc::ParameterError& e) {
      EXPECT_EQ(e.name(), "alpha");
    }
  }
  EXPECT_THROW(granlc::solver::brethertonBeta(0.5), granlc::ParameterError);
  EXPECT_NEAR(granlc::solver::brethertonBeta(5.0), 12.0 / 13.0, 1e-16);
}

TEST(Kernel, NoneIsZero) {
  const ExcludedVolumeKernel k(KernelKind::None, 5.0, 8);
  EXPECT_EQ(k.degree(), 0);
  for (int l = 0; l <= 8; ++l) EXPECT_EQ(k.B(l), 0.0);
  for (const double u : k.stericStrengths(0.6)) EXPECT_EQ(u, 0.0);
}

// docs/model.md §2.1 worked numbers (derived in §4.1, §4.3) (spheroids, φ = 0.6, F = 2.0625).
TEST(Kernel, BernePechukasWorkedNumbers) {
  const ExcludedVolumeKernel k(KernelKind::SpheroidBernePechukas, 5.0, 2);
  EXPECT_NEAR(k.B(2), -6.98636, 5e-6);
  EXPECT_NEAR(k.B(4), -0.431466, 5e-7);
  EXPECT_EQ(k.B(1), 0.0);
  EXPECT_EQ(k.B(6), 0.0);
  EXPECT_EQ(k.degree(), 4);
  const std::vector<double> U = k.stericStrengths(0.6);
  ASSERT_GE(U.size(), 5u);
  EXPECT_NEAR(U[2], 14.4094, 5e-5);
  EXPECT_NEAR(U[4], 0.889899, 5e-7);
  const ExcludedVolumeKernel k2(KernelKind::SpheroidBernePechukas, 2.0, 4);
  EXPECT_NEAR(k2.stericStrengths(0.6)[2], 2.66593, 5e-6);
  // Spheres: no anisotropic excluded volume.
  const ExcludedVolumeKernel k1(KernelKind::SpheroidBernePechukas, 1.0, 4);
  EXPECT_EQ(k1.B(2), 0.0);
  EXPECT_EQ(k1.B(4), 0.0);
}

TEST(Kernel, RodOnsager) {
  // The paper's formulas evaluated independently (Python, double): α = 5.
  const ExcludedVolumeKernel k(KernelKind::RodOnsager, 5.0, 4);
  EXPECT_NEAR(k.B(2), -4.215955091403287, 1e-13);
  EXPECT_NEAR(k.B(4), -1.9909497875066777, 1e-13);
  EXPECT_EQ(k.degree(), 4);
}

// Isotropic average ⟨V̄⟩ = B_0 = 4 + 4 asin(β)/(β√(1−β²)) (closed form of ∫_0^1 V̄ dx).
TEST(GaussianOverlap, IsotropicAverageClosedForm) {
  for (const double alpha : {1.01, 1.5, 2.0, 3.0, 5.0, 20.0, 1000.0}) {
    const ExcludedVolumeKernel k(KernelKind::GaussianOverlap, alpha, 16);
    const double b = beta(alpha);
    const double root = 2.0 * alpha / (alpha * alpha + 1.0);  // √(1−β²)
    const double expected = 4.0 + 4.0 * std::asin(b) / (b * root);
    EXPECT_NEAR(k.B(0), expected, 1e-13 * expected) << alpha;
  }
}

TEST(GaussianOverlap, SpheresAreExact) {
  const ExcludedVolumeKernel k(KernelKind::GaussianOverlap, 1.0, 64);
  EXPECT_EQ(k.B(0), 8.0);
  for (int l = 1; l <= 64; ++l) EXPECT_EQ(k.B(l), 0.0) << l;
  // Nearly spheres: B_k = O(β^k).
  const ExcludedVolumeKernel kn(KernelKind::GaussianOverlap, 1.0 + 1e-9, 64);
  EXPECT_NEAR(kn.B(0), 8.0, 1e-13);
  for (int l = 2; l <= 64; l += 2) EXPECT_NEAR(kn.B(l), 0.0, 1e-13) << l;
}

// The Legendre series reconstructs V̄(cos χ) at random χ.
TEST(GaussianOverlap, SeriesReconstructsKernel) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> chi(0.0, std::numbers::pi);
  for (const double alpha : {1.5, 3.0, 5.0}) {
    const int lmax = 160;
    const ExcludedVolumeKernel k(KernelKind::GaussianOverlap, alpha, lmax);
    for (int trial = 0; trial < 40; ++trial) {
      const double c = std::cos(chi(rng));
      double sum = 0.0;
      for (int l = 0; l <= lmax; l += 2) sum += k.B(l) * gsl_sf_legendre_Pl(l, c);
      EXPECT_NEAR(sum, gaussianOverlap(alpha, c), 1e-10) << "alpha " << alpha << " cos " << c;
    }
    for (int l = 1; l <= lmax; l += 2) EXPECT_EQ(k.B(l), 0.0);
  }
}

// 40-digit mpmath quadratures of (2k+1) ∫_0^1 V̄ P_k dx (composite Gauss–Legendre, dps 40).
TEST(GaussianOverlap, HighPrecisionReferences) {
  struct Ref {
    double alpha;
    int k;
    double value;
  };
  const Ref refs[] = {
      {5.0, 0, 17.249658666605188821},   {5.0, 2, -7.7700800694260331106},
      {5.0, 4, -1.0739808945105651337},  {5.0, 64, -1.1813282729720997021e-12},
      {5.0, 100, -3.4194308819867212561e-19}, {5.0, 300, -2.7135438296481911009e-43},
      {20.0, 2, -38.507037099750704082}, {20.0, 300, -4.7888902630043808775e-15},
      {3.0, 40, -2.9770295399543712578e-13}, {1.5, 2, -0.44180402281883932344},
      {100.0, 200, -0.0018080402259294721652},
  };
  for (const double alpha : {1.5, 3.0, 5.0, 20.0, 100.0}) {
    const ExcludedVolumeKernel k(KernelKind::GaussianOverlap, alpha, 320);
    for (const Ref& r : refs) {
      if (r.alpha == alpha) {
        EXPECT_NEAR(k.B(r.k), r.value, 1e-14 * std::max(1.0, std::fabs(k.B(0)) / 8.0)) << alpha << " " << r.k;
      }
    }
  }
  // docs/model.md §2.1: exact projection at α = 5 gives B2 ≈ −7.77, B4 ≈ −1.07.
  const ExcludedVolumeKernel k5(KernelKind::GaussianOverlap, 5.0, 8);
  EXPECT_NEAR(k5.B(2), -7.77, 0.005);
  EXPECT_NEAR(k5.B(4), -1.07, 0.005);
}

// The Berne–Pechukas coefficients are the Taylor truncation of the projection. From
// √(1−y) = 1 − y/2 − y²/8 − y³/16 − ... and x⁶ = ... + (10/21) P2 + (24/77) P4 + ...:
//   B2 = −(8/3) β²/√(1−β²) (1 + 3β²/14 + 5β⁴/56 + O(β⁶)),
//   B4 = −(8/35) β⁴/√(1−β²) (1 + 15β²/22 + O(β⁴)).
// So B2/B2_BP − 1 = (5/56) β⁴ + O(β⁶) and B4/B4_BP − 1 = (15/22) β² + O(β⁴).
// (At α = 5 they differ by 10 % and 150 %: no agreement test there, docs/model.md §2.1.)
TEST(GaussianOverlap, TaylorLimitIsBernePechukas) {
  for (const double alpha : {1.02, 1.05}) {
    const ExcludedVolumeKernel go(KernelKind::GaussianOverlap, alpha, 8);
    const ExcludedVolumeKernel bp(KernelKind::SpheroidBernePechukas, alpha, 8);
    const double b = beta(alpha);
    const double c2 = (go.B(2) / bp.B(2) - 1.0) / std::pow(b, 4);
    const double c4 = (go.B(4) / bp.B(4) - 1.0) / (b * b);
    // Next-order corrections are O(β²) relative: < 2e-3 here.
    EXPECT_NEAR(c2, 5.0 / 56.0, 2e-3 * 5.0 / 56.0) << alpha;
    EXPECT_NEAR(c4, 15.0 / 22.0, 3e-3 * 15.0 / 22.0) << alpha;
  }
}

TEST(Kernel, StericStrengthsSignAndSize) {
  const ExcludedVolumeKernel go(KernelKind::GaussianOverlap, 3.0, 32);
  const std::vector<double> U = go.stericStrengths(0.6);
  ASSERT_EQ(U.size(), 33u);
  for (int l = 2; l <= 32; l += 2) EXPECT_DOUBLE_EQ(U[static_cast<std::size_t>(l)], -2.0625 * go.B(l));
  EXPECT_GT(U[2], 0.0);
  EXPECT_THROW(go.stericStrengths(1.0), granlc::ParameterError);
}
