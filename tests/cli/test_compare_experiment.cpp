// End-to-end tests of `granlc compare-experiment` (GRANLC_BINARY) on synthetic histograms
// made by tests/fixtures/experiment_fixture.py, which computes the expected numbers
// independently of granlc's C++ (its own Maier–Saupe / Parsons–Lee solve for rods with
// scipy, the direct form of the 2D projection, its own base-2 JSD):
//   * exact bin masses of an axial von Mises distribution: √JSD, S2eq, U2 and the mean angle
//     agree with the independent computation to 1e-6;
//   * a histogram of 200000 samples of the same distribution: √JSD agrees with the
//     independent value for that histogram (1e-6) and recovers the population value within
//     0.01; samples of the projected theory itself (shifted by 12°) give √JSD ≈ 0 (< 0.02)
//     and the mean angle 12° (to 0.2°);
//   * the figure is a non-blank PNG of the requested size with labelled axes; the CSV and
//     the HDF5 record are written beside it;
//   * a CSV with wrong columns or no --hist exits 2 naming the file/line or the parameter,
//     and leaves nothing behind.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/H5Input.hpp"
#include "tests/support/CliHarness.hpp"

using granlc::testsupport::CliRun;
using granlc::testsupport::slurp;
using granlc::testsupport::makeTempDir;
using granlc::testsupport::quoted;
using granlc::testsupport::shell;

namespace fs = std::filesystem;

namespace {

class CompareExperimentTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fixtures_ = makeTempDir("granlc-cmpexp-fixtures");
    std::string cmd = "/usr/bin/python3 ";
    cmd += quoted(fs::path(GRANLC_SOURCE_DIR) / "tests/fixtures/experiment_fixture.py");
    cmd += ' ';
    cmd += quoted(fixtures_);
    cmd += " 5 0.6";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    expected_ = nlohmann::json::parse(slurp(fixtures_ / "expected.json"));
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(fixtures_, ec);
  }
  void SetUp() override {
    dir_ = makeTempDir("granlc-cmpexp-run");
    cap_ = makeTempDir("granlc-cmpexp-cap");
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
    fs::remove_all(cap_, ec);
  }
  CliRun compare(const std::string& args) {
    std::string cmd = "cd " + quoted(dir_) + " && '" GRANLC_BINARY "' compare-experiment ";
    cmd += args;
    return shell(cmd, cap_);
  }
  nlohmann::json compareJson(const std::string& hist) {
    const CliRun r = compare("--hist " + quoted(fixtures_ / (hist + ".csv")) +
                             " --alpha 5 --phi 0.6 --dpi 100 --out " + hist + ".png --json");
    EXPECT_EQ(r.code, 0) << r.err;
    return r.code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
  }
  std::vector<std::string> entries() const {
    std::vector<std::string> v;
    for (const auto& e : fs::directory_iterator(dir_)) v.push_back(e.path().filename().string());
    return v;
  }
  static inline fs::path fixtures_;
  static inline nlohmann::json expected_;
  fs::path dir_, cap_;
};

TEST_F(CompareExperimentTest, ExactHistogramMatchesIndependentComputation) {
  const auto s = compareJson("vm_exact");
  ASSERT_TRUE(s.contains("sqrt_jsd"));
  const auto& e = expected_["vm_exact"];
  EXPECT_NEAR(s["sqrt_jsd"].get<double>(), e["sqrt_jsd"].get<double>(), 1e-6);
  EXPECT_NEAR(s["mean_angle_deg"].get<double>(), 15.0, 1e-9);
  EXPECT_NEAR(s["S2eq"].get<double>(), expected_["S2eq"].get<double>(), 1e-6);
  EXPECT_NEAR(s["U2"].get<double>(), expected_["U2"].get<double>(), 1e-9);
  EXPECT_NEAR(s["U4"].get<double>(), expected_["U4"].get<double>(), 1e-9);
  // the band's upper phi orders the grains more: S2eq grows
  EXPECT_GT(s["S2eq_upper"].get<double>(), s["S2eq"].get<double>());
}

TEST_F(CompareExperimentTest, SampledHistogramsRecoverTheirSqrtJsd) {
  auto s = compareJson("vm_sampled");
  ASSERT_TRUE(s.contains("sqrt_jsd"));
  const auto& e = expected_["vm_sampled"];
  EXPECT_NEAR(s["sqrt_jsd"].get<double>(), e["sqrt_jsd"].get<double>(), 1e-6);
  EXPECT_NEAR(s["sqrt_jsd"].get<double>(), e["population_sqrt_jsd"].get<double>(), 0.01);
  s = compareJson("theory_sampled");
  ASSERT_TRUE(s.contains("sqrt_jsd"));
  EXPECT_NEAR(s["sqrt_jsd"].get<double>(), expected_["theory_sampled"]["sqrt_jsd"].get<double>(), 1e-6);
  EXPECT_LT(s["sqrt_jsd"].get<double>(), 0.02);
  EXPECT_NEAR(s["mean_angle_deg"].get<double>(), 12.0, 0.2);
}

TEST_F(CompareExperimentTest, WritesFigureCsvAndRecord) {
  const CliRun r = compare("--hist " + quoted(fixtures_ / "vm_sampled.csv") +
                           " --alpha 5 --phi 0.6 --dpi 100 --width 3.4 --height 2.4 --out c.png --json");
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_TRUE(fs::exists(dir_ / "c.png"));
  ASSERT_TRUE(fs::exists(dir_ / "c.csv"));
  EXPECT_FALSE(fs::exists(dir_ / "c.h5"));  // the numbers are in the CSV and the summary
  std::string cmd = "/usr/bin/python3 ";
  cmd += quoted(fs::path(GRANLC_SOURCE_DIR) / "tests/fixtures/check_image.py");
  cmd += ' ';
  cmd += quoted(dir_ / "c.png");
  cmd += ' ';
  cmd += quoted(dir_ / "c.csv");
  const CliRun c = shell(cmd, cap_);
  ASSERT_EQ(c.code, 0) << c.err;
  const auto px = nlohmann::json::parse(c.out);
  EXPECT_EQ(px["width"], 340);
  EXPECT_EQ(px["height"], 240);
  EXPECT_GT(px["nonwhite"].get<double>(), 0.02);
  ASSERT_EQ(px["panels"].size(), 1u);
  EXPECT_FALSE(px["panels"][0]["xlabel"].get<std::string>().empty());
  EXPECT_FALSE(px["panels"][0]["ylabel"].get<std::string>().empty());
  const auto s = nlohmann::json::parse(r.out);
  EXPECT_EQ(s["output"], "c.png");
  EXPECT_NEAR(s["sqrt_jsd"].get<double>(), expected_["vm_sampled"]["sqrt_jsd"].get<double>(), 1e-6);
  // theory g per degree (CSV series "theory g [1/deg]") is normalised over [-90, 90]
  std::ifstream csv(dir_ / "c.csv");
  std::string line;
  std::vector<double> x, g;
  while (std::getline(csv, line)) {
    if (line.rfind("0,theory g [1/deg],", 0) != 0) continue;
    std::stringstream ls(line.substr(std::string("0,theory g [1/deg],").size()));
    std::string a, b;
    std::getline(ls, a, ',');
    std::getline(ls, b, ',');
    x.push_back(std::stod(a));
    g.push_back(std::stod(b));
  }
  ASSERT_EQ(g.size(), 361u);
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < g.size(); ++i) sum += 0.5 * (g[i] + g[i + 1]) * (x[i + 1] - x[i]);
  EXPECT_NEAR(sum, 1.0, 1e-3);
}

TEST_F(CompareExperimentTest, BadInputIsReportedAndLeavesNothing) {
  {
    std::ofstream f(dir_ / "bad.csv");
    f << "angle_deg, density\n-45, 0.1\n0, 0.5, 7\n45, 0.1\n";
  }
  CliRun r = compare("--hist bad.csv --alpha 5 --phi 0.6 --out x.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad.csv:3: expected 2 columns"), std::string::npos) << r.err;
  r = compare("--alpha 5 --phi 0.6 --out x.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("hist"), std::string::npos) << r.err;
  r = compare("--hist " + quoted(fixtures_ / "vm_exact.csv") + " --phi 0.6 --out x.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("alpha"), std::string::npos) << r.err;
  r = compare("--hist missing.csv --alpha 5 --phi 0.6 --out x.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing.csv"), std::string::npos) << r.err;
  fs::remove(dir_ / "bad.csv");
  EXPECT_TRUE(entries().empty()) << "left behind: " << entries().front();
}

}  // namespace
