// End-to-end tests of `granlc solve` (the built executable, GRANLC_BINARY), run in a
// private temporary directory:
//   * a steady equilibrium solve (J = 0, constant D_r) reproduces the worked number of
//     docs/model.md §2.1 (α = 5, φ = 0.6 spheroids: S2 = 0.933671, S4 = 0.796261) on its one
//     JSON line, and the output file carries the configuration in /config;
//   * an under-resolved L is reported as a warning, not an error;
//   * invalid input exits with status 2, prints exactly one line on stderr naming the
//     offending parameter and the allowed range, and leaves no file (output or temporary).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <cmath>

#include <nlohmann/json.hpp>

#include "io/H5Input.hpp"
#include "tests/support/CliHarness.hpp"

using granlc::testsupport::CliRun;
using granlc::testsupport::slurp;
using granlc::testsupport::lines;
using granlc::testsupport::contains;

namespace fs = std::filesystem;

namespace {

class SolveCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "granlc-solve-cli-XXXXXX").string();
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
    // Capture files live outside the run directory, so that the directory shows exactly
    // what granlc left behind.
    std::string cap = (fs::temp_directory_path() / "granlc-solve-cap-XXXXXX").string();
    ASSERT_NE(::mkdtemp(cap.data()), nullptr);
    cap_ = cap;
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
    fs::remove_all(cap_, ec);
  }

  CliRun run(const std::string& args) {
    const std::string cmd = "cd '" + dir_.string() + "' && '" GRANLC_BINARY "' solve " + args + " >'" +
                            (cap_ / "stdout").string() + "' 2>'" + (cap_ / "stderr").string() + "'";
    const int status = std::system(cmd.c_str());
    CliRun r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(cap_ / "stdout");
    r.err = slurp(cap_ / "stderr");
    return r;
  }

  std::vector<std::string> entries() const {
    std::vector<std::string> v;
    for (const auto& e : fs::directory_iterator(dir_)) v.push_back(e.path().filename().string());
    return v;
  }

  fs::path dir_, cap_;
};

TEST_F(SolveCliTest, EquilibriumWorkedNumberAndConfigInFile) {
  const CliRun r = run("--drive none --diffusivity constant --dr 0.1 --L 48 --json --out X.h5");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto outLines = lines(r.out);
  ASSERT_EQ(outLines.size(), 1u) << r.out;
  const nlohmann::json j = nlohmann::json::parse(outLines[0]);
  EXPECT_EQ(j.at("status"), "steady");
  EXPECT_EQ(j.at("L"), 48);
  // docs/model.md §2.1 worked numbers (derived in §4.1, §4.3) (self-consistent Maier–Saupe, 6 digits quoted).
  EXPECT_NEAR(j.at("S2").get<double>(), 0.933671, 1e-6);
  EXPECT_NEAR(j.at("S4").get<double>(), 0.796261, 1e-6);
  EXPECT_NEAR(j.at("U2").get<double>(), 14.4094, 1e-4);
  EXPECT_NEAR(j.at("U4").get<double>(), 0.889899, 1e-6);
  EXPECT_NEAR(j.at("S2eq").get<double>(), 0.933671, 1e-6);
  EXPECT_NEAR(j.at("eta_deg").get<double>(), 0.0, 1e-6);  // the director stays at the start (x)

  const fs::path file = dir_ / "X.h5";
  ASSERT_TRUE(fs::exists(file));
  EXPECT_EQ(entries(), std::vector<std::string>{"X.h5"});
  granlc::io::H5Input in(file.string());
  ASSERT_TRUE(in.isGroup("/config"));
  EXPECT_EQ(in.attributeString("/config", "command"), "solve");
  EXPECT_EQ(in.attributeString("/config", "drive"), "none");
  EXPECT_EQ(in.attributeString("/config", "diffusivity"), "constant");
  EXPECT_DOUBLE_EQ(in.attributeDouble("/config", "dr"), 0.1);
  EXPECT_EQ(in.attributeInt("/config", "L"), 48);
  EXPECT_DOUBLE_EQ(in.attributeDouble("/config", "alpha"), 5.0);
  EXPECT_DOUBLE_EQ(in.attributeDouble("/config", "phi"), 0.6);
  EXPECT_EQ(in.attributeString("/config", "shape"), "spheroid");
  EXPECT_EQ(in.attributeString("/solution", "status"), "steady");
  EXPECT_EQ(in.attributeInt("/solution", "L"), 48);
  // The file and the summary report the same solution.
  EXPECT_DOUBLE_EQ(in.readDouble("/observables/S2"), j.at("S2").get<double>());
  const auto c = in.readDoubles("/solution/coefficients");
  EXPECT_EQ(c.size(), 625u);  // (L/2 + 1)² coefficients of the reflection-symmetric basis
  EXPECT_NEAR(in.readDouble("/observables/normalisation"), 1.0, 1e-12);
}

// An explicitly under-resolved truncation (docs/model.md §2.6: L = 32 is under-resolved for
// α = 5, φ = 0.6; f is slightly negative near 90° from the director) is a warning, not a
// failure: exit 0, the tail and the negative minimum reported, the file written.
TEST_F(SolveCliTest, UnderResolvedTruncationIsAWarning) {
  const CliRun r = run("--drive none --diffusivity constant --dr 0.1 --L 32 --linear-solver gmres --json --out U.h5");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto outLines = lines(r.out);
  ASSERT_EQ(outLines.size(), 1u) << r.out;
  const nlohmann::json j = nlohmann::json::parse(outLines[0]);
  EXPECT_EQ(j.at("status"), "steady");
  EXPECT_GT(j.at("tail").get<double>(), 1e-8);
  EXPECT_LT(j.at("f_min").get<double>(), 0.0);
  EXPECT_TRUE(contains(r.err, "under-resolved")) << r.err;
  EXPECT_TRUE(contains(r.err, "negative f")) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "U.h5"));
}

// A loose tail tolerance leaves an oscillating f̄ that the 2D-projection quadrature cannot
// integrate: the solve must still succeed, with the projection reported as missing.
TEST_F(SolveCliTest, LooseTailToleranceStillWritesTheSteadyState) {
  const CliRun r = run("--tail-tol 1e-2 --out loose.h5");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "loose.h5"));
  if (contains(r.err, "2D projection not computed")) {
    granlc::io::H5Input in((dir_ / "loose.h5").string());
    const auto g = in.readDoubles("/projection2d/g");
    ASSERT_FALSE(g.empty());
    EXPECT_TRUE(std::isnan(g[0]));
  }
}

struct BadInput {
  std::string args;                    // flags (a TOML file is written when toml is non-empty)
  std::vector<std::string> mustName;   // substrings the one stderr line must contain
  std::string toml;
};

TEST_F(SolveCliTest, BadInputExitsTwoWithOneLineAndNoFiles) {
  const std::vector<BadInput> cases = {
      {"--phi 1.2", {"phi", "(0, 1)", "1.2"}, ""},
      {"--phi 0", {"phi", "(0, 1)"}, ""},
      {"--alpha 0.5", {"alpha", "in [1, 100]", "0.5"}, ""},
      {"--L 7", {"L", "even", "7"}, ""},
      {"--L 1", {"L", "1"}, ""},
      {"--dr 0 --diffusivity constant", {"dr", "> 0"}, ""},
      {"--kernel foo", {"kernel", "foo", "spheroid-bp"}, ""},
      {"--drive bar", {"drive", "bar", "jeffery"}, ""},
      {"", {"foo", "unknown"}, "alpha = 5.0\nfoo = 3\n"},
      {"", {"cfg.toml"}, "phi = = 0.5\n[[ broken\n"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args.empty() ? c.toml : c.args);
    std::string args = c.args;
    // The config file lives outside the run directory, so the directory must stay empty.
    if (!c.toml.empty()) {
      std::ofstream(cap_ / "cfg.toml") << c.toml;
      args += " --config '" + (cap_ / "cfg.toml").string() + "'";
    }
    const CliRun r = run(args + " --json --out X.h5");
    EXPECT_EQ(r.code, 2) << r.err;
    const auto errLines = lines(r.err);
    ASSERT_EQ(errLines.size(), 1u) << r.err;
    for (const auto& s : c.mustName) EXPECT_TRUE(contains(errLines[0], s)) << errLines[0] << " lacks " << s;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_TRUE(entries().empty()) << "left behind: " << (entries().empty() ? "" : entries()[0]);
  }
}

}  // namespace
