// CalibrationTable (calibration/CalibrationTable.hpp): HDF5 round trip, linear
// interpolation in α (refused outside the table), the two-state switch in μp and φ(α, μp),
// all against hand calculations.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "calibration/CalibrationTable.hpp"
#include "core/Error.hpp"
#include "io/H5Output.hpp"
#include "solver/SolveConfig.hpp"

using namespace granlc::calibration;

namespace {
Estimate est(double v, double e) { return {v, e, v - 1.96 * e, v + 1.96 * e}; }

CalibrationTable sample() {
  CalibrationTable t;
  t.shape = "spheroid";
  const double alphas[2] = {3.0, 5.0};
  for (int i = 0; i < 2; ++i) {
    AspectRatioCalibration a;
    a.alpha = alphas[i];
    a.omega0 = est(0.2 + 0.1 * i, 0.01);
    a.omegaInf = est(0.8, 0.02);
    a.muT = est(0.1 * (i + 1), 0.01);  // 0.1, 0.2
    a.k = est(1.75, 0.1);
    const double base = static_cast<double>(i);
    a.low = {{"c0", est(-0.1 - 0.1 * base, 0.01)}, {"c2", est(0.3, 0.01)}, {"s2", est(0.0, 0.01)},
             {"cd", est(0.5, 0.05)}, {"nu", est(2.2, 0.1)}};
    a.high = {{"c0", est(-0.4, 0.01)}, {"c2", est(0.35 + 0.1 * base, 0.01)}, {"s2", est(0.05, 0.01)},
              {"cd", est(0.7, 0.05)}, {"nu", est(1.41, 0.1)}};
    t.entries.push_back(a);
  }
  t.tubeLow = {est(0.5, 0.05), est(2.2, 0.1), 6};
  t.tubeHigh = {est(0.7, 0.05), est(1.41, 0.1), 6};
  for (double mu : {0.0, 0.1, 1.0}) {
    t.phiTable.push_back({3.0, mu, 0.62 - 0.02 * mu, 0.001});
    t.phiTable.push_back({5.0, mu, 0.60 - 0.02 * mu, 0.001});
  }
  RunRecord r;
  r.path = "/some/run.h5";
  r.config_toml = "command = \"dem\"\nmu = 0.1\n";
  r.values = {{"alpha", 3.0}, {"mu", 0.1}, {"Pi", NAN}, {"Pe", 2.5}};
  t.runs.push_back(r);
  return t;
}

std::string tmpPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (name + "." + std::to_string(getpid()) + ".h5")).string();
}
}  // namespace

TEST(CalibrationTable, RoundTripThroughHdf5) {
  const auto t = sample();
  const std::string path = tmpPath("caltable");
  {
    granlc::io::H5Output out(path);
    t.write(out);
    out.commit();
  }
  const auto r = CalibrationTable::read(path);
  ASSERT_EQ(r.entries.size(), 2u);
  EXPECT_EQ(r.shape, "spheroid");
  EXPECT_DOUBLE_EQ(r.entries[1].alpha, 5.0);
  EXPECT_DOUBLE_EQ(r.entries[1].muT.value, 0.2);
  EXPECT_DOUBLE_EQ(r.entries[0].low.at("c0").value, -0.1);
  EXPECT_DOUBLE_EQ(r.entries[0].low.at("c0").hi, -0.1 + 1.96 * 0.01);
  EXPECT_DOUBLE_EQ(r.entries[1].high.at("c2").value, 0.45);
  EXPECT_DOUBLE_EQ(r.tubeHigh.nu.value, 1.41);
  EXPECT_EQ(r.tubeLow.points, 6);
  ASSERT_EQ(r.phiTable.size(), 6u);
  ASSERT_EQ(r.runs.size(), 1u);
  EXPECT_EQ(r.runs[0].path, "/some/run.h5");
  EXPECT_EQ(r.runs[0].config_toml, t.runs[0].config_toml);
  EXPECT_TRUE(std::isnan(r.runs[0].values.at("Pi")));
  EXPECT_DOUBLE_EQ(r.runs[0].values.at("Pe"), 2.5);
  std::filesystem::remove(path);
}

TEST(CalibrationTable, LinearInAlphaAndTwoStateInMu) {
  const auto t = sample();
  // α = 4: halfway. μt = 0.15, k = 1.75; at μ = 0.15, S = 1/2 exactly.
  const auto c = t.closuresAt(4.0, 0.15);
  EXPECT_NEAR(c.mu_t, 0.15, 1e-14);
  EXPECT_NEAR(c.k, 1.75, 1e-14);
  EXPECT_NEAR(c.c0_low, -0.15, 1e-14);
  EXPECT_NEAR(c.c2_high, 0.40, 1e-14);
  EXPECT_NEAR(c.c0, 0.5 * (-0.15) + 0.5 * (-0.4), 1e-12);
  EXPECT_NEAR(c.c2, 0.5 * 0.3 + 0.5 * 0.4, 1e-12);
  EXPECT_NEAR(c.nu, 0.5 * 2.2 + 0.5 * 1.41, 1e-12);
  // α = 3.5, μ = 1: μt = 0.125, S = 1/(1 + (1/0.125)^-1.75) = 1/(1 + 8^-1.75).
  const auto d = t.closuresAt(3.5, 1.0);
  const double S = 1.0 / (1.0 + std::pow(8.0, -1.75));
  const double c0lo = -0.125, c0hi = -0.4;
  std::printf("alpha 3.5, mu 1: S = %.6f, c0 = %.6f (hand %.6f)\n", S, d.c0, (1 - S) * c0lo + S * c0hi);
  EXPECT_NEAR(d.c0, (1 - S) * c0lo + S * c0hi, 1e-12);
  // μ = 0: the low values; tabulated α: exact.
  const auto e = t.closuresAt(5.0, 0.0);
  EXPECT_DOUBLE_EQ(e.c0, -0.2);
  EXPECT_DOUBLE_EQ(e.cd, 0.5);
  // φ: at tabulated μ the tabulated value, linear in α between.
  EXPECT_NEAR(t.phiAt(3.0, 0.1), 0.618, 1e-12);
  EXPECT_NEAR(t.phiAt(4.0, 1.0), 0.5 * (0.60 + 0.58), 1e-12);
  EXPECT_NEAR(t.phiAt(5.0, 100.0), 0.58, 1e-12);  // clamped beyond the largest μ
}

TEST(CalibrationTable, RefusesAlphaOutsideTheTable) {
  const auto t = sample();
  try {
    t.closuresAt(6.0, 0.1);
    FAIL() << "no error";
  } catch (const granlc::ParameterError& e) {
    std::printf("%s\n", e.what());
    EXPECT_EQ(e.name(), "alpha");
    EXPECT_NE(std::string(e.what()).find("[3, 5]"), std::string::npos);
  }
  EXPECT_THROW(t.closuresAt(2.9, 0.1), granlc::ParameterError);
  EXPECT_THROW(t.closuresAt(4.0, -1.0), granlc::ParameterError);
}

TEST(CalibrationTable, AppliesToSolveConfig) {
  const auto t = sample();
  granlc::solver::SolveConfig cfg;
  cfg.alpha = 4.0;
  cfg.mu = 0.15;
  t.apply(cfg, false);
  EXPECT_TRUE(cfg.friction_switch);
  EXPECT_FALSE(cfg.uncalibrated());
  EXPECT_NEAR(cfg.phi, t.phiAt(4.0, 0.15), 1e-15);
  EXPECT_NEAR(cfg.c0_low, -0.15, 1e-14);
  EXPECT_NEAR(cfg.mu_t, 0.15, 1e-14);
  granlc::solver::SolveConfig given;
  given.alpha = 3.0;
  given.phi = 0.55;
  t.apply(given, true);
  EXPECT_DOUBLE_EQ(given.phi, 0.55);
  granlc::solver::SolveConfig rod;
  rod.shape = "rod";
  rod.alpha = 4.0;
  EXPECT_THROW(t.apply(rod, false), granlc::ParameterError);
}

TEST(CalibrationTable, RejectsOtherFiles) {
  const std::string path = tmpPath("notcal");
  {
    granlc::io::H5Output out(path);
    out.write("/observables/S2", 0.5);
    out.commit();
  }
  try {
    CalibrationTable::read(path);
    FAIL() << "no error";
  } catch (const granlc::InputError& e) {
    std::printf("%s\n", e.what());
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
  std::filesystem::remove(path);
}
