#pragma once
// Verlet neighbour list with a skin, built from a cell list, correct across the
// Lees–Edwards boundary (every pair distance is a LeesEdwardsBox minimum image).
//
// Half list in CSR form: the partners j of row i (ascending) are
// neighbors()[offsets()[i] … offsets()[i+1]); every pair appears once, in the row of the
// smaller index when i + j is odd and of the larger one when it is even, so the rows are
// balanced for a static split over threads (a row may hold j < i). A pair is listed when
// the bounding spheres are within radius_i + radius_j + skin. Every build increments version(), so
// users that keep per-pair data (ContactHistory) know to remap it.
//
// Cells: a grid of at least the cutoff 2 r_max + skin per side. Every cell of the stencil
// carries the periodic lattice vector M through which its grains are seen (x_j + Λ(M),
// Λ(M) = (M_x L_x + M_y offset, M_y L_y, M_z L_z)); across the y boundary the partner row is
// searched over the x range shifted by the current Lees–Edwards offset (4 cells instead of
// 3), so the stencil is exact for any offset. Every box length must be at least the cutoff
// (a grain then never reaches its own image); a smaller box is a NumericalError (the
// barostat compressed it; DemSimulation refuses such a box before a run).
//
// Small boxes (docs/dem.md "Small boxes"): when a box length is below twice the cutoff a
// pair may be within reach through several images; every such image is a slot of its own,
// and the view (view()) carries the images (PairListView). Otherwise each pair has one
// image, the minimum image, and the view has none (the force loops' minimum-image path).
// Either way every slot has an image key: the lattice vector between the two grains'
// unwrapped trajectories (Particles::image), constant while they move, which keys the
// contact history through rebuilds, wraps and the offset's turns.
//
// Validity (needsRebuild): between builds the grains are compared with the affine
// motion predicted from the build (AffineMotion: the barostat's and the compression's
// remaps and the Lees–Edwards streaming) and the list is rebuilt when
//     2 max|peculiar displacement| + ε (2 r_max + skin) > skin,
// ε = AffineMotion::strain() bounding the affine strain since the build.
// That bound guarantees that no pair outside the list can have come into contact (the
// affine strain changes a distance r by at most ε r). A change of N forces a rebuild.
//
// Determinism: the list is a function of the positions, radii and box at the build only
// (each row sorted), and buildState()/restore() reproduce it exactly (bitwise resume).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem/Vec3.hpp"
#include "dem/forces/PairListView.hpp"

namespace granlc::dem {

struct Particles;
class LeesEdwardsBox;

class NeighborList {
 public:
  explicit NeighborList(double skin);  // skin > 0, else InputError

  void build(const Particles& p, const LeesEdwardsBox& box);
  bool needsRebuild(const Particles& p, const LeesEdwardsBox& box) const;
  // The list for this step's force loop (with the images' per-step positions when the list
  // has explicit images; p and box as the step's).
  PairListView view(const Particles& p, const LeesEdwardsBox& box);
  // True when the last build listed images explicitly (a box length < 2 × cutoff).
  bool explicitImages() const { return explicit_; }

  const std::vector<std::uint32_t>& offsets() const { return offsets_; }
  const std::vector<std::uint32_t>& neighbors() const { return neighbors_; }
  std::size_t pairCount() const { return neighbors_.size(); }
  std::uint64_t version() const { return version_; }
  double skin() const { return skin_; }
  bool built() const { return !offsets_.empty(); }

  // Everything the last build depended on (for checkpoints).
  struct BuildState {
    std::vector<Vec3> x;           // positions at the build
    Vec3 lengths = Vec3::Ones();   // box lengths at the build
    double offset = 0.0, shift = 0.0, shearRate = 0.0;
    std::uint64_t version = 0;
    std::vector<Lattice3> image;   // image flags at the build (empty: all zero)
  };
  BuildState buildState() const;
  // Rebuild exactly the list of that build (radii from p), and take its version.
  void restore(const Particles& p, const BuildState& state);

 private:
  void buildFrom(const std::vector<Vec3>& x, const std::vector<double>& radius, const std::vector<Lattice3>& image,
                 const LeesEdwardsBox& box);

  double skin_;
  std::vector<std::uint32_t> offsets_, neighbors_;
  std::vector<std::uint32_t> codes_;  // lattice vector M of each slot's image (packImage)
  std::vector<Lattice3> keys_;        // image key of each slot
  std::vector<Lattice3> imageAtBuild_;
  bool explicit_ = false;
  std::int64_t turnsAtBuild_ = 0;
  // per step (explicit images only): positions shifted back over the wraps, their y lattice
  std::vector<Vec3> stepX_;
  std::vector<int> stepRow_;
  std::vector<Vec3> xAtBuild_;
  Vec3 lengthsAtBuild_ = Vec3::Ones();
  double offsetAtBuild_ = 0.0, shiftAtBuild_ = 0.0, shearRateAtBuild_ = 0.0;
  double maxRadius_ = 0.0;
  std::uint64_t version_ = 0;
  // Scratch of the cell search (kept to avoid allocations per build).
  std::vector<std::uint32_t> cellStart_, cellItems_, cellOf_;
};

}  // namespace granlc::dem
