#pragma once
// A one-line live progress display for long commands (dem, sweep, calibrate, solve),
// rewritten in place with '\r' on the front end's error stream: the caller gives the text,
// this class adds the elapsed time and, given done/total, the estimated time left.
//
// Shown only when CommandContext::progress is set (stderr is a terminal and not --quiet,
// cli/driver/Driver.hpp); otherwise every call is a no-op, so a redirected stderr or a log
// file never receives '\r' lines. finish() ends the line (also done by the destructor).
#include <chrono>
#include <cstddef>
#include <iosfwd>
#include <string>

#include "cli/Command.hpp"

namespace granlc::cli {

class ProgressLine {
 public:
  explicit ProgressLine(const CommandContext& ctx);
  ProgressLine(std::ostream* os, bool enabled);
  ~ProgressLine();
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  bool enabled() const { return os_ != nullptr; }
  // "<text>  elapsed 1m05s"
  void update(const std::string& text);
  // "<what> <done>/<total> <text>  elapsed 1m05s  left 3m10s": `left` from the mean rate of
  // done/elapsed, unless secondsLeft >= 0 is given (e.g. when skipped items took no time).
  void update(const std::string& what, std::size_t done, std::size_t total, const std::string& text,
              double secondsLeft = -1.0);
  // Ends the line (a newline) if anything was shown.
  void finish();

  double elapsedSeconds() const;
  // "42s", "3m05s", "1h02m"; "?" for a negative value.
  static std::string duration(double seconds);

 private:
  void show(const std::string& line);
  std::ostream* os_ = nullptr;
  std::chrono::steady_clock::time_point start_;
  std::size_t width_ = 0;
  bool shown_ = false;
};

}  // namespace granlc::cli
