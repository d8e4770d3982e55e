#pragma once
// The output-path policy of every granlc command (docs/contract.md): what a result may be
// written over, who may write it, and what is left behind when a run dies.
//
//   * checkOutput(path, what, inputs): a result goes only to a new name or over an existing
//     regular file. Refused, naming the parameter `what` ("out", "checkpoint"): an empty
//     name; a directory, device, FIFO, socket or symbolic link (a result is renamed into
//     place, which would replace the special file or the link instead of writing through
//     it); a parent directory that does not exist or cannot be written; the same file
//     (same device and inode) as one of `inputs`. Called by the front end for every output
//     of a command before the command runs, and again by H5Output when it renames.
//   * OutputLock: an exclusive advisory lock (flock) on `<path>.lock` for the life of the
//     object. A second process that wants to write the same path is refused at once,
//     naming the process that holds it. The kernel releases the lock when its holder dies,
//     even by SIGKILL, so a stale lock file never blocks a later run.
//   * Temporary files (`<path>.tmp.<pid>`): registered while they exist; SIGINT/SIGTERM
//     handlers installed by installSignalCleanup() remove them before the process dies, and
//     removeStaleTemporaries(path) deletes those of processes that no longer run (a SIGKILL).
#include <memory>
#include <string>
#include <vector>

namespace granlc::io {

void checkOutput(const std::string& path, const std::string& what, const std::vector<std::string>& inputs = {});

// Whether two names are one file: the same absolute normalised path, or the same inode.
bool samePath(const std::string& a, const std::string& b);

// `<path>.tmp.<pid>` of this process.
std::string temporaryName(const std::string& path);
// Removes `<path>.tmp.<pid>` left by processes that no longer exist (never this process's).
void removeStaleTemporaries(const std::string& path);

class OutputLock {
 public:
  using Ptr = std::unique_ptr<OutputLock>;
  OutputLock(const std::string& path, const std::string& what);  // InputError if held elsewhere
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  std::string lockPath_;
  int fd_ = -1;
};

// Temporary files removed by the signal handlers of installSignalCleanup(). At most a few
// dozen at a time (the handler may only touch preallocated memory).
void registerTemporary(const std::string& path);
void unregisterTemporary(const std::string& path);
// SIGINT/SIGTERM/SIGHUP: remove the registered temporary files, then die of the signal as
// before (the default action). Commands that stop cleanly on a signal (dem, sweep) install
// their own handlers for the length of their run.
void installSignalCleanup();

}  // namespace granlc::io
