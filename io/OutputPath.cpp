// Implementation of io/OutputPath.hpp (POSIX: lstat, flock, sigaction).
#include "io/OutputPath.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <string>

#include "core/Error.hpp"

namespace granlc::io {

namespace fs = std::filesystem;

namespace {

std::string kindOf(mode_t m) {
  if (S_ISDIR(m)) return "a directory";
  if (S_ISLNK(m)) return "a symbolic link";
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISSOCK(m)) return "a socket";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  return "not a regular file";
}

bool sameFile(const struct stat& a, const struct stat& b) { return a.st_dev == b.st_dev && a.st_ino == b.st_ino; }

bool processAlive(long pid) {
  if (pid <= 0) return false;
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

// ---- the temporaries the signal handler removes (preallocated: the handler allocates nothing)
constexpr std::size_t kSlots = 64;
constexpr std::size_t kPathMax = 4096;
std::array<std::array<char, kPathMax>, kSlots> gPaths{};
std::array<volatile std::sig_atomic_t, kSlots> gUsed{};

extern "C" void granlcCleanupAndDie(int sig) {
  for (std::size_t i = 0; i < kSlots; ++i)
    if (gUsed[i] != 0) ::unlink(gPaths[i].data());
  std::signal(sig, SIG_DFL);  // async-signal-safe; then die of the signal as without us
  std::raise(sig);
}

}  // namespace

void checkOutput(const std::string& path, const std::string& what, const std::vector<std::string>& inputs) {
  if (path.empty()) throw InputError(what + ": the output file name is empty");
  const std::string prefix = what + ": cannot write '" + path + "'";
  struct stat st {};
  const bool exists = ::lstat(path.c_str(), &st) == 0;
  if (exists && !S_ISREG(st.st_mode))
    throw InputError(prefix + ": it is " + kindOf(st.st_mode) +
                     " (results go only to a new name or over a regular file)");
  const fs::path parent = fs::path(path).parent_path();
  const std::string dir = parent.empty() ? std::string(".") : parent.string();
  struct stat ds {};
  if (::stat(dir.c_str(), &ds) != 0 || !S_ISDIR(ds.st_mode))
    throw InputError(prefix + ": directory '" + dir + "' does not exist");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw InputError(prefix + ": directory '" + dir + "' is not writable (" + std::strerror(errno) + ")");
  if (!exists) return;
  for (const std::string& in : inputs) {
    struct stat is {};
    if (!in.empty() && ::stat(in.c_str(), &is) == 0 && sameFile(st, is))
      throw InputError(prefix + ": it is the input file '" + in + "' (an output never replaces an input)");
  }
}

bool samePath(const std::string& a, const std::string& b) {
  std::error_code ec;
  const fs::path pa = fs::absolute(a, ec).lexically_normal(), pb = fs::absolute(b, ec).lexically_normal();
  if (pa == pb) return true;
  struct stat sa {}, sb {};
  return ::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0 && sameFile(sa, sb);
}

std::string temporaryName(const std::string& path) {
  return path + ".tmp." + std::to_string(static_cast<long>(::getpid()));
}

void removeStaleTemporaries(const std::string& path) {
  const fs::path p(path);
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  const std::string stem = p.filename().string() + ".tmp.";
  std::error_code ec;
  fs::directory_iterator it(dir, ec);
  if (ec) return;
  for (const fs::directory_entry& e : it) {
    const std::string name = e.path().filename().string();
    if (name.size() <= stem.size() || name.compare(0, stem.size(), stem) != 0) continue;
    const std::string digits = name.substr(stem.size());
    if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) continue;
    const long pid = std::stol(digits);
    if (pid == static_cast<long>(::getpid()) || processAlive(pid)) continue;
    std::error_code rm;
    fs::remove(e.path(), rm);
  }
}

OutputLock::OutputLock(const std::string& path, const std::string& what) : lockPath_(path + ".lock") {
  struct stat ls {};
  if (::lstat(lockPath_.c_str(), &ls) == 0 && !S_ISREG(ls.st_mode))
    throw InputError(what + ": cannot write '" + path + "': its lock file '" + lockPath_ + "' is " + kindOf(ls.st_mode));
  for (int attempt = 0; attempt < 5; ++attempt) {
    const int fd = ::open(lockPath_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd < 0)
      throw InputError(what + ": cannot write '" + path + "': cannot create its lock file '" + lockPath_ +
                       "': " + std::strerror(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      if (err != EWOULDBLOCK) {  // no locking on this file system: go on unlocked
        ::close(fd);
        return;
      }
      char buf[32] = {};
      const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
      ::close(fd);
      const std::string pid = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string("?");
      throw InputError(what + ": '" + path + "' is being written by another granlc run (pid " + pid +
                       "); wait for it to finish or choose another file");
    }
    // The holder may have removed the lock file between our open and flock: then we hold
    // a lock on a file nobody else can see; try again on the current one.
    struct stat a {}, b {};
    if (::fstat(fd, &a) == 0 && ::stat(lockPath_.c_str(), &b) == 0 && sameFile(a, b)) {
      const std::string pid = std::to_string(static_cast<long>(::getpid()));
      if (::ftruncate(fd, 0) == 0 && ::pwrite(fd, pid.data(), pid.size(), 0) < 0) {
        // the pid is only for the message of a refused second writer
      }
      fd_ = fd;
      registerTemporary(lockPath_);
      return;
    }
    ::close(fd);
  }
  throw InputError(what + ": cannot lock '" + lockPath_ + "' (it keeps being replaced)");
}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  unregisterTemporary(lockPath_);
  ::unlink(lockPath_.c_str());
  ::close(fd_);
}

void registerTemporary(const std::string& path) {
  if (path.size() + 1 > kPathMax) return;
  for (std::size_t i = 0; i < kSlots; ++i) {
    if (gUsed[i] != 0) continue;
    std::memcpy(gPaths[i].data(), path.c_str(), path.size() + 1);
    std::atomic_signal_fence(std::memory_order_release);  // the path is complete before the handler may see it
    gUsed[i] = 1;
    return;
  }
}

void unregisterTemporary(const std::string& path) {
  for (std::size_t i = 0; i < kSlots; ++i)
    if (gUsed[i] != 0 && path == gPaths[i].data()) {
      gUsed[i] = 0;
      return;
    }
}

void installSignalCleanup() {
  struct sigaction sa {};
  sa.sa_handler = granlcCleanupAndDie;
  sigemptyset(&sa.sa_mask);
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) sigaction(sig, &sa, nullptr);
}

}  // namespace granlc::io
