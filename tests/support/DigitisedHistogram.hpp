#pragma once
// A digitised histogram with the defects of curves read off published figures, and its
// repaired copy, written independently of granlc's reader (tests of compare-experiment's
// repairs; docs/plots.md "Repairs"). 36 bins of 5° (centres −87.5 … 87.5), density
// exp(2 cos 2(θ − 15°)); the rows at −77.5°, −72.5°, −67.5° are small negatives (0.004,
// 0.009, 0.002 × e², all under 1 % of the peak density exp(2 cos 5°)) and two pairs of rows
// are swapped (positions 5↔6, 29↔30), so 2 rows are out of order. Header on line 1, row at position p on line p + 2.
// Header-only; test code only.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

namespace granlc::testsupport {

struct DigitisedHistogram {
  std::string defective;  // file text: unsorted, with negatives
  std::string repaired;   // file text: sorted, negatives written as 0
  std::size_t rows = 36, reordered = 2, clipped = 3;
  double largest = 0.0;       // the most negative density
  int largest_line = 0;
  double moved_fraction = 0.0;  // Σ|negatives| / Σ positives (equal widths)
};

inline std::string csvRow(double a, double d) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.17g, %.17g\n", a, d);
  return buf;
}

inline DigitisedHistogram digitisedHistogram() {
  DigitisedHistogram h;
  const double peak = std::exp(2.0);
  std::vector<std::pair<double, double>> rows;
  for (int k = 0; k < 36; ++k) {
    const double a = -87.5 + 5.0 * k;
    rows.emplace_back(a, std::exp(2.0 * std::cos(2.0 * (a - 15.0) * std::numbers::pi / 180.0)));
  }
  rows[2].second = -0.004 * peak;
  rows[3].second = -0.009 * peak;
  rows[4].second = -0.002 * peak;
  h.largest = rows[3].second;
  double neg = 0.0, pos = 0.0;
  h.repaired = "angle_deg, density\n";
  for (const auto& [a, d] : rows) {
    (d < 0.0 ? neg : pos) += std::abs(d);
    h.repaired += csvRow(a, std::max(d, 0.0));
  }
  h.moved_fraction = neg / pos;
  std::swap(rows[5], rows[6]);
  std::swap(rows[29], rows[30]);
  h.defective = "angle_deg, density\n";
  for (std::size_t p = 0; p < rows.size(); ++p) {
    h.defective += csvRow(rows[p].first, rows[p].second);
    if (rows[p].second == h.largest) h.largest_line = static_cast<int>(p) + 2;
  }
  return h;
}

}  // namespace granlc::testsupport
