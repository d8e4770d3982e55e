// Jensen–Shannon divergence, polar histograms and the CSV reader, against hand-computed
// values.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include "core/Error.hpp"
#include "io/H5Input.hpp"
#include "io/H5Output.hpp"
#include "solver/observe/JensenShannon.hpp"
#include "solver/observe/PolarCsvReader.hpp"
#include "solver/observe/PolarHistogram.hpp"

namespace {

using namespace granlc::solver;
constexpr double kPi = std::numbers::pi;

TEST(Jsd, IdenticalIsZero) {
  const std::vector<double> p{0.1, 0.0, 0.4, 0.5};
  EXPECT_EQ(jensenShannonDivergence(p, p), 0.0);
  // Normalisation first: a scaled copy is the same distribution.
  EXPECT_NEAR(sqrtJensenShannon(p, {0.2, 0.0, 0.8, 1.0}), 0.0, 1e-7);
}

TEST(Jsd, DisjointSupportsIsOne) {
  EXPECT_NEAR(sqrtJensenShannon({1.0, 0.0, 0.0, 0.0}, {0.0, 0.0, 2.0, 3.0}), 1.0, 1e-15);
  EXPECT_NEAR(jensenShannonDivergence({0.0, 5.0}, {7.0, 0.0}), 1.0, 1e-15);
}

TEST(Jsd, HandComputedTwoBinPairs) {
  // p = (1, 0), q = (½, ½): m = (¾, ¼);
  // JSD = ½[log₂(4/3) + ½ log₂(2/3) + ½ log₂ 2] = 3/2 − (3/4) log₂ 3.
  const double j1 = 1.5 - 0.75 * std::log2(3.0);
  EXPECT_NEAR(jensenShannonDivergence({1.0, 0.0}, {0.5, 0.5}), j1, 1e-15);
  EXPECT_NEAR(sqrtJensenShannon({1.0, 0.0}, {0.5, 0.5}), std::sqrt(j1), 1e-15);
  // p = (¼, ¾), q = (¾, ¼): m = (½, ½); JSD = (3/4) log₂ 3 − 1.
  const double j2 = 0.75 * std::log2(3.0) - 1.0;
  EXPECT_NEAR(jensenShannonDivergence({0.25, 0.75}, {0.75, 0.25}), j2, 1e-15);
  EXPECT_NEAR(jensenShannonDivergence({0.75, 0.25}, {0.25, 0.75}), j2, 1e-15);
}

TEST(Jsd, SymmetricAndBounded) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 50; ++k) {
    std::vector<double> p(90), q(90);
    for (int i = 0; i < 90; ++i) {
      p[static_cast<std::size_t>(i)] = u(rng) < 0.2 ? 0.0 : u(rng);
      q[static_cast<std::size_t>(i)] = u(rng);
    }
    const double a = sqrtJensenShannon(p, q);
    EXPECT_NEAR(a, sqrtJensenShannon(q, p), 1e-14);
    EXPECT_GE(a, 0.0);
    EXPECT_LE(a, 1.0);
  }
}

TEST(Jsd, RejectsBadInput) {
  EXPECT_THROW(jensenShannonDivergence({1.0, 2.0}, {1.0, 2.0, 3.0}), granlc::InputError);
  EXPECT_THROW(jensenShannonDivergence({1.0, -0.1}, {1.0, 2.0}), granlc::InputError);
  EXPECT_THROW(jensenShannonDivergence({0.0, 0.0}, {1.0, 2.0}), granlc::InputError);
  EXPECT_THROW(jensenShannonDivergence({1.0, 2.0}, {0.0, 0.0}), granlc::InputError);
  EXPECT_THROW(jensenShannonDivergence({}, {}), granlc::InputError);
  EXPECT_THROW(jensenShannonDivergence({std::nan(""), 1.0}, {1.0, 1.0}), granlc::InputError);
}

TEST(PolarHistogram, IsotropicFbarGivesSinTheta) {
  const PolarDistribution d = polarFromFbar([](double) { return 0.3; }, 90);
  ASSERT_EQ(d.bins(), 90u);
  EXPECT_NEAR(d.totalMass(), 1.0, 1e-14);
  for (std::size_t i = 0; i < d.bins(); ++i) {
    const double a = d.edges[i], b = d.edges[i + 1];
    EXPECT_NEAR(d.f_tilde[i], (std::cos(a) - std::cos(b)) / (b - a), 1e-13);
  }
  // f̄ = cos²θ: bin mass (cos³a − cos³b)/3 out of 1/3.
  const PolarDistribution c = polarFromFbar([](double t) { return std::cos(t) * std::cos(t); }, 30);
  for (std::size_t i = 0; i < c.bins(); ++i) {
    const double a = c.edges[i], b = c.edges[i + 1];
    EXPECT_NEAR(c.f_tilde[i] * (b - a), std::pow(std::cos(a), 3) - std::pow(std::cos(b), 3), 1e-13);
  }
}

TEST(PolarHistogram, FromSamplesAndVectors) {
  // Samples at known bins of the default 1° grid, with weights.
  const double deg = kPi / 180.0;
  const PolarDistribution d = histogramPolar({0.5 * deg, 0.7 * deg, 45.2 * deg, 90.0 * deg},
                                             {1.0, 1.0, 2.0, 4.0});
  EXPECT_NEAR(d.f_tilde[0] * deg, 0.25, 1e-12);
  EXPECT_NEAR(d.f_tilde[45] * deg, 0.25, 1e-12);
  EXPECT_NEAR(d.f_tilde[89] * deg, 0.5, 1e-12);
  EXPECT_NEAR(d.totalMass(), 1.0, 1e-12);
  EXPECT_NEAR(d.centresDeg()[45], 45.5, 1e-12);
  // θ = arccos|u·n|: u and −u land in the same bin.
  const Eigen::Vector3d n(0.0, 0.0, 2.0);
  const Eigen::Vector3d u(std::sin(30.5 * deg), 0.0, -std::cos(30.5 * deg));
  const PolarDistribution v = histogramPolar(std::vector<Eigen::Vector3d>{u, -u}, n);
  EXPECT_NEAR(v.f_tilde[30] * deg, 1.0, 1e-12);
  EXPECT_THROW(histogramPolar({2.0}), granlc::InputError);
  EXPECT_THROW(histogramPolar(std::vector<double>{}), granlc::InputError);
}

TEST(PolarHistogram, RebinConservesMassAndIsExactOnNestedGrids) {
  PolarDistribution src;
  src.edges = {0.0, 1.0, 1.5};
  src.f_tilde = {1.0, 2.0};
  const PolarDistribution r = rebinPolar(src, {0.5, 1.25, 1.5});
  EXPECT_NEAR(r.f_tilde[0], (0.5 * 1.0 + 0.25 * 2.0) / 0.75, 1e-14);
  EXPECT_NEAR(r.f_tilde[1], 2.0, 1e-14);
  // A 90-bin f̃ rebinned onto 45 bins equals the 45-bin bin averages.
  auto fbar = [](double t) { return std::exp(6.0 * 0.5 * (3.0 * std::cos(t) * std::cos(t) - 1.0)); };
  const PolarDistribution fine = polarFromFbar(fbar, 90, 12);
  const PolarDistribution coarse = polarFromFbar(fbar, 45, 12);
  const PolarDistribution re = rebinPolar(fine, coarse.edges);
  for (std::size_t i = 0; i < 45; ++i) EXPECT_NEAR(re.f_tilde[i], coarse.f_tilde[i], 1e-10);
  const JsdComparison c = compareDistributions(fine, coarse);
  EXPECT_TRUE(c.rebinned);
  EXPECT_EQ(c.a.bins(), 45u);
  EXPECT_LT(c.sqrt_jsd, 1e-6);
  // Genuinely different distributions on different grids are not close.
  const PolarDistribution iso = polarFromFbar([](double) { return 1.0; }, 60);
  EXPECT_GT(compareDistributions(fine, iso).sqrt_jsd, 0.5);
}

class CsvFile : public ::testing::Test {
 protected:
  std::string write(const std::string& name, const std::string& text) {
    const auto dir = std::filesystem::temp_directory_path() /
                     ("granlc_test_jsd_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const auto path = (dir / name).string();
    std::ofstream(path) << text;
    return path;
  }
  static std::string errorOf(const std::string& path) {
    try {
      readPolarCsv(path);
    } catch (const granlc::InputError& e) {
      return e.what();
    }
    return "";
  }
};

TEST_F(CsvFile, ReadsWithHeaderAndComments) {
  const auto path = write("ok.csv",
                          "# a histogram\n"
                          "theta_deg, f_tilde\n"
                          "\n"
                          "15, 1.0   # first bin\n"
                          "45, 2.0\r\n"
                          "75, 3.0\n");
  const PolarDistribution d = readPolarCsv(path);
  ASSERT_EQ(d.bins(), 3u);
  const auto e = d.edgesDeg();
  EXPECT_NEAR(e[0], 0.0, 1e-12);
  EXPECT_NEAR(e[1], 30.0, 1e-12);
  EXPECT_NEAR(e[3], 90.0, 1e-12);
  EXPECT_DOUBLE_EQ(d.f_tilde[2], 3.0);
  // Whitespace-separated, no header.
  const PolarDistribution w = readPolarCsv(write("ws.csv", "0.5 1\n1.5\t2\n"));
  EXPECT_EQ(w.bins(), 2u);
}

TEST_F(CsvFile, ClearErrors) {
  const std::string bad = errorOf(write("bad.csv", "a,b\n1,2\n2,x\n"));
  EXPECT_NE(bad.find("bad.csv:3"), std::string::npos) << bad;
  EXPECT_NE(bad.find("'x'"), std::string::npos) << bad;
  const std::string cols = errorOf(write("cols.csv", "1,2\n2,3,4\n"));
  EXPECT_NE(cols.find("cols.csv:2"), std::string::npos) << cols;
  EXPECT_NE(cols.find("2 columns"), std::string::npos) << cols;
  const std::string mono = errorOf(write("mono.csv", "1,2\n3,3\n2,4\n"));
  EXPECT_NE(mono.find("mono.csv:3"), std::string::npos) << mono;
  EXPECT_NE(mono.find("increasing"), std::string::npos) << mono;
  const std::string empty = errorOf(write("empty.csv", "# nothing\n\n"));
  EXPECT_NE(empty.find("empty.csv: no data rows"), std::string::npos) << empty;
  const std::string header = errorOf(write("header.csv", "theta,f\n"));
  EXPECT_NE(header.find("no data rows"), std::string::npos) << header;
  const std::string neg = errorOf(write("neg.csv", "1,2\n2,-1\n"));
  EXPECT_NE(neg.find("neg.csv:2"), std::string::npos) << neg;
  const std::string range = errorOf(write("range.csv", "1,2\n95,1\n"));
  EXPECT_NE(range.find("range.csv:2"), std::string::npos) << range;
  const std::string missing = errorOf("/nonexistent/granlc/x.csv");
  EXPECT_NE(missing.find("/nonexistent/granlc/x.csv"), std::string::npos) << missing;
}

// End to end: `granlc jsd` on a CSV and a granlc-layout HDF5 file, against the hand value.
TEST_F(CsvFile, CommandLineMixedInputs) {
  const auto csv = write("a.csv", "theta_deg,f_tilde\n22.5,1\n67.5,0\n");
  const auto dir = std::filesystem::path(csv).parent_path();
  const auto h5 = (dir / "b.h5").string();
  {
    granlc::io::H5Output out(h5);
    out.write("distribution/theta_deg", std::vector<double>{22.5, 67.5});
    out.write("distribution/f_tilde", std::vector<double>{0.5, 0.5});
    out.commit();
  }
  const auto result = (dir / "jsd.h5").string();
  const std::string cmd = std::string(GRANLC_BINARY) + " jsd --quiet --out " + result + " " +
                          csv + " " + h5;
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const granlc::io::H5Input in(result);
  EXPECT_NEAR(in.readDouble("/jsd/sqrt_jsd"), std::sqrt(1.5 - 0.75 * std::log2(3.0)), 1e-12);
  // Unreadable input: exit status 2 and no output file.
  const auto bad = write("bad.csv", "1,2\n2,x\n");
  const auto none = (dir / "none.h5").string();
  const std::string cmd2 = std::string(GRANLC_BINARY) + " jsd --quiet --out " + none + " " +
                           csv + " " + bad + " 2>/dev/null";
  const int status = std::system(cmd2.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2);
  EXPECT_FALSE(std::filesystem::exists(none));
}

}  // namespace
