#pragma once
// MapConfig: every parameter of `granlc map` (docs/map.md), one field each with its default;
// keys, units and ranges are listed once, in describe(). Written in full into the output.
#include <string>

namespace granlc {
class ParameterSet;
}

namespace granlc::map {

struct MapConfig {
  std::string calibration;               // a `granlc calibrate` table (required)
  std::string shape = "auto";            // auto (the table's) | spheroid | rod: must match the table
  std::string alpha = "table";           // "lo:hi:n", a list, or "table": the table's range, 12 points
  std::string mu = "0.001:100:12";       // "lo:hi:n" (logarithmic) or a list; μp ∈ [0, 100]
  int threads = 1;                       // worker threads; each takes whole α rows
  bool sweep_down = true;                // continue back down in μp to find a second branch
  double branch_tol = 1e-3;              // up and down branches differ: |ΔS2| > this or |Δη| > 100× this [deg]
  // Per point: the steady solve's settings (granlc solve's parameters of the same names).
  double tail_tol = 1e-8;
  int l_start = 24;
  int l_max = 256;
  double max_strain = 2e4;
  int bins = 90;

  void describe(ParameterSet& ps);
  void validate() const;
};

}  // namespace granlc::map
