#pragma once
// The one contact force loop of the DEM (docs/dem.md, "Force loop"), templated on the pair
// visitor that applies the contact law to the pairs of a block of rows — SpherePairs
// (screened in SIMD batches) or ShapePairs (prefilter and common-normal detection) — in the
// manner of HOOMD-blue's PotentialPair<Evaluator>. One step:
//   1. validate the inputs; Pairs::prepare (history binding, per-pair constants, rotations);
//   2. OpenMP threads, each on a contiguous block of rows (rows·t/T … rows·(t+1)/T: a static
//      split, deterministic for a thread count): thread 0 accumulates into
//      Particles::force/torque, the others into their own buffers, zeroed first;
//   3. the buffers are added into Particles in thread order, the statistics summed in
//      thread order — so a run is bitwise reproducible for a given thread count.
//
// Stress: the contact virial W_αβ = Σ_contacts d_α F_β, d = x_j − x_i (the slot's image), F the
// force on j; the contact part of the pressure tensor is W/V (docs/dem.md, pressure sign:
// compressive positive).
//
// A Pairs type provides: `ThreadStatistics` (summed with +=), `static void
// checkInputs(const Particles&, const PairListView&)`, `void prepare(Particles&, const
// LeesEdwardsBox&, const PairListView&, int threads)`, `void visitRows(rowBegin, rowEnd,
// const Particles&, const LeesEdwardsBox&, const PairListView&, dt, Vec3* F, Vec3* T,
// ContactStatistics&, ThreadStatistics&) const`, `void finish(const ThreadStatistics&)`.
// The definition of compute is in dem/forces/ForceLoopImpl.hpp, instantiated once per
// visitor in its .cpp.
#include <algorithm>
#include <cstddef>
#include <vector>

#include "dem/forces/NeighborList.hpp"
#include "dem/Vec3.hpp"

namespace granlc::dem {

struct Particles;
class LeesEdwardsBox;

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

template <class Pairs>
class ForceLoop : public Pairs {
 public:
  using Pairs::Pairs;

  // One step: zeroes p.force and p.torque and accumulates all contact forces and torques;
  // updates the contact history (springs advance by dt) and statistics().
  void compute(Particles& p, const LeesEdwardsBox& box, NeighborList& list, double dt) {
    compute(p, box, list.view(p, box), dt);
  }
  void compute(Particles& p, const LeesEdwardsBox& box, const PairListView& list, double dt);

  const ContactStatistics& statistics() const { return stats_; }
  // Contact part of the pressure tensor, W/V.
  Mat3 contactStress(double volume) const { return stats_.virial / volume; }

 private:
  struct ThreadBuffer {
    std::vector<Vec3> force, torque;  // thread 0's are unused (it writes into Particles)
    ContactStatistics stats;
    typename Pairs::ThreadStatistics extra;
  };
  void resizeBuffers(std::size_t n, int threads);
  void addBuffers(Particles& p);  // inside the parallel region

  std::vector<ThreadBuffer> buffers_;
  ContactStatistics stats_;
};

}  // namespace granlc::dem
