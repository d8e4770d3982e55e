#pragma once
// A non-owning view of a CSR half list (what NeighborList provides): the partners of row i
// are neighbors[offsets[i] … offsets[i+1]), the slot index k is the position in neighbors.
//
// Images (docs/dem.md, "Small boxes"). A pair may touch through more than one periodic
// image when a box length is below twice the neighbour cutoff; the list then has one slot
// per image and the view carries, per step:
//   imageCode[k]    the lattice vector M of slot k's image at the list's build, packed by
//                   packImage (components in [−127, 127]);
//   imagePositions[i] grain i's position shifted back over the wraps since the build, so that
//                   the slot's separation is imagePositions[j] − imagePositions[i] + Λ(M′), with
//                   Λ(M) = (M_x L_x + M_y offset, M_y L_y, M_z L_z) and
//                   M′ = M + (M_y · offsetTurns, 0, 0);
//   imageRows[i]    the y lattice of those wraps (the velocity jump of the image pair is
//                   (M_y + imageRows[j] − imageRows[i]) γ̇ L_y);
//   imageKey[k]     the slot's image as a constant of the motion (the lattice vector between
//                   the grains' unwrapped trajectories): the contact history's key.
// Without images (imageCode null: every box length at least twice the cutoff at the build,
// or a hand-built list) the separation is the LeesEdwardsBox minimum image.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem/LeesEdwardsBox.hpp"
#include "dem/Vec3.hpp"

namespace granlc::dem {

inline std::uint32_t packImage(int mx, int my, int mz) {
  return static_cast<std::uint32_t>(mx + 128) | (static_cast<std::uint32_t>(my + 128) << 8) |
         (static_cast<std::uint32_t>(mz + 128) << 16);
}
inline int imageX(std::uint32_t code) { return static_cast<int>(code & 0xffu) - 128; }
inline int imageY(std::uint32_t code) { return static_cast<int>((code >> 8) & 0xffu) - 128; }
inline int imageZ(std::uint32_t code) { return static_cast<int>((code >> 16) & 0xffu) - 128; }

struct PairListView {
  const std::uint32_t* offsets = nullptr;  // rows + 1 entries
  const std::uint32_t* neighbors = nullptr;
  std::size_t rows = 0;
  std::size_t pairs = 0;
  std::uint64_t version = 0;
  // images (null: minimum image)
  const std::uint32_t* imageCode = nullptr;
  const Vec3* imagePositions = nullptr;
  const int* imageRows = nullptr;
  int offsetTurns = 0;
  const Lattice3* imageKey = nullptr;  // null: every key zero

  // For hand-built lists (tests, benchmarks): offsets.size() = rows + 1; minimum images.
  static PairListView of(const std::vector<std::uint32_t>& offsets, const std::vector<std::uint32_t>& neighbors,
                         std::uint64_t version) {
    PairListView v;
    v.offsets = offsets.data();
    v.neighbors = neighbors.data();
    v.rows = offsets.empty() ? 0 : offsets.size() - 1;
    v.pairs = neighbors.size();
    v.version = version;
    return v;
  }

  bool explicitImages() const { return imageCode != nullptr; }
  Lattice3 key(std::size_t k) const { return imageKey ? imageKey[k] : Lattice3::Zero(); }

  // The separation d = x_j − x_i of slot k (row i, partner j) and the number n of y images
  // crossed in LeesEdwardsBox::minimumImage's convention (the relative velocity of the pair is
  // v_j − v_i + box.velocityCorrection(n)). x: the grains' positions (Particles::x).
  int separation(const LeesEdwardsBox& box, const Vec3* x, std::size_t i, std::size_t j, std::size_t k,
                 Vec3& d) const {
    if (!imageCode) {
      d = x[j] - x[i];
      const Vec3& L = box.lengths();
      if (std::abs(d.x()) < 0.5 * L.x() && std::abs(d.y()) < 0.5 * L.y() && std::abs(d.z()) < 0.5 * L.z()) return 0;
      return box.minimumImage(d);
    }
    const std::uint32_t c = imageCode[k];
    const int my = imageY(c), mx = imageX(c) + my * offsetTurns, mz = imageZ(c);
    const Vec3& L = box.lengths();
    d = imagePositions[j] - imagePositions[i];
    d.x() += mx * L.x() + my * box.offset();
    d.y() += my * L.y();
    d.z() += mz * L.z();
    return -(my + imageRows[j] - imageRows[i]);
  }
};

}  // namespace granlc::dem
