#pragma once
// The one-line progress display of `granlc dem` on a terminal (stderr): stage, strain,
// φ, P_yy, steps/s and the time left, rewritten in place with '\r'. The caller decides
// whether to show it (isatty and not --quiet); finish() ends the line.
#include <iosfwd>

#include "dem/DemSimulation.hpp"

namespace granlc::dem {

class ProgressLine {
 public:
  explicit ProgressLine(std::ostream& os) : os_(os) {}
  void update(const DemProgress& p);
  void finish();

 private:
  std::ostream& os_;
  bool shown_ = false;
};

}  // namespace granlc::dem
