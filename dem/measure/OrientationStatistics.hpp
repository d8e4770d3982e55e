#pragma once
// Orientation statistics of the grains over a window of snapshot frames (docs/model.md §1 for
// Q, S2, S4, η, r, θ, f̄ and f̃; docs/dem.md "Output layout" for where they are written).
//
// Window values: the nematic order of the POOLED orientations of all frames of the window,
// ⟨uu⟩ = (1/(frames·N)) Σ_k Σ_i u_i u_iᵀ, through stats::nematicOrder (so director, η and
// the sign rule are the project's), S4 = ⟨P4(u·n)⟩ about that pooled director n.
// Per-frame series: S2, η, r from each frame's own Q; S4 of a frame about the frame's own
// director. η of each frame is unwrapped into (η_window − 90°, η_window + 90°] so that a
// director near ±90° does not jump. The standard errors (X_err) are the block-averaged
// (stats/BlockAverage) standard errors of the mean of these per-frame series; the values
// are the pooled ones (they differ from the per-frame means by O(1/N), the finite-N bias
// of an eigenvalue, which the pooled estimate reduces by the number of frames).
//
// Polar distribution about the window's director n: θ = arccos|u·n| of every grain of
// every frame, histogram on `thetaBins` uniform bins on [0, π/2]:
//   f_tilde  = count_i / (total · Δθ)                  pdf per radian, Σ f̃ Δθ = 1
//   f_bar    = count_i / (total · 4π (cos θ_a − cos θ_b))  density per solid angle,
//              both hemispheres (head–tail symmetry), so ∫_{S²} f̄ dΩ = 1 and
//              f̃ = 4π f̄ sin θ in the bin-averaged sense (docs/model.md §1).
// Orientations are normalised in double precision (snapshots are float32).
#include <cstddef>
#include <vector>

#include <Eigen/Dense>

#include "dem/measure/SnapshotSeries.hpp"
#include "stats/NematicTensor.hpp"

namespace granlc::dem {

struct OrientationStatisticsResult {
  // Window (pooled) values and block-averaged errors from the per-frame series.
  stats::NematicOrder order;  // of the pooled orientations
  double S4 = 0.0;
  double S2_err = 0.0, S4_err = 0.0, eta_deg_err = 0.0, r_err = 0.0;
  // Per-frame series (one entry per frame of the window).
  std::vector<double> strain, S2, S4series, eta_deg, r;
  // Polar distribution about order.director.
  std::vector<double> theta_edges_deg, theta_deg, f_tilde, f_bar;
};

class OrientationStatistics {
 public:
  // Frames [first, last) of the series; thetaBins ≥ 1. InputError for an empty range, a
  // frame range outside the series, zero or non-finite orientations.
  static OrientationStatisticsResult compute(const SnapshotSeries& s, std::size_t first, std::size_t last,
                                             int thetaBins = 90);
  static OrientationStatisticsResult compute(const SnapshotSeries& s, int thetaBins = 90) {
    return compute(s, 0, s.frames(), thetaBins);
  }
};

}  // namespace granlc::dem
