// granlc sweep (cli/SweepCommand.cpp, calibration/SweepPlan.hpp): grid and rank
// assignment, the Slurm script, `mpirun -n 2` over 4 tiny points, and a sweep killed midway
// that resumes without redoing finished points. The runs are tiny `granlc dem` runs
// (150 spheres, strain 0.3; ~1 s each).
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "calibration/SweepPlan.hpp"
#include "core/Error.hpp"
#include "tests/support/CliHarness.hpp"

using granlc::testsupport::slurp;

namespace fs = std::filesystem;
using granlc::calibration::SweepPlan;

namespace {

// The JSON summary: the last non-empty line of stdout.
nlohmann::json lastJson(std::string s) {
  while (!s.empty() && s.back() == '\n') s.pop_back();
  const auto nl = s.rfind('\n');
  return nlohmann::json::parse(nl == std::string::npos ? s : s.substr(nl + 1));
}

const std::string kTiny =
    " --mus 0,0.1,0.5,1 --grains 150 --strain-end 0.3 --strain-stats 0.1 --snapshots 10 --dem-args '--skin 0.2'";

class SweepTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "granlc-sweep-XXXXXX").string();
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  int sh(const std::string& cmd) {
    const int st = std::system(("cd '" + dir_.string() + "' && " + cmd).c_str());
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  }
  fs::path dir_;
};
}  // namespace

TEST(SweepPlan, GridAndRanks) {
  const SweepPlan plan({1.0, 3.0}, {0.0, 0.1, 1.0}, "d");
  ASSERT_EQ(plan.points().size(), 6u);
  EXPECT_EQ(plan.points()[4].file, "d/alpha3_mu0.1.h5");
  EXPECT_DOUBLE_EQ(plan.points()[4].alpha, 3.0);
  const auto r0 = plan.pointsOfRank(0, 4), r1 = plan.pointsOfRank(1, 4);
  ASSERT_EQ(r0.size(), 2u);
  EXPECT_EQ(r0[1].index, 4u);
  ASSERT_EQ(r1.size(), 2u);
  EXPECT_EQ(plan.pointsOfRank(3, 4).size(), 1u);
  EXPECT_THROW(SweepPlan({0.5}, {0.0}, "d"), granlc::ParameterError);
  EXPECT_THROW(SweepPlan({1.0}, {0.1, 0.1}, "d"), granlc::ParameterError);
  EXPECT_FALSE(SweepPlan::finished("/nonexistent/file.h5"));
}

TEST_F(SweepTest, WritesASlurmJobArrayScript) {
  ASSERT_EQ(sh("'" GRANLC_BINARY "' sweep --alphas 1,3 --mus 0,0.1,1 --slurm job.sh --quiet --out s.h5"), 0);
  const std::string s = slurp(dir_ / "job.sh");
  std::printf("%s", s.c_str());
  EXPECT_NE(s.find("#SBATCH --array=0-5"), std::string::npos);
  EXPECT_NE(s.find("--point \"${SLURM_ARRAY_TASK_ID}\""), std::string::npos);
  EXPECT_TRUE(fs::exists(dir_ / "job.sh.toml"));
  EXPECT_FALSE(fs::exists(dir_ / "sweep"));  // nothing run
}

TEST_F(SweepTest, MpirunWithTwoRanksFinishesFourPoints) {
  if (std::system("command -v mpirun >/dev/null 2>&1") != 0) GTEST_SKIP() << "no mpirun";
  const auto t0 = std::chrono::steady_clock::now();
  const int code = sh("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 "
                      "mpirun -n 2 '" GRANLC_BINARY "' sweep" + kTiny + " --json --out sweep.h5 >out.txt 2>err.txt");
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string out = slurp(dir_ / "out.txt"), err = slurp(dir_ / "err.txt");
  std::printf("mpirun -n 2: exit %d in %.1f s\n%s", code, sec, err.c_str());
  ASSERT_EQ(code, 0) << err;
  for (const char* m : {"0", "0.1", "0.5", "1"})
    EXPECT_TRUE(SweepPlan::finished((dir_ / "sweep" / (std::string("alpha1_mu") + m + ".h5")).string())) << m;
  // every rank prints its own summary line, in either order: rank 0's has the totals
  nlohmann::json j, j1;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] != '{') continue;
    const auto k = nlohmann::json::parse(line);
    (k.contains("ranks") ? j : j1) = k;
  }
  ASSERT_TRUE(j.contains("ranks")) << out;
  EXPECT_EQ(j.at("ranks"), 2);
  EXPECT_EQ(j.at("ran"), 4);
  EXPECT_EQ(j.at("skipped"), 0);
  ASSERT_TRUE(j1.contains("rank")) << out;
  EXPECT_EQ(j1.at("rank"), 1);
  EXPECT_NE(err.find("[rank 1]"), std::string::npos);  // rank 1 ran its own points
  EXPECT_TRUE(fs::exists(dir_ / "sweep.h5"));
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
}

TEST_F(SweepTest, KilledSweepResumesWithoutRedoingFinishedPoints) {
  // Start a single-process sweep in its own process group; kill it (and its running
  // granlc dem child) as soon as the first point is finished.
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    setpgid(0, 0);
    if (chdir(dir_.c_str()) != 0) _exit(99);
    execl("/bin/sh", "sh", "-c", ("exec '" GRANLC_BINARY "' sweep" + kTiny + " --out sweep.h5 >first.txt 2>&1").c_str(),
          static_cast<char*>(nullptr));
    _exit(98);
  }
  setpgid(pid, pid);
  const fs::path first = dir_ / "sweep" / "alpha1_mu0.h5";
  const auto t0 = std::chrono::steady_clock::now();
  while (!SweepPlan::finished(first.string()) && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(SweepPlan::finished(first.string()));
  ::kill(-pid, SIGKILL);
  int st = 0;
  waitpid(pid, &st, 0);
  int finishedBefore = 0;
  for (const char* m : {"0", "0.1", "0.5", "1"})
    finishedBefore += SweepPlan::finished((dir_ / "sweep" / (std::string("alpha1_mu") + m + ".h5")).string()) ? 1 : 0;
  const auto mtime = fs::last_write_time(first);
  std::printf("killed after %d finished point(s); sweep.h5 exists: %d\n", finishedBefore,
              static_cast<int>(fs::exists(dir_ / "sweep.h5")));
  ASSERT_LT(finishedBefore, 4) << "the sweep finished before it could be killed";
  EXPECT_FALSE(fs::exists(dir_ / "sweep.h5"));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const int code = sh("'" GRANLC_BINARY "' sweep" + kTiny + " --json --out sweep.h5 >out.txt 2>err.txt");
  const std::string out = slurp(dir_ / "out.txt"), err = slurp(dir_ / "err.txt");
  std::printf("resumed: exit %d\n%s", code, err.c_str());
  ASSERT_EQ(code, 0) << err;
  const nlohmann::json j = lastJson(out);
  EXPECT_EQ(j.at("skipped").get<int>(), finishedBefore);
  EXPECT_EQ(j.at("ran").get<int>(), 4 - finishedBefore);
  EXPECT_EQ(fs::last_write_time(first), mtime);  // not redone
  for (const char* m : {"0", "0.1", "0.5", "1"})
    EXPECT_TRUE(SweepPlan::finished((dir_ / "sweep" / (std::string("alpha1_mu") + m + ".h5")).string())) << m;
}
