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
// stage of the checkpoint left behind), are printed. Each test makes its own reference (a
// run is bitwise reproducible for one build) and starts again if the binary is rebuilt
// while it runs.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <fstream>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/H5Diff.hpp"
#include "tests/support/Subprocess.hpp"

namespace {

namespace fs = std::filesystem;
using granlc::testsupport::ChildProcess;
using granlc::testsupport::ProcessResult;
using granlc::testsupport::RunOptions;
using granlc::testsupport::commandLine;
using granlc::testsupport::runProcess;

// The run: N = 150 spheres, one thread, compression (≈ 15 000 steps) then shear to strain 8
// (≈ 110 000 steps in all), a checkpoint every 0.05 s of wall time; ≈ 6 s on this machine
// when idle (≈ 13 s with both cores busy).
const std::vector<std::string> kRun = {"dem",          "--shape",     "sphere",        "--grains",
                                       "150",          "--threads",   "1",             "--strain-end",
                                       "8",            "--strain-stats", "4",       "--snapshots",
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

// A numeric dataset read with h5dump (full precision); empty on failure.
std::vector<double> h5Doubles(const fs::path& file, const std::string& dataset) {
  const ProcessResult r =
      runProcess({"/usr/bin/h5dump", "-m", "%.17g", "-d", dataset, file.string()}, options(fs::path(), 60));
  std::vector<double> v;
  const auto data = r.out.find("DATA {");
  if (r.exitCode != 0 || data == std::string::npos) return v;
  static const std::regex item(R"(\(\d+(?:,\d+)*\):\s*([^\n]*))");
  const std::string body = r.out.substr(data + 6);
  for (std::sregex_iterator it(body.begin(), body.end(), item), end; it != end; ++it) {
    std::stringstream ss((*it)[1].str());
    for (std::string tok; std::getline(ss, tok, ',');)
      if (tok.find_first_of("0123456789") != std::string::npos) v.push_back(std::stod(tok));
  }
  return v;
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

// The binary's identity: a rebuild during a test (bitwise reproducibility holds for one
// build) starts the test again.
struct BinaryId {
  dev_t dev = 0;
  ino_t ino = 0;
  off_t size = 0;
  long long mtimeNs = 0;
  bool operator==(const BinaryId& o) const {
    return dev == o.dev && ino == o.ino && size == o.size && mtimeNs == o.mtimeNs;
  }
};

BinaryId binaryId() {
  BinaryId id;
  struct stat st {};
  if (::stat(GRANLC_BINARY, &st) != 0) return id;
  id.dev = st.st_dev;
  id.ino = st.st_ino;
  id.size = st.st_size;
  id.mtimeNs = static_cast<long long>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec;
  return id;
}

// The uninterrupted reference run.
struct Reference {
  fs::path dir, file;
  double seconds = 0;
  long long steps = 0;
  double compressionFraction = 0.1;  // of the steps: relaxation + compression (from /timeseries)
  double startup = 0.08;              // seconds of a session before it steps (--stop-after-steps 1)
  std::string error;
};

Reference makeReference() {
  Reference r;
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
  if (r.steps <= 0) r.error = "no /run/steps in " + r.file.string();
  // dt is constant: the time at the first shear sample over the final time is the fraction
  // of the steps spent before the shear.
  const auto stage = h5Doubles(r.file, "/timeseries/stage"), time = h5Doubles(r.file, "/timeseries/time");
  if (stage.size() == time.size() && !time.empty() && time.back() > 0)
    for (std::size_t i = 0; i < stage.size(); ++i)
      if (stage[i] >= 2) {
        r.compressionFraction = time[i] / time.back();
        break;
      }
  // The start-up cost of a session: a run stopped after its first step.
  {
    auto one = argvOf(r.dir / "one.h5", {});
    one.insert(one.end() - 2, {"--stop-after-steps", "1"});
    const ProcessResult q = runProcess(one, options(r.dir));
    if (q.exitCode == 130) r.startup = std::max(r.startup, q.seconds);
  }
  std::printf("reference: %s\n  %.2f s, %lld steps (%.0f %% before the shear), start-up %.3f s, left: %s\n",
              commandLine(argv).c_str(), r.seconds, r.steps, 100 * r.compressionFraction, r.startup,
              joined(entries(r.dir)).c_str());
  return r;
}

struct Outcome {
  int kills = 0, beforeFirstCheckpoint = 0, noNewCheckpoint = 0, relax = 0, compression = 0, shear = 0, tmpLeft = 0;
  bool finished = false;              // the final session wrote the output
  std::vector<std::string> failures;  // reported by the caller (unless the binary was rebuilt meanwhile)
};

// A check of one interrupted session: "" if it behaved, else what was wrong.
using CheckStop = std::function<std::string(const ProcessResult&, const fs::path& dir)>;

// Runs sessions of the run in `dir`, interrupting each with `sig` after a delay, `count`
// times, then one session to the end.
Outcome interruptAndFinish(const Reference& ref, const fs::path& dir, int sig, int count, std::uint32_t seed,
                           double minDelay, const CheckStop& checkStop) {
  const fs::path out = dir / "run.h5", ck = dir / "run.h5.checkpoint.h5";
  std::mt19937 rng(seed);
  // Kill targets, as sorted fractions of the whole run's steps: the first tenth of the
  // interruptions within the first 0.06 s of a session (at a fresh start: before the first
  // checkpoint is written), a third of the rest in relaxation + compression, the others in
  // the shear.
  const int early = count / 10, inCompression = (count - early) / 3;
  const double fc = ref.compressionFraction;
  std::uniform_real_distribution<double> compression(0.0, fc), shear(fc, 0.97), earlyDelay(0.0, 0.06);
  std::vector<double> targets;
  for (int k = 0; k < count - early; ++k) targets.push_back(k < inCompression ? compression(rng) : shear(rng));
  std::sort(targets.begin(), targets.end());
  targets.insert(targets.begin(), static_cast<std::size_t>(early), -1.0);  // -1: an early kill
  std::uniform_real_distribution<double> jitter(0.0, 0.05);
  const double stepsPerSecond = static_cast<double>(ref.steps) / ref.seconds;
  const double startup = ref.startup;
  Outcome o;
  long long lastStep = -1;
  std::set<std::string> tmps;
  for (int k = 0; k < count; ++k) {
    const bool resume = fs::exists(ck);
    const long long atStep = resume ? h5Int(ck, "/state/counter_step") : 0;
    const double target = targets[static_cast<std::size_t>(k)] * static_cast<double>(ref.steps);
    // The delay that reaches the target at the reference's speed, but at most half of the
    // time the rest of the run would take (the machine's speed varies: the session must not
    // finish before it is interrupted).
    const double remaining = static_cast<double>(ref.steps - atStep) / stepsPerSecond;
    const double toTarget = std::max(0.0, target - static_cast<double>(atStep)) / stepsPerSecond + jitter(rng);
    const double delay = std::max(minDelay, target < 0 ? earlyDelay(rng) : startup + std::min(toTarget, 0.5 * remaining));
    const auto argv = argvOf(out, resume ? ck : fs::path());
    ChildProcess c;
    c.start(argv, options(dir));
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(delay);
    while (std::chrono::steady_clock::now() < deadline && c.running())
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    const bool sent = c.sendSignal(sig, sig == SIGKILL);
    const ProcessResult r = c.wait();
    if (!sent) {
      o.failures.push_back("session " + std::to_string(k + 1) + " ended before its " + ::strsignal(sig) + " after " +
                           std::to_string(delay) + " s: " + r.describe() + "\n  " + commandLine(argv) + "\n" + r.err);
      return o;
    }
    ++o.kills;
    const std::string bad = checkStop(r, dir);
    if (!bad.empty()) o.failures.push_back("session " + std::to_string(k + 1) + ": " + bad + "\n  " + commandLine(argv));
    // Where the kill fell: the checkpoint left behind (stage 0 relax, 1 compression, 2 shear).
    const long long step = fs::exists(ck) ? h5Int(ck, "/state/counter_step") : -1;
    const long long stage = fs::exists(ck) ? h5Int(ck, "/state/counter_stage") : -1;
    if (step < 0)
      ++o.beforeFirstCheckpoint;
    else if (stage == 0)
      ++o.relax;
    else if (stage == 1)
      ++o.compression;
    else
      ++o.shear;
    if (step == lastStep) ++o.noNewCheckpoint;
    lastStep = step;
    // The temporaries a killed session leaves (SIGKILL cannot clean up) stay: the next
    // sessions must not be disturbed by them.
    for (const auto& e : entries(dir))
      if (e.find(".tmp.") != std::string::npos) tmps.insert(e);
    o.tmpLeft = static_cast<int>(tmps.size());
    std::printf("  %s %2d after %.3f s (%s%s): %s; checkpoint step %lld stage %lld; dir: %s\n", ::strsignal(sig),
                k + 1, delay, resume ? "resumed at step " : "fresh", resume ? std::to_string(atStep).c_str() : "",
                r.describe().c_str(), step, stage, joined(entries(dir)).c_str());
    std::fflush(stdout);
  }
  const bool resume = fs::exists(ck);
  const auto argv = argvOf(out, resume ? ck : fs::path());
  const ProcessResult fin = runProcess(argv, options(dir));
  std::printf("  final session (%s): %s in %.2f s; dir: %s\n", resume ? "resumed" : "fresh", fin.describe().c_str(),
              fin.seconds, joined(entries(dir)).c_str());
  o.finished = fin.exitCode == 0 && fs::exists(out);
  if (!o.finished) o.failures.push_back("final session: " + fin.describe() + "\n  " + commandLine(argv) + "\n" + fin.err);
  if (fs::exists(ck)) o.failures.push_back("the checkpoint is still there after the run finished");
  return o;
}

// Runs the scenario against a fresh reference; starts again (at most twice) when the binary
// is rebuilt meanwhile.
void scenario(const char* what, int sig, int count, std::uint32_t seed, double minDelay, const CheckStop& checkStop) {
  for (int attempt = 0; attempt < 3; ++attempt) {
    ASSERT_TRUE(binaryReady()) << "no binary at " GRANLC_BINARY;
    const BinaryId id = binaryId();
    const auto t0 = std::chrono::steady_clock::now();
    const Reference ref = makeReference();
    const fs::path dir = makeTempDir("granlc-fault-resume");
    Outcome o;
    std::string diffs;
    std::vector<std::string> compared;
    if (ref.error.empty()) {
      o = interruptAndFinish(ref, dir, sig, count, seed, minDelay, checkStop);
      if (o.finished) diffs = granlc::testsupport::h5Differences(ref.file, dir / "run.h5", compared);
    }
    std::error_code ec;
    if (!(binaryId() == id)) {
      std::printf("the binary was rebuilt during the test: starting again\n");
      fs::remove_all(ref.dir, ec);
      fs::remove_all(dir, ec);
      continue;
    }
    ASSERT_TRUE(ref.error.empty()) << ref.error;
    for (const auto& f : o.failures) ADD_FAILURE() << f;
    EXPECT_EQ(o.kills, count);
    if (o.finished) {
      std::printf("compared bitwise (h5diff -r): %s\n", joined(compared).c_str());
      EXPECT_GE(compared.size(), 5u);
      EXPECT_EQ(diffs, "") << "the resumed run differs from the uninterrupted reference:\n" << diffs;
    }
    std::printf(
        "%d %s: %d before the first checkpoint, %d in relaxation, %d in compression, %d in shear (stage of the "
        "checkpoint left); %d without a new checkpoint; %d temporaries left by killed sessions; %.1f s in all\n",
        o.kills, what, o.beforeFirstCheckpoint, o.relax, o.compression, o.shear, o.noNewCheckpoint, o.tmpLeft,
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    fs::remove_all(ref.dir, ec);
    if (!::testing::Test::HasFailure()) fs::remove_all(dir, ec);
    else std::printf("kept for inspection: %s\n", dir.c_str());
    return;
  }
  FAIL() << "the binary kept changing during the test";
}

}  // namespace

TEST(FaultResume, SigkillAtTwentyRandomMomentsResumesBitwise) {
  scenario("SIGKILLs", SIGKILL, 20, 20240611u, 0.0, [](const ProcessResult& r, const fs::path&) {
    return r.signal == SIGKILL ? std::string() : "not killed by SIGKILL: " + r.describe() + "\n" + r.err;
  });
}

TEST(FaultResume, SigtermAtRandomMomentsResumesBitwise) {
  // SIGTERM from 0.3 s on: the handlers are installed during start-up.
  scenario("SIGTERMs", SIGTERM, 5, 777u, 0.3, [](const ProcessResult& r, const fs::path& dir) {
    std::string bad;
    if (r.exitCode != 130) bad += "exit status " + r.describe() + " (expected exit 130); ";
    if (r.err.find("stopped by signal") == std::string::npos) bad += "no 'stopped by signal' message; ";
    if (fs::exists(dir / "run.h5")) bad += "an output file was left; ";
    if (!fs::exists(dir / "run.h5.checkpoint.h5")) bad += "no checkpoint was written; ";
    for (const auto& e : entries(dir))
      if (e.find(".tmp.") != std::string::npos) bad += "a temporary " + e + " was left; ";
    if (!bad.empty()) bad += "\n" + r.err;
    return bad;
  });
}
