// End-to-end tests of `granlc map` (the built executable), each in a private directory:
//   * bad input (an empty or reversed range, a grid outside the table's range, a table of
//     the other shape) exits 2 with one line on stderr naming the parameter, before any
//     solve, and leaves no file;
//   * SIGINT during a map exits 130, keeps the finished rows in <out>.partial.h5 and writes
//     no --out; the same command then resumes ("resuming ... rows done"), and its map
//     equals the one of an uninterrupted run.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "io/H5Input.hpp"
#include "tests/support/CliHarness.hpp"
#include "tests/support/Subprocess.hpp"

using namespace granlc::testsupport;
namespace fs = std::filesystem;

namespace {

const std::string kTable = std::string(GRANLC_SOURCE_DIR) + "/data/calibration-spheroids.h5";

class MapCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = makeTempDir("granlc-map-cli");
    cap_ = makeTempDir("granlc-map-cap");
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
    fs::remove_all(cap_, ec);
  }
  CliRun map(const std::string& args) {
    return shell("cd " + quoted(dir_) + " && " + GRANLC_BINARY + " map --calibration " + quoted(fs::path(kTable)) + " " + args, cap_);
  }
  fs::path dir_, cap_;
};

TEST_F(MapCliTest, BadInputIsOneLineNamingTheParameterAndNoFile) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"--alpha 3:2:4", "alpha"},         {"--alpha ''", "alpha"},          {"--alpha 2:9:4", "alpha"},
      {"--mu 1:0.1:4", "mu"},             {"--mu 0:1:4", "mu"},             {"--mu 0.1:200:3", "mu"},
      {"--shape rod", "shape"},           {"--threads 0", "threads"},       {"--l-max 25", "l-max"},
      {"--mu 0.01:1:1e12", "mu"}};
  for (const auto& [args, name] : cases) {
    SCOPED_TRACE(args);
    const auto t0 = std::chrono::steady_clock::now();
    const CliRun r = map(args + " --out m.h5");
    EXPECT_EQ(r.code, 2);
    const auto l = lines(r.err);
    ASSERT_EQ(l.size(), 1u) << r.err;
    EXPECT_TRUE(contains(l[0], name)) << l[0];
    EXPECT_TRUE(fs::is_empty(dir_)) << "files left behind";
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
  }
}

TEST_F(MapCliTest, InterruptedMapKeepsFinishedRowsAndResumesToTheSameMap) {
  const std::string grid = "--alpha 1.5:3:6 --mu 0.001:100:10 --threads 1";
  ASSERT_EQ(map(grid + " --out whole.h5 --quiet").code, 0);

  ChildProcess child;
  RunOptions opt;
  opt.cwd = dir_;
  child.start({GRANLC_BINARY, "map", "--calibration", kTable, "--alpha", "1.5:3:6", "--mu", "0.001:100:10",
               "--threads", "1", "--out", "m.h5"},
              opt);
  const fs::path partial = dir_ / "m.h5.partial.h5";
  while (!fs::exists(partial) && child.running() && child.elapsed() < 60) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_TRUE(fs::exists(partial)) << "no partial file while the map ran";
  child.sendSignal(SIGINT);
  const ProcessResult stopped = child.wait();
  if (stopped.exitCode == 0) GTEST_SKIP() << "the map finished before the signal arrived";
  EXPECT_EQ(stopped.exitCode, 130) << stopped.err;
  EXPECT_TRUE(contains(stopped.err, "partial.h5")) << stopped.err;
  EXPECT_FALSE(fs::exists(dir_ / "m.h5"));
  ASSERT_TRUE(fs::exists(partial));

  const CliRun resumed = map(grid + " --out m.h5");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_TRUE(contains(resumed.out + resumed.err, "resuming")) << resumed.err;
  EXPECT_FALSE(fs::exists(partial)) << "the partial file outlived the finished map";
  granlc::io::H5Input a((dir_ / "whole.h5").string()), b((dir_ / "m.h5").string());
  for (const char* q : {"/map/up/S2", "/map/up/eta_deg", "/map/down/S2", "/map/up/Pi"}) {
    const auto x = a.readDoubles(q), y = b.readDoubles(q);
    ASSERT_EQ(x.size(), y.size());
    for (std::size_t k = 0; k < x.size(); ++k)
      EXPECT_TRUE((x[k] != x[k] && y[k] != y[k]) || x[k] == y[k]) << q << "[" << k << "] " << x[k] << " vs " << y[k];
  }
  EXPECT_EQ(a.readInts("/map/state"), b.readInts("/map/state"));
}

}  // namespace
