#include "cli/driver/ProgressLine.hpp"

#include <ostream>

#include <fmt/format.h>

namespace granlc::cli {

ProgressLine::ProgressLine(const CommandContext& ctx) : ProgressLine(ctx.progressStream, ctx.progress) {}

ProgressLine::ProgressLine(std::ostream* os, bool enabled)
    : os_(enabled ? os : nullptr), start_(std::chrono::steady_clock::now()) {}

ProgressLine::~ProgressLine() {
  try {
    finish();
  } catch (...) {
  }
}

double ProgressLine::elapsedSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

std::string ProgressLine::duration(double s) {
  if (!(s >= 0.0)) return "?";
  const long t = static_cast<long>(s + 0.5);
  if (t >= 3600) return fmt::format("{}h{:02d}m", t / 3600, static_cast<int>((t % 3600) / 60));
  if (t >= 60) return fmt::format("{}m{:02d}s", t / 60, static_cast<int>(t % 60));
  return fmt::format("{}s", t);
}

void ProgressLine::update(const std::string& text) {
  if (!enabled()) return;
  show(fmt::format("{}  elapsed {}", text, duration(elapsedSeconds())));
}

void ProgressLine::update(const std::string& what, std::size_t done, std::size_t total, const std::string& text,
                          double secondsLeft) {
  if (!enabled()) return;
  const double el = elapsedSeconds();
  double left = secondsLeft;
  if (!(left >= 0.0) && done > 0 && total >= done)
    left = el / static_cast<double>(done) * static_cast<double>(total - done);
  show(fmt::format("{} {}/{} {}  elapsed {}  left {}", what, done, total, text, duration(el), duration(left)));
}

void ProgressLine::show(const std::string& line) {
  std::string padded = line;
  if (padded.size() < width_) padded.append(width_ - padded.size(), ' ');
  width_ = line.size();
  *os_ << '\r' << padded << std::flush;
  shown_ = true;
}

void ProgressLine::finish() {
  if (shown_ && os_ != nullptr) *os_ << '\n' << std::flush;
  shown_ = false;
  width_ = 0;
}

}  // namespace granlc::cli
