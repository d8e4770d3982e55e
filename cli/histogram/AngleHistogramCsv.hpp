#pragma once
// An in-plane orientation histogram p(θ_2d) read from CSV (granlc compare-experiment --hist;
// docs/plots.md):
//
//   # comment lines, blank lines and trailing "# ..." comments are ignored
//   angle_deg, density          <- optional header (the first data line, if not numeric)
//   -87.5, 0.0012
//   -82.5, 0.0015
//   ...
//
// Column 1: the in-plane angle θ_2d of the bin centre in degrees, measured from the flow
// direction (x) toward the gradient (y), within [−90, 90]; column 2: the density (any
// normalisation). Separator ',' or ';' (or whitespace when the line has neither). The rows
// are repaired as cli/histogram/HistogramRepair.hpp says (sorted by angle, exact duplicates
// merged, negative densities within clip_tol × peak set to 0); bin edges are
// edgesFromCentres (cli/histogram/AngleHistogram.hpp).
// Errors are granlc::InputError naming the file and line ("hist.csv:7: expected 2 columns
// (angle_deg, density), got 3").
#include <string>

#include "cli/histogram/AngleHistogram.hpp"
#include "cli/histogram/HistogramRepair.hpp"

namespace granlc::cli::histogram {

// clip_tol in [0, 1); `repairs` says what was changed.
AngleHistogram readAngleHistogramCsv(const std::string& path, double clip_tol, HistogramRepairs& repairs);

}  // namespace granlc::cli::histogram
