#pragma once
// Snapshots of the grains' orientations and angular velocities over the statistics window
// (docs/dem.md, "Output layout"). Stored as float32, frame-major: element (k, i, c) of
// frame k, grain i, component c is at [(k N + i) 3 + c]. Grains are in id order in every
// frame, so grain i of frame k is grain i of frame k+1 (the autocorrelation needs that).
//   orientation  u = q·ẑ, the symmetry axis (unit; head–tail sign arbitrary)
//   omega        lab-frame angular velocity divided by the shear rate, ω/γ̇
#include <cstddef>
#include <vector>

namespace granlc::dem {

struct SnapshotSeries {
  std::size_t grains = 0;
  std::vector<double> strain;       // one entry per frame
  std::vector<float> orientation;   // frames × grains × 3
  std::vector<float> omega;         // frames × grains × 3

  std::size_t frames() const { return strain.size(); }
  const float* u(std::size_t frame, std::size_t grain) const { return &orientation[(frame * grains + grain) * 3]; }
  const float* w(std::size_t frame, std::size_t grain) const { return &omega[(frame * grains + grain) * 3]; }
};

}  // namespace granlc::dem
