#pragma once
// Reading a polar distribution from a two-column CSV text file:
//
//   # comment lines and trailing "# ..." comments are ignored, blank lines too
//   theta_deg, f_tilde          <- optional header: the first data line, if not numeric
//   0.5, 0.0012
//   1.5, 0.0031
//   ...
//
// Column 1: the polar angle θ of the bin centre in degrees (strictly increasing, within
// [0, 90]); column 2: the density (f̃ up to normalisation, ≥ 0). Separator: ',' (or ';',
// or whitespace when the line has no comma/semicolon). Bin edges are reconstructed from
// the centres as polarFromCentresDeg() says (for 1° bins centred at 0.5°, …, 89.5° they
// are exactly 0°, 1°, …, 90°). The density is returned as read (not renormalised).
//
// Errors are granlc::InputError naming the file and, where it applies, the line:
//   "hist.csv:7: expected 2 columns, got 3", "hist.csv:9: 'abc' is not a number",
//   "hist.csv:12: angles must be strictly increasing (12 after 13)",
//   "hist.csv: no data rows".
#include <string>

#include "solver/observe/PolarHistogram.hpp"

namespace granlc::solver {

PolarDistribution readPolarCsv(const std::string& path);

}  // namespace granlc::solver
