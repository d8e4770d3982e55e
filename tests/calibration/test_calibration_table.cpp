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
    for (int k = 0; k < 36; ++k) a.driveCovariance.push_back(1e-4 * (k % 7 == 0 ? 2.0 : 0.1) + i * 1e-6 * k);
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
  EXPECT_EQ(r.entries[0].driveCovariance, t.entries[0].driveCovariance);
  EXPECT_EQ(r.entries[1].driveCovariance, t.entries[1].driveCovariance);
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

// The table the README's main command uses (data/README.md) is part of the checkout (it
// once was not: *.h5 was ignored) and is what the issue asks of it: spheroids, >= 5 friction
// values per aspect ratio in its phi table, the runs it came from recorded, and closures at
// the main command's point (alpha 3, mu_p 0.01).
TEST(CalibrationTable, ShippedTableIsCompleteAndReadable) {
  const std::string path = std::string(GRANLC_SOURCE_DIR) + "/data/calibration-spheroids.h5";
  ASSERT_TRUE(std::filesystem::exists(path)) << path << " missing from the checkout";
  const CalibrationTable t = CalibrationTable::read(path);
  EXPECT_EQ(t.shape, "spheroid");
  ASSERT_GE(t.entries.size(), 3u);
  for (const AspectRatioCalibration& a : t.entries) {
    std::size_t mus = 0;
    for (const auto& row : t.phiTable) mus += std::abs(row.alpha - a.alpha) < 1e-12 ? 1u : 0u;
    EXPECT_GE(mus, 5u) << "alpha " << a.alpha;
  }
  EXPECT_EQ(t.runs.size(), t.phiTable.size());
  for (const RunRecord& r : t.runs) EXPECT_FALSE(r.path.empty());
  EXPECT_LE(t.alphaMin(), 3.0);
  EXPECT_GE(t.alphaMax(), 3.0);
  granlc::solver::SolveConfig cfg;
  cfg.alpha = 3.0;
  cfg.mu = 0.01;
  t.apply(cfg, false);
  EXPECT_FALSE(cfg.uncalibrated());
  EXPECT_GT(cfg.phi, 0.5);
  EXPECT_LT(cfg.phi, 0.75);
}

// ---- `granlc calibrate` end to end, on synthetic DEM run files --------------------------

#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "calibration/DriveFit.hpp"
#include "calibration/RunSummary.hpp"
#include "solver/SmoluchowskiSolver.hpp"
#include "solver/model/TwoStateSwitch.hpp"
#include "tests/support/CliHarness.hpp"
#include "tests/support/FakeRun.hpp"

using granlc::testsupport::CliRun;
using granlc::testsupport::slurp;
using granlc::testsupport::contains;
using granlc::testsupport::FakeRun;
using granlc::testsupport::writeFakeRun;

namespace {
namespace fs = std::filesystem;

class CalibrateCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "granlc-calibrate-XXXXXX").string();
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  CliRun run(const std::string& cmd, const std::string& args) {
    const std::string line = "cd '" + dir_.string() + "' && '" GRANLC_BINARY "' " + cmd + " " + args +
                             " >stdout.txt 2>stderr.txt";
    const int status = std::system(line.c_str());
    CliRun r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(dir_ / "stdout.txt");
    r.err = slurp(dir_ / "stderr.txt");
    return r;
  }
  // Friction values and the switch that generates the drive coefficients.
  std::vector<std::string> makeSeries(const std::vector<double>& mus, const std::string& prefix = "run",
                                      const std::string& shape = "sphere") {
    return granlc::testsupport::fakeSeries(dir_, mus, prefix, shape);
  }
  static std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += x + " ";
    return s;
  }
  fs::path dir_;
};
}  // namespace

TEST_F(CalibrateCliTest, CalibratesSyntheticRunsAndSolveUsesTheTable) {
  const std::vector<double> mus{0.0, 0.01, 0.05, 0.2, 1.0, 10.0};
  const auto files = makeSeries(mus);
  const CliRun r = run("calibrate", join(files) + "--kernel none --L 24 --compare-model false --out cal.h5 --json");
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  std::printf("%s", r.err.c_str());
  const auto t = CalibrationTable::read((dir_ / "cal.h5").string());
  ASSERT_EQ(t.entries.size(), 1u);
  EXPECT_EQ(t.shape, "sphere");
  ASSERT_EQ(t.runs.size(), mus.size());
  // Each run's drive coefficients come back (noise-free profiles: within 3 errors).
  const granlc::solver::TwoStateSwitch sw{0.1, 1.75};
  for (const auto& rec : t.runs) {
    const double mu = rec.values.at("mu");
    const double c0 = sw.interpolate(-0.30, -0.20, mu), c2 = sw.interpolate(0.40, 0.30, mu);
    EXPECT_LT(std::abs(rec.values.at("c0") - c0), 3 * rec.values.at("c0_err") + 1e-6) << rec.path;
    EXPECT_LT(std::abs(rec.values.at("c2") - c2), 3 * rec.values.at("c2_err") + 1e-6) << rec.path;
    EXPECT_TRUE(rec.values.count("Pe"));
  }
  std::printf("c0 low %.4f high %.4f (generated with S(mu; 0.1, 1.75): -0.30, -0.20); mu_t = %.4g, k = %.3f\n",
              t.entries[0].low.at("c0").value, t.entries[0].high.at("c0").value, t.entries[0].muT.value,
              t.entries[0].k.value);
  // solve --calibration: closures from the table, phi from the table, provenance recorded.
  const CliRun s = run("solve", "--calibration cal.h5 --alpha 1 --mu 0.2 --kernel none --L 24 --tail-tol 1e-3 --json --out s.h5");
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_FALSE(contains(s.err, "uncalibrated")) << s.err;
  const nlohmann::json j = nlohmann::json::parse(s.out.substr(0, s.out.find('\n')));
  EXPECT_EQ(j.at("closures"), "calibrated");
  EXPECT_EQ(j.at("calibration").get<std::string>(), "cal.h5");
  const CliRun bad = run("solve", "--calibration cal.h5 --alpha 2 --mu 0.2 --out s2.h5");
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(contains(bad.err, "alpha")) << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "s2.h5"));
}

// --start-jitter (robustness studies, docs/calibration.md): on well-conditioned synthetic
// runs the drive fits do not depend on their start — every run's coefficients agree with
// the unjittered fit within its standard error — and the joint drive covariance is stored
// (6 x 6, symmetric, positive diagonal equal to the squared errors of the low/high values).
// Out of range: exit 2 naming the parameter.
TEST_F(CalibrateCliTest, WarnsAboutRunsWhoseDrIsTheExponentialFit) {
  // A run file written before the initial-rate D_r (docs/rotational-diffusion.md) has
  // /autocorrelation without initial_rate: its dr is the exponential fit's; calibrate uses it
  // and names the file in a warning. Runs with the estimator's record, or without any
  // /autocorrelation (synthetic), give none.
  const std::vector<double> mus{0.0, 0.01, 0.05, 0.2, 1.0, 10.0};
  const auto files = makeSeries(mus);
  const granlc::solver::TwoStateSwitch sw{0.1, 1.75};
  for (std::size_t i : {2u, 4u}) {
    granlc::testsupport::FakeRun f;
    f.mu = mus[i];
    f.c = {sw.interpolate(-0.30, -0.20, mus[i]), sw.interpolate(0.40, 0.30, mus[i]), 0.05};
    f.dr = sw.interpolate(0.05, 0.03, mus[i]);
    f.drEstimator = i == 2 ? "exponential-fit" : "initial-rate";
    fs::remove(dir_ / files[i]);
    granlc::testsupport::writeFakeRun(dir_ / files[i], f);
  }
  const CliRun r = run("calibrate", join(files) + "--kernel none --L 24 --compare-model false --out cal.h5");
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  EXPECT_TRUE(contains(r.err, "run2.h5: its dr is the exponential fit's")) << r.err;
  for (const char* other : {"run0.h5: its dr", "run4.h5: its dr", "run5.h5: its dr"})
    EXPECT_FALSE(contains(r.err, other)) << r.err;
}

TEST_F(CalibrateCliTest, StartJitterLeavesWellConditionedFitsAndStoresTheDriveCovariance) {
  const auto files = makeSeries({0.0, 0.01, 0.05, 0.2, 1.0, 10.0});
  ASSERT_EQ(run("calibrate", join(files) + "--kernel none --L 24 --compare-model false --out a.h5").code, 0);
  const CliRun r = run("calibrate", join(files) + "--kernel none --L 24 --compare-model false --start-jitter 0.02 "
                                                   "--start-seed 7 --out b.h5");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto a = CalibrationTable::read((dir_ / "a.h5").string());
  const auto b = CalibrationTable::read((dir_ / "b.h5").string());
  ASSERT_EQ(a.runs.size(), b.runs.size());
  for (std::size_t i = 0; i < a.runs.size(); ++i)
    for (const std::string c : {"c0", "c2", "s2"})
      EXPECT_LT(std::abs(a.runs[i].values.at(c) - b.runs[i].values.at(c)), a.runs[i].values.at(c + "_err"))
          << a.runs[i].path << " " << c;
  const auto& cov = a.entries.at(0).driveCovariance;
  ASSERT_EQ(cov.size(), 36u);
  const char* names[6] = {"c0", "c2", "s2", "c0", "c2", "s2"};
  for (int r6 = 0; r6 < 6; ++r6) {
    for (int c6 = 0; c6 < 6; ++c6) EXPECT_NEAR(cov[6 * r6 + c6], cov[6 * c6 + r6], 1e-12 * std::abs(cov[6 * r6 + r6]));
    const double err = r6 < 3 ? a.entries[0].low.at(names[r6]).error : a.entries[0].high.at(names[r6]).error;
    EXPECT_NEAR(cov[6 * r6 + r6], err * err, 1e-9 * err * err);
  }
  const CliRun bad = run("calibrate", join(files) + "--start-jitter 2 --out c.h5");
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(contains(bad.err, "start-jitter")) << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "c.h5"));
}

TEST_F(CalibrateCliTest, RejectsAFileThatIsNotADemRun) {
  auto files = makeSeries({0.0, 0.01, 0.05, 0.2, 1.0});
  {
    granlc::io::H5Output out((dir_ / "solve.h5").string());
    out.attribute("/config", "command", std::string("solve"));
    out.commit();
  }
  std::ofstream(dir_ / "text.h5") << "not hdf5\n";
  for (const std::string bad : {"solve.h5", "text.h5"}) {
    const CliRun r = run("calibrate", join(files) + bad + " --kernel none --L 24 --out cal.h5");
    std::printf("%s: exit %d: %s", bad.c_str(), r.code, r.err.c_str());
    EXPECT_EQ(r.code, 2);
    EXPECT_TRUE(contains(r.err, bad)) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "cal.h5"));
  }
}

TEST_F(CalibrateCliTest, RejectsMismatchedShapes) {
  auto files = makeSeries({0.0, 0.01, 0.05, 0.2, 1.0});
  const auto rods = makeSeries({0.1}, "rod", "rod");
  const CliRun r = run("calibrate", join(files) + join(rods) + "--kernel none --L 24 --out cal.h5");
  std::printf("exit %d: %s", r.code, r.err.c_str());
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "shape")) << r.err;
  EXPECT_TRUE(contains(r.err, "rod0.h5")) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "cal.h5"));
}

TEST_F(CalibrateCliTest, RejectsTooFewFrictionValues) {
  auto files = makeSeries({0.0, 0.01, 0.2, 1.0});
  const CliRun r = run("calibrate", join(files) + "--kernel none --L 24 --out cal.h5");
  std::printf("exit %d: %s", r.code, r.err.c_str());
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "mu")) << r.err;
  EXPECT_TRUE(contains(r.err, "at least 5")) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "cal.h5"));
}

// --drive-states: on synthetic runs whose drives are all identified by their own profiles,
// the default (anchored) keeps the switch fit of the per-run coefficients, so it equals
// --drive-states switch exactly; an unknown method is exit 2 naming the parameter.
TEST_F(CalibrateCliTest, AnchoredDriveStatesEqualTheSwitchFitWhenEveryDriveIsIdentified) {
  const auto files = makeSeries({0.0, 0.01, 0.05, 0.2, 1.0, 10.0});
  const CliRun a = run("calibrate", join(files) + "--kernel none --L 24 --compare-model false --out a.h5");
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_TRUE(contains(a.out, "every run's drive is identified")) << a.out;
  ASSERT_EQ(run("calibrate", join(files) + "--kernel none --L 24 --compare-model false --drive-states switch "
                                          "--out b.h5").code, 0);
  const auto ta = CalibrationTable::read((dir_ / "a.h5").string());
  const auto tb = CalibrationTable::read((dir_ / "b.h5").string());
  for (const std::string c : {"c0", "c2", "s2"}) {
    EXPECT_EQ(ta.entries.at(0).low.at(c).value, tb.entries.at(0).low.at(c).value) << c;
    EXPECT_EQ(ta.entries.at(0).high.at(c).value, tb.entries.at(0).high.at(c).value) << c;
  }
  const CliRun bad = run("calibrate", join(files) + "--drive-states mixed --out c.h5");
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(contains(bad.err, "drive-states")) << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "c.h5"));
}
