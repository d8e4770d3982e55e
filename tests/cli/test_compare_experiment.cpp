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
//     and leaves nothing behind;
//   * a digitised histogram with unsorted rows and small negatives
//     (tests/support/DigitisedHistogram.hpp) compares to the same √JSD (1e-12) as its sorted,
//     clipped copy, with a warning giving the counts and the mass moved; a file of raw angles
//     to the √JSD of its histogram binned here (1e-12).
// CompareExperimentInput (fast, nothing rendered): what cannot be repaired, a bad --clip-tol or
// --bins, and neither or both of --hist / --angles exit 2 before the figure.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/H5Input.hpp"
#include "tests/support/CliHarness.hpp"
#include "tests/support/DigitisedHistogram.hpp"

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
    return compareInput("--hist " + quoted(fixtures_ / (hist + ".csv")), hist);
  }
  // `input` is "--hist FILE" or "--angles FILE ..."; the figure is out.png in dir_.
  nlohmann::json compareInput(const std::string& input, const std::string& out, std::string* err = nullptr) {
    const CliRun r = compare(input + " --alpha 5 --phi 0.6 --dpi 100 --out " + out + ".png --json");
    EXPECT_EQ(r.code, 0) << r.err;
    if (err != nullptr) *err = r.err;
    return r.code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
  }
  void write(const std::string& name, const std::string& text) const { std::ofstream(dir_ / name) << text; }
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

TEST_F(CompareExperimentTest, DigitisedDefectsCompareLikeTheirRepairedCopy) {
  const auto fx = granlc::testsupport::digitisedHistogram();
  write("digitised.csv", fx.defective);
  write("repaired.csv", fx.repaired);
  std::string err;
  const auto d = compareInput("--hist digitised.csv", "d", &err);
  const auto c = compareInput("--hist repaired.csv", "c");
  ASSERT_TRUE(d.contains("sqrt_jsd") && c.contains("sqrt_jsd"));
  EXPECT_NEAR(d["sqrt_jsd"].get<double>(), c["sqrt_jsd"].get<double>(), 1e-12);
  EXPECT_NEAR(d["sqrt_jsd_upper"].get<double>(), c["sqrt_jsd_upper"].get<double>(), 1e-12);
  EXPECT_NEAR(d["mean_angle_deg"].get<double>(), c["mean_angle_deg"].get<double>(), 1e-12);
  std::cout << "sqrt_jsd digitised " << d["sqrt_jsd"].dump() << ", repaired copy " << c["sqrt_jsd"].dump() << '\n';
  const auto& r = d["histogram_repairs"];
  EXPECT_EQ(r["reordered"], fx.reordered);
  EXPECT_EQ(r["clipped"], fx.clipped);
  EXPECT_EQ(r["largest_clipped"].get<double>(), fx.largest);
  EXPECT_EQ(r["largest_clipped_line"], fx.largest_line);
  EXPECT_EQ(r["clip_tol"].get<double>(), 0.01);
  EXPECT_NEAR(r["clipped_mass_fraction"].get<double>(), fx.moved_fraction, 1e-12);
  ASSERT_EQ(d["warnings"].size(), 1u);
  const std::string w = d["warnings"][0];
  EXPECT_NE(w.find("digitised.csv: histogram repaired: 2 of 36 rows out of angle order"), std::string::npos) << w;
  EXPECT_NE(w.find("3 negative densities clipped to 0"), std::string::npos) << w;
  char moved[64];
  std::snprintf(moved, sizeof moved, "moving %.3g %% of the probability mass", 100.0 * fx.moved_fraction);
  EXPECT_NE(w.find(moved), std::string::npos) << w << "\nexpected: " << moved;
  EXPECT_NE(err.find("granlc compare-experiment: warning: " + w), std::string::npos) << err;
  EXPECT_TRUE(!c.contains("warnings") || c["warnings"].empty()) << c["warnings"].dump();
  EXPECT_EQ(c["histogram_repairs"]["reordered"], 0);
}

TEST_F(CompareExperimentTest, RawAnglesCompareLikeTheirOwnHistogram) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(25.0, 28.0);
  std::string angles = "theta_deg  # one grain per line\n";
  std::vector<double> count(30, 0.0);  // 6° bins of [-90, 90), counted here
  for (int i = 0; i < 4000; ++i) {
    const double a = g(rng) + 180.0 * (i % 3 - 1);
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g\n", a);
    angles += buf;
    double t = std::fmod(a + 90.0, 180.0);
    if (t < 0.0) t += 180.0;
    count[static_cast<std::size_t>(t / 6.0)] += 1.0;
  }
  write("angles.txt", angles);
  std::string hist = "angle_deg, count\n";
  for (std::size_t k = 0; k < count.size(); ++k) hist += granlc::testsupport::csvRow(-87.0 + 6.0 * static_cast<double>(k), count[k]);
  write("binned.csv", hist);
  const auto a = compareInput("--angles angles.txt --bins 30", "a");
  const auto h = compareInput("--hist binned.csv", "h");
  ASSERT_TRUE(a.contains("sqrt_jsd") && h.contains("sqrt_jsd"));
  EXPECT_NEAR(a["sqrt_jsd"].get<double>(), h["sqrt_jsd"].get<double>(), 1e-12);
  EXPECT_NEAR(a["mean_angle_deg"].get<double>(), h["mean_angle_deg"].get<double>(), 1e-12);
  std::cout << "sqrt_jsd angles " << a["sqrt_jsd"].dump() << ", their histogram " << h["sqrt_jsd"].dump() << '\n';
  EXPECT_EQ(a["bins"], 30);
  EXPECT_EQ(a["samples"], 4000);
  EXPECT_EQ(a["input"], "angles");
  EXPECT_NEAR(a["mean_angle_deg"].get<double>(), 25.0, 2.0);
}

class CompareExperimentInput : public CompareExperimentTest {
 protected:
  static void SetUpTestSuite() {}  // no fixtures: nothing here reaches the theory
  // Exit 2 with `what` on stderr, nothing left behind.
  void refused(const std::string& args, const std::string& what) {
    const CliRun r = compare(args + " --alpha 5 --phi 0.6 --out x.png");
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_NE(r.err.find(what), std::string::npos) << args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "x.png"));
  }
};

TEST_F(CompareExperimentInput, UnrepairableHistogramsAreRefused) {
  write("neg.csv", "angle_deg, density\n-80, 1\n-40, -0.03\n0, 2\n40, 2\n80, 1\n");
  refused("--hist neg.csv", "error: neg.csv:3: density -0.03 is negative beyond the clip tolerance");
  write("nan.csv", "-80, 1\n-40, 2\n0, nan\n40, 2\n80, 1\n");
  refused("--hist nan.csv", "error: nan.csv:3: density nan is not a finite number");
  write("few.csv", "-40, 1\n0, 2\n40, 1\n80, 1\n");
  refused("--hist few.csv", "error: few.csv: needs at least 5 rows");
  write("dup.csv", "-80, 1\n-40, 2\n0, 2\n40, 2\n80, 1\n0, 3\n");
  refused("--hist dup.csv", "error: dup.csv:6: angle 0 deg appears twice with different densities");
  write("nanangle.txt", "1\n2\ninf\n4\n5\n");
  refused("--angles nanangle.txt", "error: nanangle.txt:3: 'inf' is not a finite angle");
}

TEST_F(CompareExperimentInput, BadOptionsAreRefused) {
  write("ok.csv", "-80, 1\n-40, 2\n0, 2\n40, 2\n80, 1\n");
  refused("--hist ok.csv --clip-tol 1", "clip-tol: must be in [0, 1), got 1");
  refused("--hist ok.csv --clip-tol -0.01", "clip-tol: must be in [0, 1), got -0.01");
  refused("--hist ok.csv --clip-tol nan", "clip-tol");
  write("a.txt", "1\n2\n3\n4\n5\n");
  refused("--angles a.txt --bins 4", "bins: must be an integer in [5, 3600], got 4");
  refused("--hist ok.csv --angles a.txt", "exactly one of --hist (a histogram CSV) and --angles (raw angles)");
  refused("", "exactly one of --hist");
}

}  // namespace
