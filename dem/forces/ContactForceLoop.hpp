#pragma once
// The contact force loop (docs/dem.md): zero forces and torques, then for every pair of
// the neighbour half list: SphereContact geometry → HertzMindlinContact → force on j and
// −force on i, torques on both; per-step contact statistics.
//
// Stress: the contact virial W_αβ = Σ_contacts d_α F_β, d = x_j − x_i (minimum image),
// F the force on j; the contact part of the pressure tensor is W/V (docs/dem.md, pressure
// sign: compressive positive).
//
// Threads: OpenMP over rows i with a static schedule; thread 0 accumulates into
// Particles::force/torque, the others into their own buffers, which are then added in
// thread order — so a run is bitwise reproducible for a given thread count.
//
// Spheres only (part 1): grains are spheres of Particles::radius.
//
// Speed (docs/lammps.md, "Performance"): each thread takes a contiguous block of rows (a
// static split); its listed pairs are screened 64 at a time by a SIMD kernel (minimum image,
// squared distance against (r_i + r_j)²), the touching ones packed without a branch into a
// batch (structure of arrays, 64 contacts); a second SIMD kernel (SphereContact::touchingLane +
// HertzMindlinContact::computeLane, AVX-512/AVX2 clones chosen at load time) computes their
// forces, then they are added to the grains in batch order (deterministic).
// The pair factors that do not change while a pair touches (r_i + r_j, R*,
// HertzMindlinContact::PairConstants from R* and m*) are computed once per list version
// (NeighborList::version; also when the pair or grain count changes): radii and masses
// must not change under one list version (the engine never changes them).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem/contact/ContactHistory.hpp"
#include "dem/contact/HertzMindlinContact.hpp"
#include "dem/Vec3.hpp"

namespace granlc::dem {

struct Particles;
class LeesEdwardsBox;
class NeighborList;

struct ContactStatistics {
  Mat3 virial = Mat3::Zero();    // Σ d ⊗ F_j (not divided by V)
  std::size_t contacts = 0;      // touching pairs
  std::size_t sliding = 0;       // of which at the Coulomb limit
  double maxOverlap = 0.0;       // max δ
  double normalEnergy = 0.0;     // Σ (2/5)(4/3)E*√R* δ^{5/2}
  double tangentialEnergy = 0.0; // Σ ½ k_t |ξ|² (not an exact potential for Mindlin)

  // Merge another part (e.g. one thread's): sums, and the larger maximum overlap.
  ContactStatistics& operator+=(const ContactStatistics& o) {
    virial += o.virial;
    contacts += o.contacts;
    sliding += o.sliding;
    maxOverlap = std::max(maxOverlap, o.maxOverlap);
    normalEnergy += o.normalEnergy;
    tangentialEnergy += o.tangentialEnergy;
    return *this;
  }
};

class ContactForceLoop {
 public:
  explicit ContactForceLoop(const HertzMindlinContact::Params& params);

  // One step: zeroes p.force and p.torque and accumulates all contact forces and torques;
  // updates the contact history (springs advance by dt) and statistics().
  void compute(Particles& p, const LeesEdwardsBox& box, const NeighborList& list, double dt);
  void compute(Particles& p, const LeesEdwardsBox& box, const PairListView& list, double dt);

  const ContactStatistics& statistics() const { return stats_; }
  // Contact part of the pressure tensor, W/V.
  Mat3 contactStress(double volume) const { return stats_.virial / volume; }

  const HertzMindlinContact& law() const { return law_; }
  ContactHistory& history() { return history_; }
  const ContactHistory& history() const { return history_; }

 private:
  struct ThreadBuffer {
    std::vector<Vec3> force, torque;
    ContactStatistics stats;
  };
  // Per listed pair, fixed while the list is.
  struct PairData {
    double radiusSum = 0.0;  // r_i + r_j
    double Rstar = 0.0;      // r_i r_j/(r_i + r_j)
    HertzMindlinContact::PairConstants c;
  };
  void refreshPairData(const Particles& p, const PairListView& list);

  std::vector<PairData> pairs_;
  std::vector<std::uint32_t> pairRow_;   // i of slot k
  std::vector<double> pairRadiusSum2_;   // (r_i + r_j)² of slot k
  bool pairsValid_ = false;
  std::uint64_t pairsVersion_ = 0;
  std::size_t pairsRows_ = 0, pairsCount_ = 0, pairsGrains_ = 0;

  HertzMindlinContact law_;
  ContactHistory history_;
  std::vector<ThreadBuffer> buffers_;  // one per thread (thread 0's force arrays unused)
  ContactStatistics stats_;
};

}  // namespace granlc::dem
