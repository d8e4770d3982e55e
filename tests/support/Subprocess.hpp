#pragma once
// Run a program as a child process without a shell: argv vector, stdout/stderr captured
// to files, the child in its own process group (setpgid), a wall-clock timeout that
// SIGKILLs the whole group, and the outcome as exit code / signal / timed out / seconds.
// ChildProcess starts a child asynchronously (to signal it later); runAndSignalAfter()
// starts one, sends it a signal after a delay and waits for it.
// Header-only; test code only (POSIX).
#include <errno.h>
#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

extern char** environ;

namespace granlc::testsupport {

namespace subprocess_fs = std::filesystem;

struct ProcessResult {
  int exitCode = -1;      // exit status, -1 if the child did not exit normally
  int signal = 0;         // terminating signal, 0 if none
  bool timedOut = false;  // killed (SIGKILL to its process group) by the timeout
  double seconds = 0;     // wall time from start to reaped
  std::string out, err;   // captured stdout / stderr
  int spawnErrno = 0;     // errno of a failed chdir/open/execve in the child (then exitCode 127)
  bool signalSent = false;  // runAndSignalAfter / ChildProcess::sendSignal: the child was still running

  bool exited() const { return exitCode >= 0; }
  // One line describing the outcome, e.g. "exit 2", "signal 11 (Segmentation fault)", "timeout".
  std::string describe() const {
    std::ostringstream s;
    if (timedOut)
      s << "timeout (SIGKILL)";
    else if (signal != 0)
      s << "signal " << signal << " (" << ::strsignal(signal) << ")";
    else
      s << "exit " << exitCode;
    if (spawnErrno != 0) s << ", spawn failed: " << std::strerror(spawnErrno);
    return s.str();
  }
};

struct RunOptions {
  subprocess_fs::path cwd;         // working directory of the child (empty: inherit)
  subprocess_fs::path captureDir;  // where stdout/stderr files go (empty: a fresh temporary directory)
  double timeoutSeconds = 120;     // <= 0: no timeout
  std::vector<std::string> env;    // extra NAME=VALUE entries (override the inherited environment)
  bool singleCpu = false;          // pin the child to one CPU of the parent's affinity mask (the last)
  bool keepCaptureFiles = false;   // leave captureDir/stdout, captureDir/stderr in place
};

namespace subprocess_detail {

inline std::string slurpFile(const subprocess_fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

inline subprocess_fs::path makeCaptureDir() {
  std::string tmpl = (subprocess_fs::temp_directory_path() / "granlc-subprocess-XXXXXX").string();
  if (::mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  return tmpl;
}

// The environment of the child: the parent's, with `extra` NAME=VALUE entries replacing
// entries of the same name.
inline std::vector<std::string> mergedEnvironment(const std::vector<std::string>& extra) {
  std::vector<std::string> env;
  auto nameOf = [](const std::string& e) { return e.substr(0, e.find('=')); };
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    const std::string entry(*e);
    bool replaced = false;
    for (const auto& x : extra) replaced = replaced || nameOf(x) == nameOf(entry);
    if (!replaced) env.push_back(entry);
  }
  for (const auto& x : extra) env.push_back(x);
  return env;
}

}  // namespace subprocess_detail

// A child process in its own process group. start() forks and execs (no shell); the
// destructor SIGKILLs the group and reaps the child if it is still running.
class ChildProcess {
 public:
  ChildProcess() = default;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess() {
    if (pid_ > 0 && !reaped_) {
      ::kill(-pid_, SIGKILL);
      int st = 0;
      while (::waitpid(pid_, &st, 0) < 0 && errno == EINTR) {
      }
    }
    cleanup();
  }

  // Starts argv[0] (a path: no PATH search) with argv. Throws on fork/pipe failure; an
  // exec failure is reported by wait() as exitCode 127 with spawnErrno set.
  void start(const std::vector<std::string>& argv, const RunOptions& opt = {}) {
    if (argv.empty()) throw std::invalid_argument("ChildProcess::start: empty argv");
    if (pid_ > 0) throw std::logic_error("ChildProcess::start: already started");
    opt_ = opt;
    ownCapture_ = opt.captureDir.empty();
    capture_ = ownCapture_ ? subprocess_detail::makeCaptureDir() : opt.captureDir;
    subprocess_fs::create_directories(capture_);
    const std::string outPath = (capture_ / "stdout").string(), errPath = (capture_ / "stderr").string();
    const std::string cwd = opt.cwd.string();

    // Everything the child needs is prepared before fork (no allocation after it).
    std::vector<std::string> envStrings = subprocess_detail::mergedEnvironment(opt.env);
    std::vector<char*> args, envp;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    for (auto& e : envStrings) envp.push_back(e.data());
    envp.push_back(nullptr);
    cpu_set_t cpus;
    CPU_ZERO(&cpus);
    bool pin = false;
    if (opt.singleCpu && ::sched_getaffinity(0, sizeof(cpus), &cpus) == 0) {
      int last = -1;
      for (int c = 0; c < CPU_SETSIZE; ++c)
        if (CPU_ISSET(c, &cpus)) last = c;
      if (last >= 0) {
        CPU_ZERO(&cpus);
        CPU_SET(last, &cpus);
        pin = true;
      }
    }

    int errPipe[2];  // the child writes errno here if it cannot exec; closed on exec
    if (::pipe2(errPipe, O_CLOEXEC) != 0) throw std::runtime_error("pipe2 failed");
    t0_ = std::chrono::steady_clock::now();
    const pid_t pid = ::fork();
    if (pid < 0) {
      ::close(errPipe[0]);
      ::close(errPipe[1]);
      throw std::runtime_error("fork failed");
    }
    if (pid == 0) {
      ::setpgid(0, 0);
      // Default dispositions and an empty mask (ignored signals survive execve).
      for (const int sig : {SIGPIPE, SIGINT, SIGTERM, SIGQUIT, SIGHUP, SIGCHLD}) ::signal(sig, SIG_DFL);
      sigset_t none;
      sigemptyset(&none);
      ::sigprocmask(SIG_SETMASK, &none, nullptr);
      auto fail = [&](int e) {
        const ssize_t w = ::write(errPipe[1], &e, sizeof e);
        (void)w;
        ::_exit(127);
      };
      if (pin) ::sched_setaffinity(0, sizeof(cpus), &cpus);
      if (!cwd.empty() && ::chdir(cwd.c_str()) != 0) fail(errno);
      const int in = ::open("/dev/null", O_RDONLY);
      const int out = ::open(outPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int err = ::open(errPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (in < 0 || out < 0 || err < 0) fail(errno);
      ::dup2(in, 0);
      ::dup2(out, 1);
      ::dup2(err, 2);
      ::execve(args[0], args.data(), envp.data());
      fail(errno);
    }
    ::setpgid(pid, pid);  // also here: no race with an early kill(-pid)
    ::close(errPipe[1]);
    int childErrno = 0;
    ssize_t n;
    do n = ::read(errPipe[0], &childErrno, sizeof childErrno);
    while (n < 0 && errno == EINTR);
    ::close(errPipe[0]);
    spawnErrno_ = n == static_cast<ssize_t>(sizeof childErrno) ? childErrno : 0;
    pid_ = pid;
    reaped_ = false;
  }

  pid_t pid() const { return pid_; }
  bool running() {
    poll();
    return pid_ > 0 && !reaped_;
  }
  double elapsed() const { return subprocess_detail::since(t0_); }

  // Sends `sig` to the child (or its whole process group); false if it had already exited.
  bool sendSignal(int sig, bool toGroup = false) {
    if (!running()) return false;
    signalSent_ = ::kill(toGroup ? -pid_ : pid_, sig) == 0 || signalSent_;
    return true;
  }

  // Waits for the child to end, at most opt.timeoutSeconds from its start (then SIGKILL to
  // the group); collects the result and removes the capture files unless asked to keep them.
  ProcessResult wait() {
    ProcessResult r;
    if (pid_ <= 0) throw std::logic_error("ChildProcess::wait: not started");
    auto sleep = std::chrono::microseconds(200);
    while (!reaped_) {
      poll();
      if (reaped_) break;
      if (opt_.timeoutSeconds > 0 && elapsed() > opt_.timeoutSeconds) {
        ::kill(-pid_, SIGKILL);
        timedOut_ = true;
        int st = 0;
        pid_t w;
        do w = ::waitpid(pid_, &st, 0);
        while (w < 0 && errno == EINTR);
        status_ = st;
        reaped_ = true;
        seconds_ = elapsed();
        break;
      }
      std::this_thread::sleep_for(sleep);
      if (sleep < std::chrono::milliseconds(5)) sleep *= 2;
    }
    // Leftover members of the group (e.g. grandchildren) do not outlive the run.
    ::kill(-pid_, SIGKILL);
    r.timedOut = timedOut_;
    r.seconds = seconds_;
    r.exitCode = WIFEXITED(status_) ? WEXITSTATUS(status_) : -1;
    r.signal = WIFSIGNALED(status_) ? WTERMSIG(status_) : 0;
    r.spawnErrno = spawnErrno_;
    r.signalSent = signalSent_;
    r.out = subprocess_detail::slurpFile(capture_ / "stdout");
    r.err = subprocess_detail::slurpFile(capture_ / "stderr");
    cleanup();
    return r;
  }

 private:
  void poll() {
    if (pid_ <= 0 || reaped_) return;
    int st = 0;
    const pid_t w = ::waitpid(pid_, &st, WNOHANG);
    if (w == pid_) {
      status_ = st;
      reaped_ = true;
      seconds_ = elapsed();
    }
  }
  void cleanup() {
    std::error_code ec;
    if (capture_.empty()) return;
    if (ownCapture_ && !opt_.keepCaptureFiles) {
      subprocess_fs::remove_all(capture_, ec);
    } else if (!opt_.keepCaptureFiles) {
      subprocess_fs::remove(capture_ / "stdout", ec);
      subprocess_fs::remove(capture_ / "stderr", ec);
    }
    capture_.clear();
  }

  RunOptions opt_;
  subprocess_fs::path capture_;
  bool ownCapture_ = false;
  pid_t pid_ = -1;
  bool reaped_ = true;
  bool timedOut_ = false;
  bool signalSent_ = false;
  int status_ = 0;
  int spawnErrno_ = 0;
  double seconds_ = 0;
  std::chrono::steady_clock::time_point t0_{};
};

// Runs argv to completion (or to the timeout) and returns its outcome.
inline ProcessResult runProcess(const std::vector<std::string>& argv, const RunOptions& opt = {}) {
  ChildProcess c;
  c.start(argv, opt);
  return c.wait();
}

// Starts argv, sends `sig` after `delaySeconds` (to the child, or its whole group) unless it
// has ended by then, and waits for it (the timeout counts from the start).
// result.signalSent says whether the signal was sent.
inline ProcessResult runAndSignalAfter(const std::vector<std::string>& argv, int sig, double delaySeconds,
                                       const RunOptions& opt = {}, bool toGroup = false) {
  ChildProcess c;
  c.start(argv, opt);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(delaySeconds);
  while (std::chrono::steady_clock::now() < deadline && c.running())
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  c.sendSignal(sig, toGroup);
  return c.wait();
}

// The shell-quoted command line of argv (for messages: copy-paste to reproduce).
inline std::string commandLine(const std::vector<std::string>& argv) {
  std::string s;
  for (const auto& a : argv) {
    if (!s.empty()) s += ' ';
    const bool plain = !a.empty() && a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                                         "0123456789_-+=./:,@%") == std::string::npos;
    if (plain) {
      s += a;
    } else {
      s += '\'';
      for (const char ch : a) {
        if (ch == '\'')
          s += "'\\''";
        else
          s += ch;
      }
      s += '\'';
    }
  }
  return s;
}

}  // namespace granlc::testsupport
