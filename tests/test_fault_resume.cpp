// Crash-safety of `granlc dem` checkpoints, through the built binary only (GRANLC_BINARY as
// a subprocess, tests/support/Subprocess.hpp):
//   * SigkillAtTwentyRandomMomentsResumesBitwise: a small sphere run (one thread, a periodic
//     checkpoint every 0.05 s of wall time) is run once uninterrupted to a reference file;
//     then the same run is started (with --resume <out>.checkpoint.h5 once that exists) and
//     SIGKILLed at 20 random moments (seeded std::mt19937; the kill targets are spread over
//     the steps of the whole run, compression and shear), then allowed to finish. Every
//     group of the output except /config must equal the reference bit for bit (h5diff -r).
//   * SigtermAtRandomMomentsResumesBitwise: the same with 5 SIGTERMs; each must exit 130
//     with a checkpoint and no output file (no temporary either).
// The kills that fell before the first checkpoint existed, and in compression vs shear (the
// stage of the checkpoint left behind), are printed.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/Subprocess.hpp"

#ifndef GRANLC_BINARY
#define GRANLC_BINARY "/work/main/build/granlc"
#endif
#ifndef GRANLC_SOURCE_DIR
#define GRANLC_SOURCE_DIR "/work/main"
#endif

namespace {

namespace fs = std::filesystem;
using granlc::testsupport::ChildProcess;
using granlc::testsupport::ProcessResult;
using granlc::testsupport::RunOptions;
using granlc::testsupport::commandLine;
using granlc::testsupport::runProcess;

// The run: N = 150 spheres, one thread, strain 1.2 (compression then shear), a checkpoint
// every 0.05 s of wall time; ≈ 5–15 s on this machine.
const std::vector<std::string> kRun = {"dem",          "--shape",     "sphere",        "--grains",
                                       "150",          "--threads",   "1",             "--strain-end",
                                       "1.2",          "--strain-stats", "0.4",       "--snapshots",
                                       "40",           "--seed",      "11",            "--checkpoint-interval",
                                       "0.05",         "--quiet"};

fs::path makeTempDir(const std::string& stem) {
  std::string tmpl = (fs::temp_directory_path() / (stem + "-XXXXXX")).string();
  if (::mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp");
  return tmpl;
}

bool binaryReady() {
  for (int i = 0; i < 1800; ++i) {  // a rebuild may be under way: wait for the binary
    if (::access(GRANLC_BINARY, X_OK) == 0) {
      struct stat st {};
      if (::stat(GRANLC_BINARY, &st) == 0 && std::time(nullptr) - st.st_mtim.tv_sec >= 3) return true;
    }
    std::this_thread::sleep_for(std::chrono::seconds(1));
  }
  return false;
}

RunOptions options(const fs::path& cwd, double timeout = 300) {
  RunOptions o;
  o.cwd = cwd;
  o.timeoutSeconds = timeout;
  o.singleCpu = true;
  o.env = {"OMP_NUM_THREADS=1", "OMP_WAIT_POLICY=passive"};
  return o;
}

std::vector<std::string> argvOf(const fs::path& out, const fs::path& resume) {
  std::vector<std::string> a{GRANLC_BINARY};
  a.insert(a.end(), kRun.begin(), kRun.end());
  if (!resume.empty()) {
    a.push_back("--resume");
    a.push_back(resume.string());
  }
  a.push_back("--out");
  a.push_back(out.string());
  return a;
}

// An integer dataset of one element read with h5dump, or -1.
long long h5Int(const fs::path& file, const std::string& dataset) {
  const ProcessResult r = runProcess({"/usr/bin/h5dump", "-d", dataset, file.string()}, options(fs::path(), 30));
  if (r.exitCode != 0) return -1;
  static const std::regex value(R"(\(0\):\s*(-?[0-9]+))");
  std::smatch m;
  return std::regex_search(r.out, m, value) ? std::stoll(m[1]) : -1;
}

// The top-level groups of an HDF5 file (h5ls).
std::vector<std::string> topGroups(const fs::path& file) {
  const ProcessResult r = runProcess({"/usr/bin/h5ls", file.string()}, options(fs::path(), 30));
  std::vector<std::string> g;
  std::stringstream ss(r.out);
  for (std::string line; std::getline(ss, line);) {
    std::stringstream ls(line);
    std::string name, type;
    ls >> name >> type;
    if (type == "Group") g.push_back(name);
  }
  return g;
}

// h5diff -r of every top-level group except /config; "" when all are equal, else the
// differences (first lines of each).
std::string differences(const fs::path& ref, const fs::path& out, std::vector<std::string>& compared) {
  std::string diffs;
  const auto groups = topGroups(ref), outGroups = topGroups(out);
  if (groups != outGroups) {
    diffs += "different top-level groups:";
    for (const auto& g : groups) diffs += " " + g;
    diffs += " vs";
    for (const auto& g : outGroups) diffs += " " + g;
    diffs += "\n";
  }
  for (const auto& g : groups) {
    if (g == "config") continue;
    compared.push_back("/" + g);
    const ProcessResult r = runProcess({"/usr/bin/h5diff", "-r", ref.string(), out.string(), "/" + g, "/" + g},
                                       options(fs::path(), 120));
    if (r.exitCode != 0) {
      std::string head;
      std::stringstream ss(r.out + r.err);
      int n = 0;
      for (std::string line; std::getline(ss, line) && n < 40;)
        if (line.find("0 differences found") == std::string::npos) {
          head += "    " + line + "\n";
          ++n;
        }
      diffs += "/" + g + ": h5diff exit " + std::to_string(r.exitCode) + "\n" + head;
    }
  }
  return diffs;
}

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> v;
  for (const auto& e : fs::directory_iterator(dir)) v.push_back(e.path().filename().string());
  std::sort(v.begin(), v.end());
  return v;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : " ") + x;
  return s;
}

// The uninterrupted reference run (once per process).
struct Reference {
  fs::path dir, file;
  double seconds = 0;
  long long steps = 0;
  std::string error;
};

const Reference& reference() {
  static Reference ref = [] {
    Reference r;
    if (!binaryReady()) {
      r.error = "no binary at " GRANLC_BINARY;
      return r;
    }
    r.dir = makeTempDir("granlc-fault-resume-ref");
    r.file = r.dir / "ref.h5";
    const auto argv = argvOf(r.file, {});
    const ProcessResult p = runProcess(argv, options(r.dir));
    r.seconds = p.seconds;
    if (p.exitCode != 0) {
      r.error = commandLine(argv) + ": " + p.describe() + ": " + p.err;
      return r;
    }
    r.steps = h5Int(r.file, "/run/steps");
    std::printf("reference: %s\n  %.2f s, %lld steps, left: %s\n", commandLine(argv).c_str(), r.seconds, r.steps,
                joined(entries(r.dir)).c_str());
    return r;
  }();
  return ref;
}

struct KillStats {
  int kills = 0, beforeFirstCheckpoint = 0, noNewCheckpoint = 0, relax = 0, compression = 0, shear = 0,
      tmpLeft = 0;
};

// Runs sessions of the run in `dir`, interrupting session k after delay(k) with `sig`, for
// `count` interruptions, then one session to the end. Checks each interrupted session with
// `checkStop` and returns the statistics.
template <class CheckStop>
KillStats interruptAndFinish(const fs::path& dir, int sig, int count, std::uint32_t seed, double minDelay,
                             const CheckStop& checkStop) {
  const Reference& ref = reference();
  const fs::path out = dir / "run.h5", ck = dir / "run.h5.checkpoint.h5";
  std::mt19937 rng(seed);
  // Kill targets: sorted fractions of the whole run's steps.
  std::uniform_real_distribution<double> frac(0.0, 0.97);
  std::vector<double> targets(static_cast<std::size_t>(count));
  for (double& t : targets) t = frac(rng);
  std::sort(targets.begin(), targets.end());
  std::uniform_real_distribution<double> jitter(0.0, 0.05);
  const double stepsPerSecond = static_cast<double>(ref.steps) / ref.seconds;
  const double startup = 0.08;  // seconds before a session steps (start-up, reading the checkpoint)
  KillStats st;
  long long lastStep = -1;
  for (int k = 0; k < count; ++k) {
    const bool resume = fs::exists(ck);
    const long long atStep = resume ? h5Int(ck, "/state/counter_step") : 0;
    const double target = targets[static_cast<std::size_t>(k)] * static_cast<double>(ref.steps);
    const double delay = std::max(minDelay, startup + std::max(0.0, target - static_cast<double>(atStep)) /
                                                          stepsPerSecond + jitter(rng));
    const auto argv = argvOf(out, resume ? ck : fs::path());
    ChildProcess c;
    c.start(argv, options(dir));
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(delay);
    while (std::chrono::steady_clock::now() < deadline && c.running())
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    const bool sent = c.sendSignal(sig, sig == SIGKILL);
    const ProcessResult r = c.wait();
    if (!sent) {
      ADD_FAILURE() << "session " << k << " ended before its " << ::strsignal(sig) << " after " << delay
                    << " s: " << r.describe() << "\n  " << commandLine(argv) << "\n" << r.err;
      return st;
    }
    ++st.kills;
    checkStop(r, argv, k);
    if (::testing::Test::HasFatalFailure()) return st;
    // Where the kill fell: the checkpoint left behind (stage 0 relax, 1 compression, 2 shear).
    const long long step = fs::exists(ck) ? h5Int(ck, "/state/counter_step") : -1;
    const long long stage = fs::exists(ck) ? h5Int(ck, "/state/counter_stage") : -1;
    if (step < 0)
      ++st.beforeFirstCheckpoint;
    else if (stage == 0)
      ++st.relax;
    else if (stage == 1)
      ++st.compression;
    else
      ++st.shear;
    if (step == lastStep) ++st.noNewCheckpoint;
    lastStep = step;
    for (const auto& e : entries(dir))
      if (e.find(".tmp.") != std::string::npos) ++st.tmpLeft;
    std::printf("  %s %2d after %.3f s (%s%s): %s; checkpoint step %lld stage %lld; dir: %s\n", ::strsignal(sig),
                k + 1, delay, resume ? "resumed at step " : "fresh", resume ? std::to_string(atStep).c_str() : "",
                r.describe().c_str(), step, stage, joined(entries(dir)).c_str());
    std::fflush(stdout);
    // Temporaries of a killed session are not reused; remove them (SIGKILL cannot clean up).
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().filename().string().find(".tmp.") != std::string::npos) fs::remove(e.path());
  }
  const bool resume = fs::exists(ck);
  const auto argv = argvOf(out, resume ? ck : fs::path());
  const ProcessResult fin = runProcess(argv, options(dir));
  std::printf("  final session (%s): %s in %.2f s; dir: %s\n", resume ? "resumed" : "fresh", fin.describe().c_str(),
              fin.seconds, joined(entries(dir)).c_str());
  EXPECT_EQ(fin.exitCode, 0) << commandLine(argv) << "\n" << fin.err;
  EXPECT_TRUE(fs::exists(out));
  EXPECT_FALSE(fs::exists(ck)) << "the checkpoint is deleted when the run finishes";
  return st;
}

void compareWithReference(const fs::path& out) {
  const Reference& ref = reference();
  ASSERT_TRUE(fs::exists(out));
  std::vector<std::string> compared;
  const std::string d = differences(ref.file, out, compared);
  std::printf("compared bitwise (h5diff -r): %s\n", joined(compared).c_str());
  EXPECT_GE(compared.size(), 5u);
  EXPECT_EQ(d, "") << "the resumed run differs from the uninterrupted reference:\n" << d;
}

void printStats(const KillStats& s, const char* what, double seconds) {
  std::printf(
      "%d %s: %d before the first checkpoint, %d in relaxation, %d in compression, %d in shear (stage of the "
      "checkpoint left); %d without a new checkpoint; %d temporaries left by killed sessions; %.1f s in all\n",
      s.kills, what, s.beforeFirstCheckpoint, s.relax, s.compression, s.shear, s.noNewCheckpoint, s.tmpLeft, seconds);
}

}  // namespace

TEST(FaultResume, SigkillAtTwentyRandomMomentsResumesBitwise) {
  const Reference& ref = reference();
  ASSERT_TRUE(ref.error.empty()) << ref.error;
  ASSERT_GT(ref.steps, 0);
  const auto t0 = std::chrono::steady_clock::now();
  const fs::path dir = makeTempDir("granlc-fault-resume-kill");
  const KillStats st = interruptAndFinish(dir, SIGKILL, 20, 20240611u, 0.0,
                                          [](const ProcessResult& r, const std::vector<std::string>& argv, int k) {
                                            EXPECT_EQ(r.signal, SIGKILL) << "session " << k << ": " << r.describe()
                                                                         << "\n  " << commandLine(argv) << "\n"
                                                                         << r.err;
                                          });
  EXPECT_EQ(st.kills, 20);
  compareWithReference(dir / "run.h5");
  printStats(st, "SIGKILLs", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  std::error_code ec;
  if (!HasFailure()) fs::remove_all(dir, ec);
}

TEST(FaultResume, SigtermAtRandomMomentsResumesBitwise) {
  const Reference& ref = reference();
  ASSERT_TRUE(ref.error.empty()) << ref.error;
  ASSERT_GT(ref.steps, 0);
  const auto t0 = std::chrono::steady_clock::now();
  const fs::path dir = makeTempDir("granlc-fault-resume-term");
  // SIGTERM from 0.3 s on: the handlers are installed during start-up.
  const KillStats st = interruptAndFinish(
      dir, SIGTERM, 5, 777u, 0.3, [&dir](const ProcessResult& r, const std::vector<std::string>& argv, int k) {
        EXPECT_EQ(r.exitCode, 130) << "session " << k << ": " << r.describe() << "\n  " << commandLine(argv) << "\n"
                                   << r.err;
        EXPECT_NE(r.err.find("stopped by signal"), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(dir / "run.h5")) << "session " << k << " left an output file";
        EXPECT_TRUE(fs::exists(dir / "run.h5.checkpoint.h5")) << "session " << k << " left no checkpoint";
        for (const auto& e : entries(dir))
          EXPECT_EQ(e.find(".tmp."), std::string::npos) << "session " << k << " left " << e;
      });
  EXPECT_EQ(st.kills, 5);
  compareWithReference(dir / "run.h5");
  printStats(st, "SIGTERMs", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  std::error_code ec;
  if (!HasFailure()) fs::remove_all(dir, ec);
}
