#pragma once
// The pair visitor of the force loop for spheres (dem/forces/ForceLoop.hpp;
// ContactForceLoop = ForceLoop<SpherePairs>): for every pair of the neighbour half list in
// a block of rows, SphereContact geometry → HertzMindlinContact → force on j and −force on
// i, torques on both; per-step contact statistics. Grains are spheres of Particles::radius.
//
// Speed (docs/lammps.md, "Performance"): a block's listed pairs are screened 64 at a time by
// a SIMD kernel (minimum image, squared distance against (r_i + r_j)²), the touching ones
// packed without a branch into a batch (structure of arrays, 64 contacts); a second SIMD
// kernel (SphereContact::touchingLane + HertzMindlinContact::computeLane, AVX-512/AVX2
// clones chosen at load time) computes their forces, then they are added to the grains in
// batch order (deterministic). The pair factors that do not change while a pair touches
// (r_i + r_j, R*, HertzMindlinContact::PairConstants from R* and m*) are computed once per
// list version (NeighborList::version; also when the pair or grain count changes): radii
// and masses must not change under one list version (the engine never changes them).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem/forces/ContactPairs.hpp"
#include "dem/forces/ForceLoop.hpp"
#include "dem/Vec3.hpp"

namespace granlc::dem {

class SpherePairs : public ContactPairs {
 public:
  struct ThreadStatistics {
    ThreadStatistics& operator+=(const ThreadStatistics&) { return *this; }
  };
  static constexpr const char* kName = "force loop";

  explicit SpherePairs(const HertzMindlinContact::Params& params);


  // ForceLoop's interface (dem/forces/ForceLoop.hpp).
  static void checkInputs(const Particles& p);
  void prepare(Particles& p, const LeesEdwardsBox& box, const PairListView& list, int threads);
  void visitRows(std::size_t rowBegin, std::size_t rowEnd, const Particles& p, const LeesEdwardsBox& box,
                 const PairListView& list, double dt, Vec3* F, Vec3* T, ContactStatistics& s,
                 ThreadStatistics& extra);
  void finish(const ThreadStatistics&) {}

 private:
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

};

using ContactForceLoop = ForceLoop<SpherePairs>;

}  // namespace granlc::dem
