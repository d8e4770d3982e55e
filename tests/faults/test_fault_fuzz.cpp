// A bounded fuzz of the numeric flags of every granlc subcommand, through the built binary
// only (GRANLC_BINARY, run as a subprocess: tests/support/Subprocess.hpp).
//
// For each subcommand a cheap valid base invocation is run once (it must succeed); the
// numeric parameters (float, int, list) are discovered from `granlc <cmd> --print-config`
// at test time, so a new parameter is fuzzed without editing this file. Every key gets the
// base invocation plus `--key V` for V in a fixed set of hostile spellings: nan, NaN, ±inf,
// 0, -0, 0.0, ±1e-320, 4.9e-324, ±1e308, 1e400, 0x10, 0x1p3, " 1", "1 ", "", "1e", "+",
// "--", "1,2", -1, 1e-300, 9e15, 1e6; ints also 2^31, -2^31-1, 1.5, 2^31-1, 2^63, 1e5, 1e6;
// lists also "1,nan", ",", "1,,2", "[1,2]", "1e400,1". dem always gets its cost limit,
// also through sweep's --dem-args: --max-steps 20000 when dem has that key, else
// --max-grain-steps 2000000 (the same for the base's 100 grains) when it has that one. Each run gets its own fresh directory
// and output path. The contract checked (docs/contract.md):
//   * the run ends (safety timeout 120 s; after the first hang 25 s) and takes at most
//     max(kSlowRun = 30 s, twice the command's base run): the cost limits, not the timeout,
//     must bound it (the slowest legitimate fuzzed run, calibrate with a large
//     --identified-ratio on the fixtures, takes 15 s on an idle 2-core machine and 21 s
//     when ctest runs heavy tests beside it; report's base run 27 s);
//   * the exit status is 0, 2 or 3 (never 4, 130, another code, or a signal; dem's
//     --stop-after-steps N > 0 is documented to exit 130 and is allowed to);
//   * after a non-zero exit there is no file at --out, no `<out>.tmp.*` and (drawing
//     commands) no CSV beside the image; after any exit no other stray file (dem may keep
//     its checkpoint on exit 3 / 130);
//   * exit 2: stderr is exactly one line starting `granlc <cmd>: error:`;
//   * exit 0: --out exists and (HDF5 commands) starts with the HDF5 signature.
// All violations are collected, printed as they happen, and reported at the end in one
// readable list grouped by command and cause.
//   FaultFuzz.EveryNumericFlagOfEveryCommand   the full fuzz (> 3000 runs, ≈ 6–8 min)
//   FaultFuzzSample.OneValueClassPerCommand    a few values per command (≈ 15 s)
// Environment: GRANLC_FUZZ_ONLY=solve,dem restricts the commands; GRANLC_FUZZ_KEEP=1 keeps
// the fixture directory; GRANLC_FUZZ_LOG=FILE also writes the violation list to FILE;
// GRANLC_FUZZ_BUDGET=SECONDS the wall-time budget (default 560; runs beyond it are skipped
// and reported as a failure). The children are pinned to one CPU.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/Subprocess.hpp"

namespace {

namespace fs = std::filesystem;
using granlc::testsupport::ProcessResult;
using granlc::testsupport::RunOptions;
using granlc::testsupport::commandLine;
using granlc::testsupport::runProcess;

constexpr double kSafetyTimeout = 120.0;  // seconds: the run is killed after this
constexpr double kLaterTimeout = 35.0;    // after kHangBudget hangs (keeps the test bounded; > kSlowRun)
constexpr int kHangBudget = 1;
constexpr double kSlowRun = 30.0;         // seconds: a run longer than this is a violation (2x the slowest)

// ---- the binary (it may be rebuilt while the tests run) ------------------------------

struct BinaryId {
  bool exists = false;
  dev_t dev = 0;
  ino_t ino = 0;
  off_t size = 0;
  long long mtimeNs = 0;
  bool operator==(const BinaryId& o) const {
    return exists == o.exists && dev == o.dev && ino == o.ino && size == o.size && mtimeNs == o.mtimeNs;
  }
};

BinaryId binaryId() {
  BinaryId id;
  struct stat st {};
  if (::stat(GRANLC_BINARY, &st) != 0 || !S_ISREG(st.st_mode) || ::access(GRANLC_BINARY, X_OK) != 0) return id;
  id.exists = true;
  id.dev = st.st_dev;
  id.ino = st.st_ino;
  id.size = st.st_size;
  id.mtimeNs = static_cast<long long>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec;
  return id;
}

// Waits until the binary exists and has not changed for `stableSeconds` (a link in
// progress); false after `maxSeconds`.
bool waitForBinary(double maxSeconds = 1800, double stableSeconds = 3) {
  const auto t0 = std::chrono::steady_clock::now();
  BinaryId last = binaryId();
  auto stableSince = std::chrono::steady_clock::now();
  while (true) {
    const BinaryId now = binaryId();
    if (!(now == last)) {
      last = now;
      stableSince = std::chrono::steady_clock::now();
    }
    const double stable = std::chrono::duration<double>(std::chrono::steady_clock::now() - stableSince).count();
    const long long ageNs =
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
            .count() -
        now.mtimeNs;
    if (now.exists && (stable >= stableSeconds || ageNs > static_cast<long long>(stableSeconds * 1e9))) return true;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > maxSeconds) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
}

int g_rebuildRetries = 0;

// Runs `granlc args...`; retried when the binary was missing, busy or replaced meanwhile.
ProcessResult granlc(const std::vector<std::string>& args, const RunOptions& opt) {
  std::vector<std::string> argv{GRANLC_BINARY};
  argv.insert(argv.end(), args.begin(), args.end());
  ProcessResult r;
  for (int attempt = 0; attempt < 6; ++attempt) {
    if (!waitForBinary()) break;
    const BinaryId before = binaryId();
    r = runProcess(argv, opt);
    const bool spawnProblem = r.spawnErrno == ETXTBSY || r.spawnErrno == ENOENT || r.spawnErrno == ENOEXEC ||
                              r.spawnErrno == EACCES;
    if (!spawnProblem && binaryId() == before) return r;
    ++g_rebuildRetries;
    std::fprintf(stderr, "[fault-fuzz] binary busy or replaced (%s); waiting and retrying\n", r.describe().c_str());
    std::this_thread::sleep_for(std::chrono::seconds(5));
  }
  return r;
}

RunOptions options(const fs::path& cwd, double timeout = kSafetyTimeout) {
  RunOptions o;
  o.cwd = cwd;
  o.timeoutSeconds = timeout;
  o.singleCpu = true;  // one core for the fuzz: the machine is shared
  o.env = {"OMP_NUM_THREADS=1", "OMP_WAIT_POLICY=passive"};
  return o;
}

std::string firstLine(const std::string& s) {
  const auto nl = s.find('\n');
  return nl == std::string::npos ? s : s.substr(0, nl);
}

std::vector<std::string> splitLines(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream ss(s);
  for (std::string l; std::getline(ss, l);) v.push_back(l);
  return v;
}

bool hasHdf5Signature(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  return in.gcount() == 8 && std::string(sig, 8) == std::string("\x89HDF\r\n\x1a\n", 8);
}

fs::path makeTempDir(const std::string& stem) {
  std::string tmpl = (fs::temp_directory_path() / (stem + "-XXXXXX")).string();
  if (::mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp");
  return tmpl;
}

// ---- parameters from --print-config ----------------------------------------------------

enum class Kind { Float, Int, List };

struct Param {
  std::string key;
  Kind kind;
  std::string value;  // the default as printed
};

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return {};
  const auto b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

// The numeric `key = value` lines of a --print-config output (strings and bools skipped).
std::vector<Param> numericParams(const std::string& toml) {
  std::vector<Param> params;
  for (const std::string& raw : splitLines(toml)) {
    const std::string line = trim(raw);
    if (line.empty() || line[0] == '#') continue;
    const auto eq = line.find(" = ");
    if (eq == std::string::npos) continue;
    const std::string key = trim(line.substr(0, eq)), value = trim(line.substr(eq + 3));
    if (value.empty() || value[0] == '"' || value == "true" || value == "false") continue;
    Kind kind;
    if (value[0] == '[') {
      kind = Kind::List;
    } else if (value.find_first_of(".eEni") != std::string::npos) {  // 1.0, 1e-08, nan, inf
      kind = Kind::Float;
    } else if (value.find_first_not_of("+-0123456789") == std::string::npos) {
      kind = Kind::Int;
    } else {
      continue;
    }
    params.push_back({key, kind, value});
  }
  return params;
}

// The hostile values of one kind.
std::vector<std::string> fuzzValues(Kind kind) {
  std::vector<std::string> v = {"nan",  "NaN",     "inf",    "-inf",   "0",      "-0",      "0.0",     "1e-320",
                                "-1e-320", "4.9e-324", "1e308", "-1e308", "1e400", "0x10",   "0x1p3",   " 1",
                                "1 ",   "",        "1e",     "+",      "--",     "1,2",     "-1",      "1e-300",
                                "9e15",   "1e6"};
  if (kind == Kind::Int) {
    for (const char* x : {"2147483648", "-2147483649", "1.5", "2147483647", "9223372036854775808", "100000", "1000000"})
      v.push_back(x);
  }
  if (kind == Kind::List) {
    for (const char* x : {"1,nan", ",", "1,,2", "[1,2]", "1e400,1"}) v.push_back(x);
  }
  return v;
}

// ---- fixtures and base invocations -------------------------------------------------------

struct CommandSpec {
  std::string name;
  std::vector<std::string> args;  // positionals and flags of the cheap valid base run (no --out)
  std::string outName;            // output file name inside the run's directory
  bool hdf5 = true;               // --out is an HDF5 file (else an image / HTML page)
  bool csvBeside = false;         // a CSV is written beside --out (drawing commands)
};

// Writes an axial von Mises in-plane histogram (angle_deg, density), 5° bins.
void writeHistogram(const fs::path& p) {
  std::ofstream f(p);
  f << "angle_deg,density\n";
  for (int i = 0; i < 36; ++i) {
    const double t = -87.5 + 5.0 * i;
    f << t << "," << std::exp(4.0 * std::cos(2.0 * (t - 15.0) * M_PI / 180.0)) << "\n";
  }
}

class Fixtures {
 public:
  static Fixtures& get() {
    static Fixtures f;
    return f;
  }
  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  const fs::path& dir() const { return dir_; }
  // The cost-limit flag given to every dem run ("" if dem has none).
  const std::vector<std::string>& demCostLimit() const { return demCostLimit_; }
  double setupSeconds() const { return setupSeconds_; }

  // The base invocations, in the order fuzzed.
  std::vector<CommandSpec> commands() const {
    const std::string d = dir_.string();
    // ≈ 2500 steps, 0.1 s: insertion close to the final density, a loose compression
    // tolerance, strain 0.1 of shear.
    std::vector<std::string> dem = {"--shape",        "sphere", "--grains",     "100", "--phi-insert", "0.55",
                                    "--compress-tol", "0.2",    "--strain-end", "0.1", "--strain-stats", "0",
                                    "--snapshots",    "5",      "--quiet"};
    dem.insert(dem.end(), demCostLimit_.begin(), demCostLimit_.end());
    std::string demArgs = "--phi-insert 0.55 --compress-tol 0.2";
    for (const auto& a : demCostLimit_) demArgs += " " + a;
    std::vector<std::string> calibrate;
    for (const char* mu : {"0", "0.001", "0.01", "0.1", "1", "10"})
      calibrate.push_back(d + "/fx/dem_a2_mu" + mu + ".h5");
    calibrate.insert(calibrate.end(), {"--kernel", "none", "--L", "12", "--compare-model", "false", "--quiet"});
    return {
        {"solve", {"--drive", "none", "--diffusivity", "constant", "--dr", "0.1", "--L", "48", "--quiet"}, "out.h5"},
        {"equilibrium", {"--quiet"}, "out.h5"},
        {"jeffery", {"--quiet"}, "out.h5"},
        {"jsd", {d + "/solveA.h5", d + "/solveB.h5", "--quiet"}, "out.h5"},
        {"dem", dem, "out.h5"},
        {"analyze", {d + "/dem.h5", "--quiet"}, "out.h5"},
        {"import", {d + "/dem.dump", "--mu", "0.1", "--quiet"}, "out.h5"},
        {"calibrate", calibrate, "out.h5"},
        {"sweep",
         {"--alphas", "1", "--mus", "0.1", "--grains", "100", "--strain-end", "0.1", "--strain-stats", "0",
          "--snapshots", "3", "--calibrate", "false", "--dir", "runs", "--dem-args", demArgs, "--quiet"},
         "out.h5"},
        {"plot", {d + "/solveA.h5", "--kind", "distribution", "--dpi", "30", "--quiet"}, "out.png", false, true},
        {"compare-experiment",
         {"--hist", d + "/hist.csv", "--alpha", "5", "--phi", "0.6", "--dpi", "30", "--quiet"}, "out.png", false, true},
        {"report", {d + "/report", "--dpi", "30", "--quiet"}, "out.html", false, false},
    };
  }

  ~Fixtures() {
    const char* keep = std::getenv("GRANLC_FUZZ_KEEP");
    std::error_code ec;
    if (!dir_.empty() && !(keep && *keep && std::string(keep) != "0")) fs::remove_all(dir_, ec);
  }

 private:
  Fixtures() {
    const auto t0 = std::chrono::steady_clock::now();
    if (!waitForBinary()) {
      error_ = "no binary at " GRANLC_BINARY;
      return;
    }
    dir_ = makeTempDir("granlc-fault-fuzz");
    fs::create_directories(dir_ / "report");
    writeHistogram(dir_ / "hist.csv");
    const std::string d = dir_.string();
    const std::vector<std::vector<std::string>> steps = {
        {"solve", "--drive", "none", "--diffusivity", "constant", "--dr", "0.1", "--L", "48", "--quiet", "--out",
         d + "/solveA.h5"},
        {"solve", "--drive", "none", "--diffusivity", "constant", "--dr", "0.1", "--L", "48", "--alpha", "3", "--quiet",
         "--out", d + "/solveB.h5"},
        {"solve", "--drive", "none", "--diffusivity", "constant", "--dr", "0.1", "--L", "48", "--quiet", "--out",
         d + "/report/solve.h5"},
        {"dem", "--shape", "sphere", "--grains", "150", "--strain-end", "3", "--strain-stats", "1", "--snapshots",
         "100", "--mu", "0.1", "--dump", d + "/dem.dump", "--dump-every", "0", "--quiet", "--out", d + "/dem.h5"},
    };
    for (const auto& s : steps) {
      const ProcessResult r = granlc(s, options(dir_));
      if (r.exitCode != 0) {
        error_ = "fixture `granlc " + commandLine(s) + "`: " + r.describe() + ": " + r.err;
        return;
      }
    }
    const ProcessResult py = runProcess(
        {"/usr/bin/python3", GRANLC_SOURCE_DIR "/tests/fixtures/make_fixtures.py", d + "/fx"}, options(dir_));
    if (py.exitCode != 0) {
      error_ = "make_fixtures.py: " + py.describe() + ": " + py.err;
      return;
    }
    const ProcessResult pc = granlc({"dem", "--print-config"}, options(dir_));
    if (pc.out.find("\nmax-steps = ") != std::string::npos)
      demCostLimit_ = {"--max-steps", "20000"};
    else if (pc.out.find("\nmax-grain-steps = ") != std::string::npos)
      demCostLimit_ = {"--max-grain-steps", "2000000"};
    setupSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  fs::path dir_;
  std::string error_;
  std::vector<std::string> demCostLimit_;
  double setupSeconds_ = 0;
};

// A wall-time budget for one test (GRANLC_FUZZ_BUDGET seconds, default 560: within ctest's
// 600 s limit even with a few hangs: a run's timeout is cut to what is left of it, but
// not below kLaterTimeout); runs beyond it are skipped, counted and reported.
std::chrono::steady_clock::time_point g_start = std::chrono::steady_clock::now();
int g_skipped = 0;
double g_budget = 560;

void startBudget(double defaultSeconds) {
  g_start = std::chrono::steady_clock::now();
  g_skipped = 0;
  const char* b = std::getenv("GRANLC_FUZZ_BUDGET");
  g_budget = b && *b ? std::atof(b) : defaultSeconds;
}

double budgetRemaining() {
  return g_budget - std::chrono::duration<double>(std::chrono::steady_clock::now() - g_start).count();
}

bool budgetLeft() { return budgetRemaining() > 0; }

// ---- one fuzz run and its checks -------------------------------------------------------

struct Violation {
  std::string command, key, value, cause, line, outcome, stderrLine;
  double seconds = 0;
};

class Fuzzer {
 public:
  explicit Fuzzer(const fs::path& root) : root_(root) {}

  // Runs the base invocation of `spec` plus `--key value` (a key already in the base is
  // replaced; key "" runs the base alone), checks the contract, records the violations.
  ProcessResult run(const CommandSpec& spec, const std::string& key, const std::string& value) {
    // The safety timeout; after kHangBudget hangs a shorter one (still > kSlowRun, so a
    // hang is still reported) keeps the whole test within ctest's limit.
    const double timeout =
        std::max(kLaterTimeout, std::min(hangs_ < kHangBudget ? kSafetyTimeout : kLaterTimeout, budgetRemaining()));
    const fs::path dir = root_ / ("r" + std::to_string(++runs_));
    fs::create_directories(dir);
    std::vector<std::string> args{spec.name};
    for (std::size_t i = 0; i < spec.args.size(); ++i) {
      if (!key.empty() && spec.args[i] == "--" + key && i + 1 < spec.args.size()) {
        ++i;  // replaced by the fuzzed value
        continue;
      }
      args.push_back(spec.args[i]);
    }
    if (!key.empty()) {
      args.push_back("--" + key);
      args.push_back(value);
    }
    const fs::path out = dir / spec.outName;
    args.push_back("--out");
    args.push_back(out.string());
    const ProcessResult r = granlc(args, options(dir, timeout));
    ++perCommand_[spec.name];

    std::vector<std::string> causes;
    // dem's stop-after-steps N > 0 is documented to stop like SIGTERM: exit 130 with a
    // checkpoint (docs/dem-command.md); that is its purpose, not a fault.
    const bool stopAfterSteps = spec.name == "dem" && key == "stop-after-steps" && r.exitCode == 130;
    if (r.timedOut) {
      ++hangs_;
      causes.push_back("timeout after " + std::to_string(static_cast<int>(timeout)) + " s (SIGKILL)");
    } else if (r.signal != 0) {
      causes.push_back("killed by signal " + std::to_string(r.signal) + " (" + ::strsignal(r.signal) + ")");
    } else if (r.exitCode != 0 && r.exitCode != 2 && r.exitCode != 3 && !stopAfterSteps) {
      causes.push_back("exit " + std::to_string(r.exitCode));
    }
    // Slow: beyond kSlowRun or twice the command's own base run, whichever is longer (the base
    // run of report draws every figure of the fixtures and takes 27 s on an idle machine,
    // 34 s beside ctest -j2 and a background campaign). The base run is the reference.
    if (key.empty()) baseSeconds_[spec.name] = r.seconds;
    const double slowAt = std::max(kSlowRun, 2.0 * baseSeconds_[spec.name]);
    if (!key.empty() && !r.timedOut && r.seconds > slowAt)
      causes.push_back("slow: over " + std::to_string(static_cast<int>(slowAt)) + " s");
    if (r.exitCode > 0) {  // (a killed process cannot clean up: not checked)
      if (fs::exists(out)) causes.push_back("--out file left after a failure");
      if (spec.csvBeside && fs::exists(fs::path(out).replace_extension(".csv")))
        causes.push_back("CSV left beside --out after a failure");
      for (const auto& e : fs::directory_iterator(dir))
        if (e.path().filename().string().rfind(spec.outName + ".tmp.", 0) == 0) {
          causes.push_back("temporary " + e.path().filename().string() + " left after a failure");
          break;
        }
    }
    if (r.exitCode >= 0) {  // nothing else is left in the run's directory
      std::set<std::string> allowed{spec.outName};
      if (spec.csvBeside && r.exitCode == 0) allowed.insert(fs::path(spec.outName).replace_extension(".csv").string());
      // dem keeps its checkpoint when it stops (exit 130) or reaches its cost limit (exit 3).
      if (spec.name == "dem" && (r.exitCode == 3 || r.exitCode == 130)) allowed.insert(spec.outName + ".checkpoint.h5");
      if (spec.name == "sweep") allowed.insert("runs");  // the sweep's own run directory (--dir)
      std::string stray;
      for (const auto& e : fs::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        if (!allowed.count(name) && name.rfind(spec.outName + ".tmp.", 0) != 0) stray += (stray.empty() ? "" : ", ") + name;
      }
      if (!stray.empty()) causes.push_back("leaves other files after exit " + std::to_string(r.exitCode) + ": " + stray);
    }
    if (r.exitCode == 2) {
      const auto errLines = splitLines(r.err);
      const std::string prefix = "granlc " + spec.name + ": error:";
      if (errLines.size() != 1)
        causes.push_back("exit 2 with " + std::to_string(errLines.size()) + " stderr lines (not one)");
      if (errLines.empty() || errLines[0].rfind(prefix, 0) != 0)
        causes.push_back("exit 2 stderr does not start with '" + prefix + "'");
    }
    if (r.exitCode == 0) {
      if (!fs::exists(out))
        causes.push_back("exit 0 without the --out file");
      else if (spec.hdf5 && !hasHdf5Signature(out))
        causes.push_back("exit 0 but --out is not an HDF5 file");
    }
    for (const auto& c : causes) {
      Violation v;
      v.command = spec.name;
      v.key = key;
      v.value = value;
      v.cause = c;
      v.line = commandLine(std::vector<std::string>{GRANLC_BINARY}) + " " + commandLine(args);
      v.outcome = r.describe();
      v.seconds = r.seconds;
      v.stderrLine = firstLine(r.err);
      std::printf("[fault-fuzz] VIOLATION %s: %s (%s, %.1f s): %s\n    %s\n", v.command.c_str(), c.c_str(),
                  v.outcome.c_str(), v.seconds, v.stderrLine.substr(0, 300).c_str(), v.line.c_str());
      std::fflush(stdout);
      violations_.push_back(v);
    }
    ++outcomes_[spec.name + " " + (stopAfterSteps ? "exit 130 (stop-after-steps)" : r.describe())];
    slowest_.push_back({r.seconds, commandLine(args)});
    std::sort(slowest_.begin(), slowest_.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    if (slowest_.size() > 8) slowest_.pop_back();
    std::error_code ec;
    fs::remove_all(dir, ec);
    return r;
  }

  int runs() const { return runs_; }
  const std::vector<Violation>& violations() const { return violations_; }
  const std::map<std::string, int>& perCommand() const { return perCommand_; }
  const std::map<std::string, int>& outcomes() const { return outcomes_; }
  const std::vector<std::pair<double, std::string>>& slowest() const { return slowest_; }

  // The violations, grouped by command and cause, each with every command line.
  std::string report() const {
    std::map<std::string, std::vector<const Violation*>> groups;
    for (const auto& v : violations_) groups[v.command + ": " + v.cause].push_back(&v);
    std::ostringstream s;
    s << violations_.size() << " violation(s) in " << runs_ << " runs, " << groups.size() << " group(s):\n";
    for (const auto& [name, vs] : groups) {
      s << "\n== " << name << " (" << vs.size() << ")\n";
      for (const Violation* v : vs) {
        char sec[32];
        std::snprintf(sec, sizeof sec, "%.1f s", v->seconds);
        s << "  [--" << v->key << " '" << v->value << "'] " << v->outcome << ", " << sec << ": " << v->stderrLine
          << "\n      " << v->line << "\n";
      }
    }
    return s.str();
  }

 private:
  std::map<std::string, double> baseSeconds_;  // wall time of each command's base run
  fs::path root_;
  int runs_ = 0;
  std::vector<Violation> violations_;
  std::map<std::string, int> perCommand_;
  std::map<std::string, int> outcomes_;
  std::vector<std::pair<double, std::string>> slowest_;
  int hangs_ = 0;
};

std::set<std::string> selectedCommands() {
  std::set<std::string> s;
  const char* only = std::getenv("GRANLC_FUZZ_ONLY");
  if (!only || !*only) return s;
  std::stringstream ss(only);
  for (std::string c; std::getline(ss, c, ',');)
    if (!c.empty()) s.insert(c);
  return s;
}

void writeLog(const std::string& text) {
  const char* log = std::getenv("GRANLC_FUZZ_LOG");
  if (log && *log) {
    std::ofstream f(log);
    f << text;
  }
}

// The numeric parameters of `spec` (from its --print-config with the base arguments).
std::vector<Param> paramsOf(const CommandSpec& spec, const fs::path& cwd, std::string& error) {
  std::vector<std::string> args{spec.name};
  args.insert(args.end(), spec.args.begin(), spec.args.end());
  args.push_back("--print-config");
  const ProcessResult r = granlc(args, options(cwd, 60));
  if (r.exitCode != 0) {
    error = "`granlc " + commandLine(args) + "`: " + r.describe() + ": " + firstLine(r.err);
    return {};
  }
  return numericParams(r.out);
}

// Runs the base invocation of every selected command (each must succeed), then the
// (key, value) runs that `pick(spec, params)` chooses from its numeric keys.
using Picks = std::vector<std::pair<std::string, std::string>>;
template <class Pick>
void fuzzAll(Fuzzer& fz, const Pick& pick, std::vector<std::string>& problems) {
  Fixtures& fx = Fixtures::get();
  const auto only = selectedCommands();
  for (const CommandSpec& spec : fx.commands()) {
    if (!only.empty() && !only.count(spec.name)) continue;
    const auto t0 = std::chrono::steady_clock::now();
    std::string err;
    const std::vector<Param> params = paramsOf(spec, fx.dir(), err);
    if (!err.empty()) {
      problems.push_back(err);
      continue;
    }
    const int before = fz.runs();
    const ProcessResult base = fz.run(spec, "", "");
    if (base.exitCode != 0) {
      problems.push_back("base invocation of " + spec.name + " failed: " + base.describe() + ": " + firstLine(base.err));
      continue;
    }
    for (const auto& [key, value] : pick(spec, params)) {
      if (budgetLeft()) {
        fz.run(spec, key, value);
      } else {
        ++g_skipped;
      }
    }
    std::printf("[fault-fuzz] %-18s %2zu numeric keys, %4d runs (base %.2f s), %.1f s\n", spec.name.c_str(),
                params.size(), fz.runs() - before, base.seconds,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    std::fflush(stdout);
  }
}

// Every value of every key.
Picks allValues(const CommandSpec&, const std::vector<Param>& params) {
  Picks p;
  for (const Param& q : params)
    for (const std::string& v : fuzzValues(q.kind)) p.emplace_back(q.key, v);
  return p;
}

// The first and the last key of each kind, one value of each class: NaN, overflow,
// malformed, huge; ints an overflow and a fraction; lists a NaN item and an empty item.
Picks sampleValues(const CommandSpec&, const std::vector<Param>& params) {
  Picks p;
  for (const Kind kind : {Kind::Float, Kind::Int, Kind::List}) {
    std::vector<const Param*> ofKind;
    for (const Param& q : params)
      if (q.kind == kind) ofKind.push_back(&q);
    if (ofKind.empty()) continue;
    std::vector<const Param*> keys{ofKind.front()};
    if (ofKind.size() > 1) keys.push_back(ofKind.back());
    std::vector<std::string> vs = {"nan", "1e400", "1e", "1e308"};
    if (kind == Kind::Int) vs = {"2147483648", "1.5", "nan"};
    if (kind == Kind::List) vs = {"1,nan", ","};
    for (const Param* q : keys)
      for (const auto& v : vs) p.emplace_back(q->key, v);
  }
  return p;
}

}  // namespace

// One campaign: every command's base invocation and the picked runs, in a fresh directory
// under a wall-time budget.
struct Campaign {
  std::unique_ptr<Fuzzer> fuzzer;
  std::vector<std::string> problems;
  double seconds = 0.0;
};

using Picker = Picks (*)(const CommandSpec&, const std::vector<Param>&);

Campaign runCampaign(Picker pick, double budgetSeconds, const std::string& stem) {
  const auto t0 = std::chrono::steady_clock::now();
  startBudget(budgetSeconds);
  const fs::path root = makeTempDir(stem);
  Campaign c;
  c.fuzzer = std::make_unique<Fuzzer>(root);
  fuzzAll(*c.fuzzer, pick, c.problems);
  std::error_code ec;
  fs::remove_all(root, ec);
  c.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return c;
}

TEST(FaultFuzz, EveryNumericFlagOfEveryCommand) {
  Fixtures& fx = Fixtures::get();
  ASSERT_TRUE(fx.ok()) << fx.error();
  if (fx.demCostLimit().empty())
    std::printf("[fault-fuzz] note: dem has no cost-limit parameter (max-steps, max-grain-steps); running without it\n");
  else
    std::printf("[fault-fuzz] dem cost limit: %s %s\n", fx.demCostLimit()[0].c_str(), fx.demCostLimit()[1].c_str());
  const Campaign c = runCampaign(allValues, 560, "granlc-fault-fuzz-runs");
  const Fuzzer& fz = *c.fuzzer;
  std::printf("[fault-fuzz] %d runs in %.0f s (fixtures %.0f s), %zu violations, %d rebuild retries\n", fz.runs(),
              c.seconds, fx.setupSeconds(), fz.violations().size(), g_rebuildRetries);
  for (const auto& [k, n] : fz.outcomes()) std::printf("[fault-fuzz]   %-45s %d\n", k.c_str(), n);
  std::printf("[fault-fuzz] slowest runs:\n");
  for (const auto& [t, line] : fz.slowest()) std::printf("[fault-fuzz]   %6.1f s  %s\n", t, line.c_str());
  const std::string rep = fz.report();
  writeLog(rep);
  for (const auto& p : c.problems) ADD_FAILURE() << p;
  EXPECT_EQ(g_skipped, 0) << g_skipped << " runs skipped: the time budget of " << g_budget
                          << " s (GRANLC_FUZZ_BUDGET) was used up (hangs? a loaded machine?)";
  if (selectedCommands().empty()) {
    EXPECT_GE(fz.runs(), 2000);
  }
  EXPECT_TRUE(fz.violations().empty()) << rep;
}

TEST(FaultFuzzSample, OneValueClassPerCommand) {
  Fixtures& fx = Fixtures::get();
  ASSERT_TRUE(fx.ok()) << fx.error();
  const Campaign c = runCampaign(sampleValues, 120, "granlc-fault-fuzz-sample");
  std::printf("[fault-fuzz-sample] %d runs in %.1f s (fixtures %.1f s)\n", c.fuzzer->runs(), c.seconds,
              fx.setupSeconds());
  for (const auto& p : c.problems) ADD_FAILURE() << p;
  EXPECT_TRUE(c.fuzzer->violations().empty()) << c.fuzzer->report();
}
