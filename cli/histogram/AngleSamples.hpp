#pragma once
// Raw in-plane angles θ_2d, one per grain (as X-ray CT tracking gives them), and their
// histogram (granlc compare-experiment --angles; docs/plots.md):
//
//   # comment lines, blank lines and trailing "# ..." comments are ignored
//   theta_deg                   <- optional header (the first data line, if not numeric)
//   12.5
//   -71.25
//   ...
//
// One angle in degrees per line (a one-column CSV); any finite value, folded modulo 180°
// into [−90°, 90°) (θ_2d is an axial angle). At least kMinAngleSamples angles.
// Errors are granlc::InputError naming the file and line ("angles.txt:4: 'nan' is not a
// finite angle").
#include <cstddef>
#include <string>
#include <vector>

#include "cli/histogram/AngleHistogram.hpp"

namespace granlc::cli::histogram {

inline constexpr std::size_t kMinAngleSamples = 5;
inline constexpr int kDefaultAngleBins = 36;  // 5° bins

// θ modulo 180° in [−90, 90).
double foldAxialDeg(double theta_deg);

// The folded angles of the file.
std::vector<double> readAngleSamples(const std::string& path);

// `bins` equal bins of [−90°, 90°) (edges −90 + k·180/bins); the density is the fraction of
// the angles per degree. Angles outside [−90, 90) are folded first.
AngleHistogram binAngles(const std::vector<double>& theta_deg, int bins);

}  // namespace granlc::cli::histogram
