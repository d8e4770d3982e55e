#pragma once
// From the rows of a digitised histogram to an AngleHistogram, repairing what a careful
// analyst would repair and refusing the rest (docs/plots.md, "Repairs"):
//   * rows out of angle order are sorted (stable); `reordered` is the fewest rows that must
//     move for the file to be in order (rows minus its longest non-decreasing
//     subsequence of angles);
//   * rows repeating an angle with the same density are merged into one; the same angle
//     with a different density is refused (which one is right is not ours to guess);
//   * negative densities with |d| <= clip_tol × (peak density) are set to 0; a larger one
//     is refused. The mass the clipping moved is Σ |d_i| w_i over the clipped bins divided
//     by Σ d_i w_i of the repaired histogram (w_i the bin widths);
//   * NaN/inf densities, angles outside [−90, 90], fewer than kMinHistogramBins distinct
//     angles and an all-zero histogram are refused.
// Errors are granlc::InputError naming the file and, for a row, its line
// ("hist.csv:7: density -0.05 is negative beyond the clip tolerance ...").
#include <cstddef>
#include <string>
#include <vector>

#include "cli/histogram/AngleHistogram.hpp"

namespace granlc::cli::histogram {

inline constexpr double kDefaultClipTol = 0.01;      // fraction of the peak density
inline constexpr std::size_t kMinHistogramBins = 5;  // distinct angles

struct HistogramPoint {
  double angle_deg = 0.0;
  double density = 0.0;
  int line = 0;  // in the file, for messages
};

struct HistogramRepairs {
  double clip_tol = kDefaultClipTol;
  std::size_t rows = 0;           // data rows read
  std::size_t reordered = 0;      // rows out of angle order
  std::size_t merged = 0;         // exact duplicate rows dropped
  std::size_t clipped = 0;        // negative densities set to 0
  double largest_clipped = 0.0;   // the most negative density clipped (0 if none)
  int largest_clipped_line = 0;
  double peak = 0.0;              // the largest density
  double clipped_mass_fraction = 0.0;
  bool any() const { return reordered > 0 || merged > 0 || clipped > 0; }
  // One line saying what was changed ("hist.csv: 3 of 120 rows out of angle order ...").
  std::string warning(const std::string& path) const;
};

// clip_tol in [0, 1). `path` is only used in messages.
AngleHistogram repairHistogram(std::vector<HistogramPoint> points, double clip_tol, const std::string& path,
                               HistogramRepairs& repairs);

}  // namespace granlc::cli::histogram
