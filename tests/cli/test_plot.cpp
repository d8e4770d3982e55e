// End-to-end tests of `granlc plot` (the built executable, GRANLC_BINARY) on small synthetic
// result files in the dem and solve layouts (tests/fixtures/make_fixtures.py):
//   * every kind renders a PNG (the map kinds from a small real `granlc map` file) of exactly the requested size that is not blank (the pixels
//     are read back with matplotlib: > 2 % non-white, several colours), with non-empty axis
//     labels for every panel (from the CSV header written beside the image and from the
//     JSON summary), and the CSV holds data rows;
//   * the default size is one paper column (3.4 in) by 2.6 in; PDF output works;
//   * bad input (a dataset missing for the kind, a missing file, a wrong --out extension)
//     exits 2 with a message naming the file and what is missing, and leaves no image,
//     CSV or HDF5 file behind.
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
#include "tests/support/CliHarness.hpp"

using granlc::testsupport::CliRun;
using granlc::testsupport::slurp;
using granlc::testsupport::makeTempDir;
using granlc::testsupport::shell;

namespace fs = std::filesystem;

namespace {

class PlotTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fixtures_ = makeTempDir("granlc-plot-fixtures");
    const std::string cmd = "/usr/bin/python3 '" GRANLC_SOURCE_DIR "/tests/fixtures/make_fixtures.py' '" +
                            fixtures_.string() + "'";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    // A small real map for the map kinds, in a subdirectory (the other kinds take *.h5).
    fs::create_directories(fixtures_ / "map");
    const std::string mapCmd = "'" GRANLC_BINARY "' map --calibration '" GRANLC_SOURCE_DIR
                               "/data/calibration-spheroids.h5' --alpha 2.5,3 --mu 0.01,0.3,1,3 --quiet --out '" +
                               (fixtures_ / "map" / "small_map.h5").string() + "'";
    ASSERT_EQ(std::system(mapCmd.c_str()), 0) << mapCmd;
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(fixtures_, ec);
  }
  void SetUp() override {
    dir_ = makeTempDir("granlc-plot-run");
    cap_ = makeTempDir("granlc-plot-cap");
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
    fs::remove_all(cap_, ec);
  }
  static std::string quoted(const fs::path& p) {
    std::string s(1, '\'');
    s += p.string();
    s += '\'';
    return s;
  }
  static std::string demFiles() { return quoted(fixtures_) + "/dem_*.h5"; }
  static std::string allFiles() { return quoted(fixtures_) + "/*.h5"; }
  CliRun plot(const std::string& args) {
    return shell("cd '" + dir_.string() + "' && '" GRANLC_BINARY "' plot " + args, cap_);
  }
  nlohmann::json check(const std::string& image, const std::string& csv = "") {
    const CliRun r = shell("/usr/bin/python3 '" GRANLC_SOURCE_DIR "/tests/fixtures/check_image.py' '" +
                               (dir_ / image).string() + "'" + (csv.empty() ? "" : " '" + (dir_ / csv).string() + "'"),
                           cap_);
    EXPECT_EQ(r.code, 0) << r.err;
    return nlohmann::json::parse(r.out);
  }
  std::vector<std::string> entries() const {
    std::vector<std::string> v;
    for (const auto& e : fs::directory_iterator(dir_)) v.push_back(e.path().filename().string());
    return v;
  }

  static inline fs::path fixtures_;
  fs::path dir_, cap_;
};

class PlotKindTest : public PlotTest, public ::testing::WithParamInterface<std::string> {};

TEST_P(PlotKindTest, RendersNonBlankImageOfRequestedSizeWithLabelledAxes) {
  const std::string kind = GetParam();
  // The solve fixture has no autocorrelation; every other kind takes all files.
  // The map kinds draw a `granlc map` file.
  const std::string files = kind == "autocorrelation"              ? demFiles()
                            : kind == "map" || kind == "pi-collapse" ? quoted(fixtures_) + "/map/small_map.h5"
                                                                     : allFiles();
  const CliRun r = plot(files + " --kind " + kind + " --out fig.png --width 3.4 --height 2.5 --dpi 100 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto summary = nlohmann::json::parse(r.out);
  EXPECT_EQ(summary["kind"], kind);
  ASSERT_TRUE(fs::exists(dir_ / "fig.png"));
  ASSERT_TRUE(fs::exists(dir_ / "fig.csv"));
  EXPECT_FALSE(fs::exists(dir_ / "fig.h5"));  // plot writes no HDF5 file
  EXPECT_EQ(summary["output"], "fig.png");
  const auto px = check("fig.png", "fig.csv");
  EXPECT_EQ(px["width"], 340);
  EXPECT_EQ(px["height"], 250);
  EXPECT_GT(px["nonwhite"].get<double>(), 0.02) << "blank image";
  EXPECT_LT(px["nonwhite"].get<double>(), 0.9) << "image filled";
  EXPECT_GT(px["colours"].get<int>(), 8);
  ASSERT_FALSE(px["panels"].empty());
  ASSERT_EQ(px["panels"].size(), summary["panels"].size());
  for (std::size_t i = 0; i < px["panels"].size(); ++i) {
    EXPECT_FALSE(px["panels"][i]["xlabel"].get<std::string>().empty()) << "panel " << i;
    EXPECT_FALSE(px["panels"][i]["ylabel"].get<std::string>().empty()) << "panel " << i;
    EXPECT_FALSE(summary["panels"][i]["xlabel"].get<std::string>().empty());
    EXPECT_FALSE(summary["panels"][i]["ylabel"].get<std::string>().empty());
  }
  const std::string csv = slurp(dir_ / "fig.csv");
  EXPECT_NE(csv.find("panel,series,x,y,y_err,z\n"), std::string::npos);
  EXPECT_GT(std::count(csv.begin(), csv.end(), '\n'), 5);
}

INSTANTIATE_TEST_SUITE_P(AllKinds, PlotKindTest,
                         ::testing::Values("distribution", "s2-alpha", "phi-alpha", "omega-mu", "omega-profile",
                                           "pi-mu", "deviation", "jsd-map", "autocorrelation", "transients",
                                           "biaxiality", "map", "pi-collapse"),
                         [](const auto& paramInfo) {
                           std::string n = paramInfo.param;
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

TEST_F(PlotTest, DefaultSizeIsOnePaperColumnAndPdfWorks) {
  CliRun r = plot(allFiles() + " --kind distribution --dpi 100 --out d.png");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto px = check("d.png");
  EXPECT_EQ(px["width"], 340);
  EXPECT_EQ(px["height"], 260);
  r = plot(allFiles() + " --kind s2-alpha --out s.pdf");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(dir_ / "s.pdf").substr(0, 4), "%PDF");
  EXPECT_TRUE(fs::exists(dir_ / "s.csv"));
}

TEST_F(PlotTest, JsdOfRunsAgainstEquilibriumIsRecordedAndBounded) {
  const CliRun r = plot(allFiles() + " --kind jsd-map --dpi 60 --out j.png");
  ASSERT_EQ(r.code, 0) << r.err;
  // the z column holds sqrt(JSD) in [0, 1]; the runs differ from equilibrium, so > 0
  std::stringstream ss(slurp(dir_ / "j.csv"));
  int rows = 0;
  for (std::string line; std::getline(ss, line);) {
    if (line.empty() || line[0] == '#' || line.rfind("panel,", 0) == 0) continue;
    const double z = std::stod(line.substr(line.rfind(',') + 1));
    EXPECT_GT(z, 0.0);
    EXPECT_LE(z, 1.0);
    ++rows;
  }
  EXPECT_EQ(rows, 13);
}

TEST_F(PlotTest, MissingDatasetNamesFileAndDatasetAndLeavesNothing) {
  const CliRun r = plot(quoted(fixtures_ / "solve_a5.h5") + " --kind autocorrelation --out a.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("solve_a5.h5"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("autocorrelation/dgamma"), std::string::npos) << r.err;
  EXPECT_TRUE(entries().empty()) << "left behind: " << entries().front();
}

TEST_F(PlotTest, MissingFileAndBadOutputAreInputErrors) {
  CliRun r = plot("nonexistent.h5 --kind distribution --out a.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("nonexistent.h5"), std::string::npos) << r.err;
  r = plot(allFiles() + " --kind distribution --out a.jpg");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(".png"), std::string::npos) << r.err;
  r = plot(allFiles() + " --kind nonsense --out a.png");
  EXPECT_EQ(r.code, 2);
  r = plot("--kind distribution --out a.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no input files"), std::string::npos) << r.err;
  EXPECT_TRUE(entries().empty());
}

}  // namespace
