#pragma once
// Rotation of the grains over a window of snapshot frames (docs/model.md §1 "Mean rotation"
// and "Angular-velocity profile"; docs/dem.md conventions). Snapshots store ω/γ̇ already.
//
//   omega_tilde       ω̃ = −2⟨ω_z⟩/γ̇ over all grains and frames (the grain's full spin)
//   omega_tilde_axis  −2⟨(u × u̇)_z⟩/γ̇ with u × u̇ = ω − (ω·u)u, the rotation of the axis
//                     (spin about the grain's own axis excluded)
//   profile           ω̃(ϑ): the mean of −2(u × u̇)_z/γ̇ conditioned on ϑ = atan2(u_y, u_x)
//                     folded into [−90°, 90°) (head–tail symmetry), `bins` uniform bins
//
// Errors: the scalars' X_err are block-averaged (stats/BlockAverage) standard errors of the
// per-frame means. A profile bin's value is the pooled mean m = Σ x / Σ n over all frames;
// its error is that of a ratio estimator, from the block-averaged standard error of the
// per-frame series z_k = (Σ_k x − m n_k) / n̄ (n_k samples of the bin in frame k, n̄ their
// mean over frames) — the delta method, which handles frames where the bin is empty.
// A bin with no sample has value and error NaN; with one sample its error is NaN, and so it
// is when a multi-frame window has the bin's samples in fewer than kMinFramesForError frames
// or from fewer than kMinGrainsForError distinct grains: the ratio estimator's error is then
// zero or nearly so whatever the scatter (measured in an α = 5, μp = 0.1 run: bins of 10 and
// 11 samples of one rattler each — no contacts, so the same ω in every frame — with errors
// 1e-16; the drive fit weighting them by 1/σ² diverged to χ²/dof 5e28). The error is never
// below the uncorrelated (level-0) error of z: in a sparsely visited bin the samples come in
// bursts (a grain staying a few consecutive frames), the blocks that contain a whole burst
// have means near zero, and the blocking error drops below the uncorrelated one (measured: a
// tail bin of 21 samples from 5 grains in an α = 5 run, sd 0.84: blocking 0.038, level 0 0.19).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem/measure/SnapshotSeries.hpp"

namespace granlc::dem {

struct RotationStatisticsResult {
  double omega_tilde = 0.0, omega_tilde_err = 0.0;
  double omega_tilde_axis = 0.0, omega_tilde_axis_err = 0.0;
  std::vector<double> frame_omega_tilde, frame_omega_tilde_axis;  // per-frame means
  // Profile ω̃(ϑ): bin edges and centres in degrees on [−90°, 90°).
  std::vector<double> theta_edges_deg, theta_deg, omega_tilde_profile, omega_tilde_profile_err;
  std::vector<std::int64_t> count;
};

class RotationStatistics {
 public:
  static constexpr std::size_t kMinFramesForError = 10;
  static constexpr std::size_t kMinGrainsForError = 5;
  // Frames [first, last); bins ≥ 1. InputError for an empty range, missing angular
  // velocities, zero orientations or non-finite values.
  static RotationStatisticsResult compute(const SnapshotSeries& s, std::size_t first, std::size_t last,
                                          int bins = 15);
  static RotationStatisticsResult compute(const SnapshotSeries& s, int bins = 15) {
    return compute(s, 0, s.frames(), bins);
  }
  // ϑ = atan2(u_y, u_x) in degrees folded into [−90°, 90°).
  static double foldedAzimuthDeg(double ux, double uy);
};

}  // namespace granlc::dem
