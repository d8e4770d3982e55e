#pragma once
// The statistics window of a DEM run: the strain range over which the steady-state
// measurements are taken (docs/dem.md, "Output layout").
//
// Two modes:
//  * Range: a configured strain range [start, end] (end = +∞: to the last sample).
//  * Detect: a plateau of S2, η and φ in the time series (columns "S2", "eta_deg", "phi";
//    those present are used, at least one is required). Criterion (Geweke-type, documented):
//    restrict to the shear stage (column "stage" == 2, if present); candidate starts are
//    the strains of the samples at 0, 5, 10, …, 80 % of the shear stage's samples; the
//    first candidate whose window [start, last sample] passes is chosen. A window passes
//    when, for every observable, the means of its first and last thirds agree within
//    `tolerance` (default 3) combined standard errors,
//        |x̄_first − x̄_last| ≤ tolerance · sqrt(e_first² + e_last²),
//    with block-averaged errors (stats/BlockAverage), and it holds at least `minSamples`
//    samples (default 30). A drift (approach to the steady state) makes the thirds differ;
//    a plateau does not. If no candidate passes, detected = false and the whole shear
//    stage is returned (the caller warns).
//
// The time series is passed as named columns of equal length (TimeSeriesColumns); the
// column "strain" is required (accumulated shear strain, docs/model.md §1).
#include <cstddef>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace granlc::dem {

// Named columns of the scalar time series (docs/dem.md /timeseries/*), equal lengths.
using TimeSeriesColumns = std::map<std::string, std::vector<double>>;

struct SteadyWindowOptions {
  enum class Mode { Range, Detect };
  Mode mode = Mode::Range;
  double start = 0.0;                                        // Range: first strain
  double end = std::numeric_limits<double>::infinity();      // Range: last strain
  double tolerance = 3.0;                                    // Detect: in standard errors (> 0)
  std::size_t minSamples = 30;                               // Detect: ≥ 6
};

struct SteadyWindowResult {
  double start = 0.0, end = 0.0;  // strain range [start, end]
  bool detected = false;          // Detect mode: a plateau was found
  std::string mode;               // "range" or "detect"
  std::string message;            // what was found (or why not)
};

class SteadyWindow {
 public:
  // Detect mode needs `series` (InputError if "strain" is missing, columns differ in
  // length, or no plateau observable is present); Range mode ignores it except for
  // clamping an infinite end to the last strain when available.
  static SteadyWindowResult find(const TimeSeriesColumns& series, const SteadyWindowOptions& options);

  // Frames [first, last) of a strain list inside [start, end] (InputError if none).
  static std::pair<std::size_t, std::size_t> frameRange(const std::vector<double>& strain,
                                                        const SteadyWindowResult& window);
};

}  // namespace granlc::dem
