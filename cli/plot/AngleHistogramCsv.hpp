#pragma once
// An in-plane orientation histogram p(θ_2d) read from CSV (granlc compare-experiment --hist):
//
//   # comment lines, blank lines and trailing "# ..." comments are ignored
//   angle_deg, density          <- optional header (the first data line, if not numeric)
//   -87.5, 0.0012
//   -82.5, 0.0015
//   ...
//
// Column 1: the in-plane angle θ_2d of the bin centre in degrees, measured from the flow
// direction (x) toward the gradient (y), strictly increasing, within [−90, 90]; column 2: the
// density (any normalisation, ≥ 0, not all zero). Separator ',' or ';' (or whitespace when the
// line has neither). Bin edges: midpoints between centres, the outer ones half a spacing beyond
// the first and last centre, clipped to [−90°, 90°].
// Errors are granlc::InputError naming the file and line ("hist.csv:7: expected 2 columns
// (angle_deg, density), got 3").
#include <string>
#include <vector>

namespace granlc::cli::plot {

struct AngleHistogram {
  std::vector<double> centres_deg;
  std::vector<double> density;   // as read
  std::vector<double> edges_deg;  // size + 1
  std::vector<double> masses() const;  // density × width, normalised to sum 1
  // Axial mean angle ½ atan2(Σ m sin 2θ, Σ m cos 2θ), degrees in [−90, 90).
  double meanAngleDeg() const;
};

AngleHistogram readAngleHistogramCsv(const std::string& path);

}  // namespace granlc::cli::plot
