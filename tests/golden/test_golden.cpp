// Golden outputs: `granlc solve`, `equilibrium`, `calibrate` and short `dem` runs must give
// the files in tests/golden/ bit for bit (every dataset, every /config value; only wall
// times, the creation time, the version and the configuration's TOML text — which carries
// the help strings — are left out). They pin the behaviour of the code base across changes
// that must not change results (reorganisation, refactoring); a change that alters results
// on purpose regenerates them with scripts/regenerate-golden.sh and says why in its commit
// message.
//
// The DEM cases are the standard protocol at a small size: random insertion at phi 0.4
// with overlaps pushed apart (about 19 000 steps of dense contacts), then exactly 600 shear
// steps at constant volume, on two threads; spheres, spheroids and rods (the sphere and the
// shape force loops, the spheroid common normal and the superellipsoid contact).
// Comparison is by the HDF5 tools (tests/support/H5Diff.hpp), not by granlc's reader.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "tests/support/FakeRun.hpp"
#include "tests/support/H5Diff.hpp"
#include "tests/support/Subprocess.hpp"

namespace {

namespace fs = std::filesystem;
using granlc::testsupport::ProcessResult;
using granlc::testsupport::RunOptions;
using granlc::testsupport::runProcess;

struct GoldenCase {
  std::string name;                                  // tests/golden/<name>.h5
  std::vector<std::string> args;                     // after the binary; --out is appended
  std::function<void(const fs::path&)> makeInputs;   // writes the inputs into the run directory
};

// Test names and failure messages show the case's name.
void PrintTo(const GoldenCase& g, std::ostream* os) { *os << g.name; }

const std::string kSource = GRANLC_SOURCE_DIR;

std::vector<std::string> demArgs(const std::string& shape) {
  return {"dem",          "--shape",  shape,   "--alpha",       "1.5",      "--grains", "250",
          "--mode",       "volume",   "--phi", "0.4",           "--phi-insert", "0.4", "--shear-steps",
          "600",          "--snapshots", "5",  "--strain-stats", "0",       "--threads", "2",
          "--seed",       "3",        "--quiet"};
}

std::vector<double> kCalibrationMus() { return {0.0, 0.01, 0.05, 0.2, 1.0, 10.0}; }

std::vector<GoldenCase> cases() {
  std::vector<GoldenCase> c;
  c.push_back({"solve-uncalibrated", {"solve", "--alpha", "1.5", "--L", "24", "--quiet"}, nullptr});
  // The shipped table, copied into the run directory: the output records the table's path
  // as given, which must not depend on where the repository is checked out.
  c.push_back({"solve-calibrated",
               {"solve", "--calibration", "calibration-spheroids.h5", "--alpha", "3", "--mu", "0.3", "--L", "24",
                "--quiet"},
               [](const fs::path& dir) {
                 fs::copy_file(fs::path(kSource) / "data" / "calibration-spheroids.h5", dir / "calibration-spheroids.h5");
               }});
  c.push_back({"equilibrium", {"equilibrium", "--alpha", "3", "--quiet"}, nullptr});
  std::vector<std::string> cal{"calibrate"};
  for (std::size_t i = 0; i < kCalibrationMus().size(); ++i) cal.push_back("run" + std::to_string(i) + ".h5");
  for (const char* a : {"--kernel", "none", "--L", "24", "--compare-model", "false", "--quiet"}) cal.push_back(a);
  c.push_back({"calibrate-synthetic", cal,
               [](const fs::path& dir) { granlc::testsupport::fakeSeries(dir, kCalibrationMus()); }});
  for (const char* shape : {"sphere", "spheroid", "rod"})
    c.push_back({std::string("dem-") + shape, demArgs(shape), nullptr});
  return c;
}

// Left out of the comparison: wall times (datasets) and the attributes that name the build
// or the moment, or carry help text.
const std::vector<std::string> kVolatileDatasets{"seconds"};
const std::vector<std::string> kVolatileAttributes{"created_utc", "granlc_version", "config_toml"};

fs::path makeTempDir() {
  std::string tmpl = (fs::temp_directory_path() / "granlc-golden-XXXXXX").string();
  if (::mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp");
  return tmpl;
}

bool regenerating() {
  const char* v = std::getenv("GRANLC_REGENERATE_GOLDEN");
  return v != nullptr && std::string(v) == "1";
}

class Golden : public ::testing::TestWithParam<GoldenCase> {};

TEST_P(Golden, OutputEqualsTheGoldenFileBitForBit) {
  const GoldenCase& g = GetParam();
  const fs::path dir = makeTempDir();
  if (g.makeInputs) g.makeInputs(dir);
  std::vector<std::string> argv{GRANLC_BINARY};
  argv.insert(argv.end(), g.args.begin(), g.args.end());
  argv.insert(argv.end(), {"--out", "out.h5"});
  RunOptions o;
  o.cwd = dir;
  o.timeoutSeconds = 300;
  // Threads that sleep at barriers: a busy machine (ctest -j2) slows spinning ones 50-fold.
  o.env = {"OMP_WAIT_POLICY=passive"};
  const ProcessResult r = runProcess(argv, o);
  ASSERT_EQ(r.exitCode, 0) << r.describe() << "\n" << r.err;
  const fs::path golden = fs::path(kSource) / "tests" / "golden" / (g.name + ".h5");
  if (regenerating()) {
    fs::copy_file(dir / "out.h5", golden, fs::copy_options::overwrite_existing);
    std::printf("regenerated %s\n", golden.c_str());
  } else {
    ASSERT_TRUE(fs::exists(golden)) << golden << " is missing: scripts/regenerate-golden.sh writes it";
    std::vector<std::string> compared;
    const std::string diffs = granlc::testsupport::h5Differences(golden, dir / "out.h5", compared, kVolatileDatasets) +
                              granlc::testsupport::configDifferences(golden, dir / "out.h5", kVolatileAttributes);
    EXPECT_EQ(diffs, "") << "against " << golden;
    EXPECT_GE(compared.size(), 1u);
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
}

INSTANTIATE_TEST_SUITE_P(Outputs, Golden, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<GoldenCase>& i) {
                           std::string n = i.param.name;
                           for (auto& ch : n)
                             if (ch == '-') ch = '_';
                           return n;
                         });

// The comparison itself can fail: a file differing in one dataset value is reported.
TEST(GoldenComparison, DetectsAChangedValue) {
  const fs::path dir = makeTempDir();
  granlc::testsupport::fakeSeries(dir, {0.0, 1.0});
  std::vector<std::string> compared;
  EXPECT_EQ(granlc::testsupport::h5Differences(dir / "run0.h5", dir / "run0.h5", compared), "");
  compared.clear();
  const std::string d = granlc::testsupport::h5Differences(dir / "run0.h5", dir / "run1.h5", compared);
  EXPECT_NE(d.find("/observables"), std::string::npos) << d;
  EXPECT_NE(granlc::testsupport::configDifferences(dir / "run0.h5", dir / "run1.h5", {}), "");
  std::error_code ec;
  fs::remove_all(dir, ec);
}

}  // namespace
