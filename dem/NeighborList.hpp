#pragma once
// Verlet neighbour list with a skin, built from a cell list, correct across the
// Lees–Edwards boundary (every pair distance is a LeesEdwardsBox minimum image).
//
// Half list in CSR form: for grain i, its partners j > i... are
// neighbors()[offsets()[i] … offsets()[i+1]). A pair (i, j) is listed when the bounding
// spheres are within radius_i + radius_j + skin. The list is valid until some grain has
// moved (relative to the streaming flow and the changing offset) more than skin/2 since
// the build; needsRebuild() checks that. Every build increments version(), so users that
// keep per-pair data (ContactHistory) know to remap it.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem/Vec3.hpp"

namespace granlc::dem {

struct Particles;
class LeesEdwardsBox;

class NeighborList {
 public:
  explicit NeighborList(double skin);

  void build(const Particles& p, const LeesEdwardsBox& box);
  bool needsRebuild(const Particles& p, const LeesEdwardsBox& box) const;

  const std::vector<std::uint32_t>& offsets() const { return offsets_; }
  const std::vector<std::uint32_t>& neighbors() const { return neighbors_; }
  std::size_t pairCount() const { return neighbors_.size(); }
  std::uint64_t version() const { return version_; }
  double skin() const { return skin_; }

 private:
  double skin_;
  std::vector<std::uint32_t> offsets_, neighbors_;
  std::vector<Vec3> xAtBuild_;
  double offsetAtBuild_ = 0.0;
  std::uint64_t version_ = 0;
};

}  // namespace granlc::dem
