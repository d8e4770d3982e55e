// The measured-histogram inputs of compare-experiment (cli/histogram/; docs/plots.md), without
// rendering: the repairs of a digitised histogram (sorted, exact duplicates merged, small
// negatives clipped) give the same bins and masses, hence the same √JSD, as the sorted,
// clipped copy written by tests/support/DigitisedHistogram.hpp, with the counts and the mass
// moved reported; what cannot be repaired is refused naming the line and value; raw angles are
// folded modulo 180° and binned as an independent count says.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "cli/histogram/AngleHistogramCsv.hpp"
#include "cli/histogram/AngleSamples.hpp"
#include "core/Error.hpp"
#include "solver/observe/JensenShannon.hpp"
#include "tests/support/CliHarness.hpp"
#include "tests/support/DigitisedHistogram.hpp"

namespace {

using namespace granlc::cli::histogram;
namespace fs = std::filesystem;

class HistogramInputTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = granlc::testsupport::makeTempDir("granlc-histin"); }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  // The InputError message of reading `text` as a histogram (empty if it was accepted).
  std::string refusal(const std::string& text, double tol = kDefaultClipTol) const {
    HistogramRepairs r;
    try {
      readAngleHistogramCsv(write("h.csv", text), tol, r);
    } catch (const granlc::InputError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

using HistogramRepairTest = HistogramInputTest;
using AngleSamplesTest = HistogramInputTest;

std::string fiveRows(const std::string& third) {
  return "-80, 1\n-40, 2\n" + third + "\n40, 2\n80, 1\n";
}

TEST_F(HistogramRepairTest, DefectsGiveTheBinsAndSqrtJsdOfTheRepairedCopy) {
  const auto fx = granlc::testsupport::digitisedHistogram();
  HistogramRepairs r, rc;
  const AngleHistogram h = readAngleHistogramCsv(write("d.csv", fx.defective), kDefaultClipTol, r);
  const AngleHistogram c = readAngleHistogramCsv(write("c.csv", fx.repaired), kDefaultClipTol, rc);
  EXPECT_EQ(h.centres_deg, c.centres_deg);
  EXPECT_EQ(h.edges_deg, c.edges_deg);
  EXPECT_EQ(h.density, c.density);
  std::vector<double> q;  // any other distribution on the same bins
  for (double a : c.centres_deg) q.push_back(1.0 + 0.5 * std::cos(a * 0.05));
  EXPECT_NEAR(granlc::solver::sqrtJensenShannon(h.masses(), q), granlc::solver::sqrtJensenShannon(c.masses(), q),
              1e-12);
  EXPECT_EQ(r.rows, fx.rows);
  EXPECT_EQ(r.reordered, fx.reordered);
  EXPECT_EQ(r.merged, 0u);
  EXPECT_EQ(r.clipped, fx.clipped);
  EXPECT_EQ(r.largest_clipped, fx.largest);
  EXPECT_EQ(r.largest_clipped_line, fx.largest_line);
  EXPECT_NEAR(r.clipped_mass_fraction, fx.moved_fraction, 1e-12);
  const std::string w = r.warning("d.csv");
  EXPECT_NE(w.find("2 of 36 rows out of angle order"), std::string::npos) << w;
  EXPECT_NE(w.find("3 negative densities clipped to 0"), std::string::npos) << w;
  EXPECT_NE(w.find("on line 5"), std::string::npos) << w;
  EXPECT_FALSE(rc.any());
}

TEST_F(HistogramRepairTest, NegativeBeyondTheToleranceIsRefusedNamingLineAndValue) {
  // peak 2: the tolerance is 0.02; -0.03 on line 3 is beyond it, -0.01 on line 5 is not.
  const std::string text = "angle_deg, density\n-80, 1\n-40, -0.03\n0, 2\n40, -0.01\n80, 1\n";
  std::string e = refusal(text);
  EXPECT_NE(e.find("h.csv:3: density -0.03 is negative beyond the clip tolerance"), std::string::npos) << e;
  EXPECT_TRUE(refusal(text, 0.02).empty());
  e = refusal(text, 0.0);  // clip-tol 0 refuses every negative: the first in the file
  EXPECT_NE(e.find("h.csv:3: density -0.03"), std::string::npos) << e;
  e = refusal("-80, 1\n-40, 2\n0, 2\n40, -0.01\n80, 1\n", 0.0);
  EXPECT_NE(e.find("h.csv:4: density -0.01"), std::string::npos) << e;
}

TEST_F(HistogramRepairTest, NonFiniteDensitiesAreRefused) {
  std::string e = refusal(fiveRows("0, nan"));
  EXPECT_NE(e.find("h.csv:3: density nan is not a finite number"), std::string::npos) << e;
  e = refusal(fiveRows("0, -inf"));
  EXPECT_NE(e.find("h.csv:3: density -inf is not a finite number"), std::string::npos) << e;
  e = refusal(fiveRows("nan, 1"));
  EXPECT_NE(e.find("h.csv:3: angle nan deg outside [-90, 90]"), std::string::npos) << e;
}

TEST_F(HistogramRepairTest, TooFewRowsAreRefused) {
  std::string e = refusal("-40, 1\n0, 2\n40, 1\n80, 1\n");
  EXPECT_NE(e.find("h.csv: needs at least 5 rows"), std::string::npos) << e;
  EXPECT_NE(e.find("got 4"), std::string::npos) << e;
  // an exact duplicate counts once
  e = refusal("-40, 1\n0, 2\n40, 1\n80, 1\n0, 2\n");
  EXPECT_NE(e.find("got 4"), std::string::npos) << e;
  EXPECT_TRUE(refusal(fiveRows("0, 2")).empty());
}

TEST_F(HistogramRepairTest, ExactDuplicatesAreMergedDifferentOnesRefused) {
  HistogramRepairs r;
  const AngleHistogram h = readAngleHistogramCsv(write("d.csv", fiveRows("0, 2") + "0, 2\n"), kDefaultClipTol, r);
  EXPECT_EQ(h.centres_deg, (std::vector<double>{-80, -40, 0, 40, 80}));
  EXPECT_EQ(r.merged, 1u);
  EXPECT_EQ(r.reordered, 1u);  // the repeated 0 after 80
  EXPECT_NE(r.warning("d.csv").find("1 exact duplicate rows merged"), std::string::npos);
  const std::string e = refusal(fiveRows("0, 2") + "0, 2.5\n");
  EXPECT_NE(e.find("h.csv:6: angle 0 deg appears twice with different densities (2.5 here, 2 on line 3)"),
            std::string::npos)
      << e;
}

TEST_F(HistogramRepairTest, TheOtherChecksStay) {
  std::string e = refusal("angle_deg, density\n-45, 0.1\n0, 0.5, 7\n");
  EXPECT_NE(e.find("h.csv:3: expected 2 columns (angle_deg, density), got 3"), std::string::npos) << e;
  e = refusal(fiveRows("0, x"));
  EXPECT_NE(e.find("h.csv:3: 'x' is not a number (density)"), std::string::npos) << e;
  e = refusal(fiveRows("95, 1"));
  EXPECT_NE(e.find("h.csv:3: angle 95 deg outside [-90, 90]"), std::string::npos) << e;
  e = refusal("-80, 0\n-40, 0\n0, 0\n40, 0\n80, -0\n");
  EXPECT_NE(e.find("no density is positive"), std::string::npos) << e;
  HistogramRepairs r;
  EXPECT_THROW(readAngleHistogramCsv((dir_ / "missing.csv").string(), kDefaultClipTol, r), granlc::InputError);
  // header, comments, ';' and whitespace separators, edges at midpoints clipped to [-90, 90]
  const AngleHistogram h = readAngleHistogramCsv(
      write("ok.csv", "# digitised\nangle;density\n-80; 1\n-40 2 # note\n0, 2\n\n40, 2\n85, 1\n"), 0.01, r);
  EXPECT_EQ(h.edges_deg, (std::vector<double>{-90, -60, -20, 20, 62.5, 90}));
  EXPECT_FALSE(r.any());
}

TEST_F(AngleSamplesTest, FoldingIsModulo180IntoTheHalfOpenRange) {
  EXPECT_EQ(foldAxialDeg(-90.0), -90.0);
  EXPECT_EQ(foldAxialDeg(90.0), -90.0);
  EXPECT_EQ(foldAxialDeg(100.0), -80.0);
  EXPECT_EQ(foldAxialDeg(-100.0), 80.0);
  EXPECT_EQ(foldAxialDeg(370.0), 10.0);
  EXPECT_EQ(foldAxialDeg(12.5), 12.5);
  EXPECT_LT(foldAxialDeg(std::nextafter(90.0, 0.0)), 90.0);
}

TEST_F(AngleSamplesTest, BinningMatchesAnIndependentCount) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(20.0, 30.0);
  std::vector<double> a;
  std::string text = "theta_deg\n";
  for (int i = 0; i < 3000; ++i) {
    a.push_back(g(rng) + 180.0 * (i % 5 - 2));  // some outside [-90, 90)
    text += std::to_string(a.back()) + "\n";
  }
  const std::vector<double> read = readAngleSamples(write("a.txt", text));
  ASSERT_EQ(read.size(), a.size());
  const int bins = 30;
  const AngleHistogram h = binAngles(read, bins);
  std::vector<double> count(bins, 0.0);
  for (double x : read) {
    double t = std::fmod(x + 90.0, 180.0);
    if (t < 0.0) t += 180.0;
    count[static_cast<std::size_t>(t / 6.0)] += 1.0;
  }
  ASSERT_EQ(h.density.size(), 30u);
  double total = 0.0;
  for (std::size_t k = 0; k < count.size(); ++k) {
    EXPECT_NEAR(h.density[k], count[k] / (3000.0 * 6.0), 1e-15) << k;
    EXPECT_NEAR(h.centres_deg[k], -87.0 + 6.0 * static_cast<double>(k), 1e-12);
    total += h.density[k] * (h.edges_deg[k + 1] - h.edges_deg[k]);
  }
  EXPECT_NEAR(total, 1.0, 1e-12);
  EXPECT_EQ(h.edges_deg.front(), -90.0);
  EXPECT_EQ(h.edges_deg.back(), 90.0);
}

TEST_F(AngleSamplesTest, BadAngleFilesAreRefused) {
  auto refused = [&](const std::string& text) {
    try {
      readAngleSamples(write("a.txt", text));
    } catch (const granlc::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::string e = refused("theta\n1\n2\nnan\n4\n5\n");
  EXPECT_NE(e.find("a.txt:4: 'nan' is not a finite angle"), std::string::npos) << e;
  e = refused("1\n2\n3, 4\n4\n5\n");
  EXPECT_NE(e.find("a.txt:3: expected 1 column (theta_deg), got 2"), std::string::npos) << e;
  e = refused("1\n2\n3\n4\n");
  EXPECT_NE(e.find("a.txt: needs at least 5 angles, got 4"), std::string::npos) << e;
  EXPECT_TRUE(refused("# ct\n1\n2\n3\n4\n5 # last\n").empty());
}

}  // namespace
