#pragma once
// The pairs of the neighbour list whose bounding capsules, widened by a margin, overlap:
// the candidates the shape force loop visits (ShapeForceLoop, docs/dem-shapes.md
// "Neighbour list of candidates").
//
// The Verlet list (NeighborList) holds every pair whose bounding spheres are within the
// skin: ≈ 62 pairs per grain at α = 5 against ≈ 2.5 contacts. This sub-list keeps a parent
// slot k when, at its build, the pair passes the bounding-sphere and bounding-capsule tests
// of ShapePrefilter widened by `margin`. Entries are parent slot indices in parent order
// (CSR over the same rows), so the contact history stays keyed by the parent slot.
//
// Validity: rebuilt when the parent list changes (version, rows or pairs) and when
//     2 max_i (|Δx_i| + h_i |u_i − u_i,build|) + ε (2 r_max + margin)/(1 − ε) ≥ margin,
// Δx_i the peculiar displacement since the build (AffineMotion), u_i the lab symmetry axis,
// h_i the capsule half-length, ε = AffineMotion::strain(), r_max the largest bounding
// radius. Every point of a grain's capsule has then moved by less than margin/2 relative to
// the affine flow, so a pair left out cannot have come into contact (its capsule distance or
// centre distance changed by less than the margin). The loop's exact per-step tests are
// unchanged, so the set of pairs reaching contact detection — and hence the trajectory —
// is bit for bit that of a loop over the whole parent list.
//
// On a rebuild the history of every parent slot left out is cleared (spring and warm
// start): those pairs are apart, as the per-step capsule test would have found.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem/Vec3.hpp"

namespace granlc::dem {

struct Particles;
struct PairListView;
class LeesEdwardsBox;
class ContactHistory;

class CapsulePairList {
 public:
  static constexpr double kDefaultMargin = 0.15;  // [d]; DemConfig candidate-margin
  explicit CapsulePairList(double margin);  // margin > 0, else ParameterError

  // Make the list valid for this step (p.shaped(); rotation: body → lab of every grain;
  // hist bound to parent). keepAll: list every parent pair (prefilter off). Returns true
  // when it rebuilt.
  bool update(const Particles& p, const Mat3* rotation, const LeesEdwardsBox& box, const PairListView& parent,
              ContactHistory& hist, bool keepAll = false);

  // Candidates of row i: parent slots slots()[offsets()[i] … offsets()[i+1]).
  const std::vector<std::uint32_t>& offsets() const { return offsets_; }
  const std::vector<std::uint32_t>& slots() const { return slots_; }
  std::size_t size() const { return slots_.size(); }
  std::size_t builds() const { return builds_; }
  double margin() const { return margin_; }

 private:
  bool needsRebuild(const Particles& p, const Mat3* rotation, const LeesEdwardsBox& box, const PairListView& parent,
                    bool keepAll) const;

  double margin_;
  std::vector<std::uint32_t> offsets_, slots_;
  std::vector<std::uint8_t> keep_;
  std::vector<Vec3> xAtBuild_, axisAtBuild_;
  Vec3 lengthsAtBuild_ = Vec3::Ones();
  double shiftAtBuild_ = 0.0, maxRadius_ = 0.0;
  std::uint64_t parentVersion_ = 0;
  std::size_t parentRows_ = 0, parentPairs_ = 0, builds_ = 0;
  bool built_ = false, keepAll_ = false;
};

}  // namespace granlc::dem
