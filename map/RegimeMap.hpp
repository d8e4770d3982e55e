#pragma once
// RegimeMap: the calibrated continuum model over an α × μp grid (docs/map.md).
//
// Each α row is one continuation: μp upward, every point from its neighbour's solution at
// its neighbour's L (the first from the table's DEM director), then — with sweep-down —
// back down from the last point. Where the two sweeps end on different states the point is
// "multistable" and both branches are kept. A point that fails numerically is marked with
// its reason; the next one starts afresh from the table's director. Rows are independent:
// `threads` workers take whole rows; a row is the unit that is finished, saved and resumed.
//
// Diagnostics per branch: S2, S4, η, r, the model's ω̃_axis and D̃_r, U2, S2eq; Π (the
// paper's, with the grains' ω̃ of the table's two-state law, NaN where S2eq = 0), Π_axis
// (the model's axis rotation), Pe, |S2 − S2eq|/S2 and √JSD against equilibrium.
#include <functional>
#include <string>
#include <vector>

#include "calibration/CalibrationTable.hpp"
#include "map/MapConfig.hpp"
#include "map/MapPoint.hpp"
#include "solver/SolveConfig.hpp"

namespace granlc::map {

class RegimeMap {
 public:
  // Validates the configuration against the table before any solve (ParameterError naming
  // the parameter: a grid outside the table's α range or μp ∈ [0, 100], a table of the
  // other shape).
  RegimeMap(MapConfig config, calibration::CalibrationTable table);

  const MapConfig& config() const { return config_; }
  const calibration::CalibrationTable& table() const { return table_; }
  const std::vector<double>& alphas() const { return alphas_; }
  const std::vector<double>& mus() const { return mus_; }
  std::size_t rows() const { return alphas_.size(); }
  std::size_t columns() const { return mus_.size(); }

  // The solve configuration of point (α, μp): the table's closures, φ and director.
  solver::SolveConfig pointConfig(double alpha, double mu) const;

  // Solves the rows with !rowDone[i] into points[i * columns() + j]; after each row,
  // onRow(i) (serialised; the row's points are final). stop() is polled between points: once
  // true, unfinished rows are abandoned. Returns true when every row is done.
  using RowDone = std::function<void(std::size_t row)>;
  using Stop = std::function<bool()>;
  bool run(std::vector<char>& rowDone, std::vector<MapPoint>& points, const RowDone& onRow, const Stop& stop) const;

  // One row (both sweeps); false if stopped.
  bool solveRow(std::size_t row, std::vector<MapPoint>& points, const Stop& stop) const;

 private:
  MapBranch solvePoint(const MapPoint& p, const MapBranch* from) const;
  void classify(MapPoint& p) const;
  MapConfig config_;
  calibration::CalibrationTable table_;
  std::vector<double> alphas_, mus_;
};

}  // namespace granlc::map
