// Diagnostics (calibration/Diagnostics.hpp) against hand calculations with the worked
// numbers of docs/model.md §2.1 and §4.3 (spheroids, φ = 0.6, α = 5: U2 = 14.4094, S2eq = 0.933671;
// α = 2: isotropic theory, Π undefined) and docs/model.md §2.5.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "calibration/Diagnostics.hpp"
#include "core/Error.hpp"
#include "solver/equilibrium/MaierSaupeDistribution.hpp"

using granlc::calibration::Diagnostics;
using granlc::calibration::DiagnosticsInput;

TEST(Diagnostics, PiAndPeMatchAHandCalculation) {
  DiagnosticsInput in;
  in.kernel = granlc::solver::KernelKind::SpheroidBernePechukas;  // spheroid-bp
  in.alpha = 5.0;
  in.phi = 0.6;
  in.omega_tilde = -0.3;  // |ω̃| is used
  in.dr = 0.01;
  in.S2 = 0.8;
  const auto r = Diagnostics::compute(in);
  // Hand: Pe = 0.3 / (2 * 0.01) = 15; Π = 15 / (14.4094 * 0.933671) = 1.114940.
  const double peHand = 0.3 / (2.0 * 0.01);
  const double piHand = peHand / (14.4094 * 0.933671);
  std::printf("U2 = %.6f (14.4094), S2eq = %.6f (0.933671), Pe = %.6f (hand %.6f), Pi = %.6f (hand %.6f)\n", r.U2,
              r.S2eq, r.Pe, peHand, r.Pi.value_or(NAN), piHand);
  EXPECT_NEAR(r.U2, 14.4094, 1e-4);
  EXPECT_NEAR(r.S2eq, 0.933671, 2e-6);
  EXPECT_NEAR(r.Pe, 15.0, 1e-12);
  ASSERT_TRUE(r.Pi.has_value());
  EXPECT_NEAR(*r.Pi, piHand, 1e-5 * piHand);
  EXPECT_NEAR(*r.Pi * r.U2 * r.S2eq, r.Pe, 1e-10 * r.Pe);  // Pe = Π U2 S2eq
  ASSERT_TRUE(r.relative_deviation.has_value());
  EXPECT_NEAR(*r.relative_deviation, (0.933671 - 0.8) / 0.8, 1e-5);
}

TEST(Diagnostics, PiUndefinedWhereTheoryIsIsotropic) {
  DiagnosticsInput in;
  in.alpha = 2.0;  // U2 = 2.66593 < 4.49: only the isotropic root (docs/model.md §2.1)
  in.phi = 0.6;
  in.omega_tilde = 0.5;
  in.dr = 0.02;
  in.S2 = 0.3;
  const auto r = Diagnostics::compute(in);
  std::printf("alpha = 2: U2 = %.5f (2.66593), S2eq = %g, Pi %s, Pe = %g (hand 12.5)\n", r.U2, r.S2eq,
              r.Pi ? "defined" : "undefined (null)", r.Pe);
  EXPECT_NEAR(r.U2, 2.66593, 1e-5);
  EXPECT_EQ(r.S2eq, 0.0);
  EXPECT_FALSE(r.Pi.has_value());
  EXPECT_NEAR(r.Pe, 12.5, 1e-12);
  EXPECT_FALSE(Diagnostics::ericksen(0.5, 0.02, 2.66593, 0.0).has_value());
  ASSERT_TRUE(r.relative_deviation.has_value());
  EXPECT_NEAR(*r.relative_deviation, 1.0, 1e-12);
}

TEST(Diagnostics, JensenShannonAgainstEquilibrium) {
  DiagnosticsInput in;
  in.alpha = 5.0;
  in.phi = 0.6;
  in.omega_tilde = 0.1;
  in.dr = 0.01;
  in.S2 = 0.933671;
  // The exact Maier–Saupe bin averages, built independently from the worked numbers.
  const granlc::solver::MaierSaupeDistribution ms({0, 0, 14.4094, 0, 0.889899}, {1, 0, 0.933671, 0, 0.796261});
  granlc::solver::PolarDistribution eq{granlc::solver::uniformPolarEdges(90), ms.binnedFTilde(90)};
  in.f_tilde = eq;
  const auto same = Diagnostics::compute(in);
  ASSERT_TRUE(same.sqrt_jsd_equilibrium.has_value());
  // Isotropic grains: f̃ = sin θ, far from the sharp equilibrium.
  granlc::solver::PolarDistribution iso{granlc::solver::uniformPolarEdges(90), {}};
  for (int i = 0; i < 90; ++i) {
    const double a = iso.edges[static_cast<std::size_t>(i)], b = iso.edges[static_cast<std::size_t>(i) + 1];
    iso.f_tilde.push_back((std::cos(a) - std::cos(b)) / (b - a));
  }
  in.f_tilde = iso;
  in.f_tilde_model = eq;
  const auto far = Diagnostics::compute(in);
  std::printf("sqrt JSD: equilibrium vs itself %.2e, isotropic vs equilibrium %.4f, isotropic vs model %.4f\n",
              *same.sqrt_jsd_equilibrium, *far.sqrt_jsd_equilibrium, far.sqrt_jsd_model.value_or(NAN));
  EXPECT_LT(*same.sqrt_jsd_equilibrium, 1e-4);
  EXPECT_GT(*far.sqrt_jsd_equilibrium, 0.5);
  ASSERT_TRUE(far.sqrt_jsd_model.has_value());
  EXPECT_NEAR(*far.sqrt_jsd_model, *far.sqrt_jsd_equilibrium, 1e-4);
  // The equilibrium bins against MaierSaupeDistribution::binnedFTilde of the same state.
  const granlc::solver::MaierSaupeDistribution exact({0, 0, same.U2, 0, same.U4}, {1, 0, same.S2eq, 0, same.S4eq});
  const auto ref = exact.binnedFTilde(90);
  EXPECT_NEAR(same.S4eq, 0.796261, 2e-6);
  for (std::size_t i = 0; i < 90; ++i) EXPECT_NEAR(same.f_tilde_equilibrium.f_tilde[i], ref[i], 1e-9 * (1 + ref[i]));
}

TEST(Diagnostics, BadInput) {
  DiagnosticsInput in;
  in.alpha = 5.0;
  in.dr = 0.0;
  EXPECT_THROW(Diagnostics::compute(in), granlc::ParameterError);
  in.dr = 0.01;
  in.phi = 1.2;
  EXPECT_THROW(Diagnostics::compute(in), granlc::ParameterError);
}
