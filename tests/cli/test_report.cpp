// End-to-end tests of `granlc report` (GRANLC_BINARY) on a directory of synthetic result
// files (tests/fixtures/make_fixtures.py):
//   * the page is self-contained (no http(s) resources; figures as data: URIs), has the
//     configuration, measured-value (± errors) and diagnostics tables, and lists a figure
//     for every kind the files support;
//   * loaded in headless Chromium (--no-sandbox as root) it logs no console message and
//     every figure it lists decodes (the page's own check writes data-loaded/data-total
//     into #granlc-figure-check, read back from --dump-dom);
//   * the check can fail: a copy with one corrupted image reports fewer loaded figures and a
//     copy with a script error produces a console message;
//   * an empty directory exits 2 naming it, and leaves no page behind.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include "tests/support/CliHarness.hpp"

using granlc::testsupport::CliRun;
using granlc::testsupport::slurp;
using granlc::testsupport::makeTempDir;
using granlc::testsupport::quoted;
using granlc::testsupport::shell;

namespace fs = std::filesystem;

namespace {

struct BrowserView {
  int loaded = -1, total = -1, listed = -1;
  std::vector<std::string> console;  // console messages Chromium logged
};

class ReportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fixtures_ = makeTempDir("granlc-report-fixtures");
    std::string cmd = "/usr/bin/python3 ";
    cmd += quoted(fs::path(GRANLC_SOURCE_DIR) / "tests/fixtures/make_fixtures.py");
    cmd += ' ';
    cmd += quoted(fixtures_ / "runs");
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    out_ = makeTempDir("granlc-report-out");
    cap0_ = makeTempDir("granlc-report-cap0");
    std::string rep = "'" GRANLC_BINARY "' report ";
    rep += quoted(fixtures_ / "runs");
    rep += " --dpi 80 --json --out ";
    rep += quoted(out_ / "report.html");
    first_ = shell(rep, cap0_);
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(fixtures_, ec);
    fs::remove_all(out_, ec);
    fs::remove_all(cap0_, ec);
  }
  void SetUp() override { cap_ = makeTempDir("granlc-report-cap"); }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(cap_, ec);
  }
  BrowserView browse(const fs::path& page) {
    std::string cmd =
        "chromium --headless --no-sandbox --disable-gpu --enable-logging=stderr --v=0 "
        "--virtual-time-budget=10000 --dump-dom file://";
    cmd += page.string();
    const CliRun r = shell(cmd, cap_);
    EXPECT_EQ(r.code, 0) << "chromium failed (Debian packages chromium, chromium-driver): " << r.err;
    BrowserView v;
    std::smatch m;
    const std::regex check("id=\"granlc-figure-check\"([^>]*)>");
    if (std::regex_search(r.out, m, check)) {
      const std::string attrs = m[1];
      std::smatch a;
      if (std::regex_search(attrs, a, std::regex("data-loaded=\"(\\d+)\""))) v.loaded = std::stoi(a[1]);
      if (std::regex_search(attrs, a, std::regex("data-total=\"(\\d+)\""))) v.total = std::stoi(a[1]);
      if (std::regex_search(attrs, a, std::regex("data-listed=\"(\\d+)\""))) v.listed = std::stoi(a[1]);
    }
    std::stringstream ss(r.err);
    for (std::string line; std::getline(ss, line);)
      if (line.find(":CONSOLE") != std::string::npos) v.console.push_back(line);
    return v;
  }

  static inline fs::path fixtures_, out_, cap0_;
  static inline CliRun first_;
  fs::path cap_;
};

TEST_F(ReportTest, SelfContainedPageLoadsInChromiumWithEveryFigureAndNoConsoleErrors) {
  ASSERT_EQ(first_.code, 0) << first_.err;
  const auto s = nlohmann::json::parse(first_.out);
  EXPECT_EQ(s["runs"], 13);
  EXPECT_EQ(s["figures"], 11);  // every kind of `granlc plot` applies to the dem fixtures
  const std::string page = slurp(out_ / "report.html");
  EXPECT_EQ(page.find("http://"), std::string::npos);
  EXPECT_EQ(page.find("https://"), std::string::npos);
  std::size_t imgs = 0;
  for (std::size_t p = page.find("<img "); p != std::string::npos; p = page.find("<img ", p + 1)) ++imgs;
  EXPECT_EQ(imgs, 11u);
  for (const char* section : {"Configurations", "Measured values", "Diagnostics", "±", "dem_a5_mu0.1.h5",
                              "solve_a5.h5", "fig-distribution", "fig-jsd-map"})
    EXPECT_NE(page.find(section), std::string::npos) << section;
  EXPECT_FALSE(fs::exists(out_ / "report.h5"));  // report writes no HDF5 file
  // loads in headless Chromium without console messages and shows every figure it lists
  const BrowserView v = browse(out_ / "report.html");
  EXPECT_EQ(v.listed, 11);
  EXPECT_EQ(v.total, 11);
  EXPECT_EQ(v.loaded, 11);
  EXPECT_TRUE(v.console.empty()) << v.console.front();
}

TEST_F(ReportTest, BrowserCheckDetectsBrokenFigureAndScriptError) {
  ASSERT_EQ(first_.code, 0) << first_.err;
  std::string page = slurp(out_ / "report.html");
  const std::size_t p = page.find("base64,");
  ASSERT_NE(p, std::string::npos);
  std::string broken = page;
  broken.replace(p + 7, 40, std::string(40, '!'));  // not base64: the image cannot decode
  const auto body = broken.find("</body>");
  broken.insert(body, "<script>undefinedFunctionOfTheTest();</script>");
  {
    std::ofstream f(out_ / "broken.html");
    f << broken;
  }
  const BrowserView v = browse(out_ / "broken.html");
  EXPECT_EQ(v.total, 11);
  EXPECT_EQ(v.loaded, 10);
  ASSERT_FALSE(v.console.empty());
  EXPECT_NE(v.console.front().find("undefinedFunctionOfTheTest"), std::string::npos) << v.console.front();
}

// No fixture: the suite's report is not needed here.
TEST(ReportInput, EmptyDirectoryIsAnInputErrorAndLeavesNothing) {
  const fs::path cap_ = makeTempDir("granlc-report-cap");
  const fs::path empty = makeTempDir("granlc-report-empty");
  const fs::path outDir = makeTempDir("granlc-report-emptyout");
  std::string cmd = "'" GRANLC_BINARY "' report ";
  cmd += quoted(empty);
  cmd += " --out ";
  cmd += quoted(outDir / "r.html");
  const CliRun r = shell(cmd, cap_);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(empty.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no granlc result files"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(outDir));
  std::error_code ec;
  fs::remove_all(empty, ec);
  fs::remove_all(outDir, ec);
  fs::remove_all(cap_, ec);
}

}  // namespace

// On REAL `granlc dem` output (not fixtures): one tiny sphere run (150 grains, strain 3,
// a few seconds), then `granlc analyze`, `granlc plot --kind transients|omega-profile` and
// `granlc report` on its directory; then the clear errors of analyze/calibrate on a run
// whose statistics window is too short for D_r.
class RealDemRunTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = makeTempDir("granlc-real-dem");
    fs::create_directories(dir_ / "runs");
    cap0_ = makeTempDir("granlc-real-dem-cap0");
    std::string cmd = "'" GRANLC_BINARY "' dem --grains 150 --strain-end 3 --strain-stats 1 --snapshots 100 --mu 0.1 --out ";
    cmd += quoted(dir_ / "runs" / "run_mu0.1.h5");
    dem_ = shell(cmd, cap0_);
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
    fs::remove_all(cap0_, ec);
  }
  void SetUp() override {
    ASSERT_EQ(dem_.code, 0) << dem_.err;
    cap_ = makeTempDir("granlc-real-dem-cap");
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(cap_, ec);
  }
  CliRun granlc(const std::string& args) { return shell("cd " + quoted(dir_) + " && '" GRANLC_BINARY "' " + args, cap_); }
  static inline fs::path dir_, cap0_;
  static inline CliRun dem_;
  fs::path cap_;
};

TEST_F(RealDemRunTest, PlotsTransientsAndOmegaProfileAndReportsTheDirectory) {
  for (const char* kind : {"transients", "omega-profile"}) {
    const std::string png = std::string("fig-") + kind + ".png";
    const CliRun r = granlc("plot runs/run_mu0.1.h5 --kind " + std::string(kind) + " --dpi 60 --out " + png + " --json");
    ASSERT_EQ(r.code, 0) << kind << ": " << r.err;
    EXPECT_TRUE(fs::exists(dir_ / png)) << kind;
    EXPECT_FALSE(fs::exists(dir_ / (std::string("fig-") + kind + ".h5"))) << kind;
    const std::string csv = slurp(dir_ / (std::string("fig-") + kind + ".csv"));
    EXPECT_NE(csv.find("\n0,"), std::string::npos) << kind << ": no data rows in the CSV\n" << csv.substr(0, 400);
    EXPECT_GT(nlohmann::json::parse(r.out)["pixels"][0].get<int>(), 0) << kind;
  }
  const CliRun rep = granlc("report runs --dpi 50 --out report.html --json");
  ASSERT_EQ(rep.code, 0) << rep.err;
  const auto s = nlohmann::json::parse(rep.out);
  EXPECT_EQ(s["runs"], 1);
  EXPECT_GE(s["figures"].get<int>(), 3) << rep.out;
  const std::string page = slurp(dir_ / "report.html");
  EXPECT_NE(page.find("run_mu0.1.h5"), std::string::npos);
  EXPECT_NE(page.find("<img "), std::string::npos);
}

TEST_F(RealDemRunTest, AnalyzeEndToEndAndClearErrorsForATooShortWindow) {
  const CliRun a = granlc("analyze runs/run_mu0.1.h5 --out analyzed.h5 --json");
  ASSERT_EQ(a.code, 0) << a.err;
  const auto s = nlohmann::json::parse(a.out);
  // A sheared sphere packing: a dense φ, and the isotropic equilibrium of α = 1 (S2eq = 0,
  // hence Π undefined; the alpha default 3 in dem's /config does not apply to spheres).
  EXPECT_GT(s["phi"].get<double>(), 0.5);
  EXPECT_LT(s["phi"].get<double>(), 0.7);
  EXPECT_NEAR(s["S2eq"].get<double>(), 0.0, 1e-6);
  EXPECT_TRUE(s["Pi"].is_null()) << a.out;
  EXPECT_TRUE(fs::exists(dir_ / "analyzed.h5"));
  // The same run re-measured over the last 0.05 of strain: too few snapshots for D_r.
  const CliRun shortWin = granlc("analyze runs/run_mu0.1.h5 --window-start 2.95 --out short.h5 --json");
  ASSERT_EQ(shortWin.code, 0) << shortWin.err;
  EXPECT_NE(shortWin.err.find("D_r not measured"), std::string::npos) << shortWin.err;
  const CliRun cal = granlc("calibrate short.h5 --out cal.h5");
  EXPECT_EQ(cal.code, 2) << cal.err;
  EXPECT_NE(cal.err.find("short.h5: D_r not measured"), std::string::npos) << cal.err;
  EXPECT_NE(cal.err.find("too short"), std::string::npos) << cal.err;
  EXPECT_FALSE(fs::exists(dir_ / "cal.h5"));
  // One good run: too few friction values for the two-state fit, named as such.
  const CliRun one = granlc("calibrate runs/run_mu0.1.h5 --out cal.h5");
  EXPECT_EQ(one.code, 2) << one.err;
  EXPECT_NE(one.err.find("granlc calibrate: error:"), std::string::npos) << one.err;
  EXPECT_FALSE(fs::exists(dir_ / "cal.h5"));
}
