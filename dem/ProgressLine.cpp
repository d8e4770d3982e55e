#include "dem/ProgressLine.hpp"

#include <ostream>

#include <fmt/format.h>

namespace granlc::dem {

namespace {

std::string duration(double s) {
  if (s < 0.0) return "?";
  const long t = static_cast<long>(s + 0.5);
  if (t >= 3600) return fmt::format("{}h{:02d}m", t / 3600, static_cast<int>((t % 3600) / 60));
  if (t >= 60) return fmt::format("{}m{:02d}s", t / 60, static_cast<int>(t % 60));
  return fmt::format("{}s", t);
}

const char* stageName(DemStage s) {
  switch (s) {
    case DemStage::Relax: return "relax";
    case DemStage::Compress: return "compress";
    case DemStage::Shear: return "shear";
    case DemStage::Done: return "done";
  }
  return "?";
}

}  // namespace

void ProgressLine::update(const DemProgress& p) {
  os_ << fmt::format("\r{:<8} strain {:7.3f}/{:<6.3g} phi {:.4f} Pyy {:8.4g} {:7.0f} steps/s  left {:<8}",
                     stageName(p.stage), p.strain, p.strainEnd, p.phi, p.pyy, p.stepsPerSecond,
                     duration(p.secondsLeft))
      << std::flush;
  shown_ = true;
}

void ProgressLine::finish() {
  if (shown_) os_ << '\n' << std::flush;
  shown_ = false;
}

}  // namespace granlc::dem
