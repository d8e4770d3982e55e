#pragma once
// An in-plane orientation histogram p(θ_2d) on bins of [−90°, 90°] (the input of
// `granlc compare-experiment`; docs/plots.md): bin centres, densities and edges.
#include <vector>

namespace granlc::cli::histogram {

struct AngleHistogram {
  std::vector<double> centres_deg;  // strictly increasing
  std::vector<double> density;      // >= 0, any normalisation
  std::vector<double> edges_deg;    // size + 1
  std::vector<double> widths_deg() const;
  std::vector<double> masses() const;  // density × width, normalised to sum 1
  // Axial mean angle ½ atan2(Σ m sin 2θ, Σ m cos 2θ), degrees in [−90, 90).
  double meanAngleDeg() const;
};

// Edges of bins given by their centres (strictly increasing, within [−90, 90]): midpoints
// between centres, the outer ones half a spacing beyond the first and last centre, clipped
// to [−90°, 90°]. At least 2 centres.
std::vector<double> edgesFromCentres(const std::vector<double>& centres_deg);

}  // namespace granlc::cli::histogram
