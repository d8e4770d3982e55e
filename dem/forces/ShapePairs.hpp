#pragma once
// The pair visitor of the force loop for non-spherical grains (spheroids, superellipsoid
// rods; docs/dem-shapes.md; ShapeForceLoop = ForceLoop<ShapePairs>, dem/forces/ForceLoop.hpp):
// for every candidate pair of a block of rows (the pairs of the neighbour half list whose
// capsules, widened by candidateMargin, overlap: CapsulePairList; bit for bit the result of
// visiting every listed pair): ShapeContact::detect (ShapePrefilter bounding spheres and
// capsules, then the common-normal Newton, warm-started from the contact history) →
// HertzMindlinContact (the same law as the sphere loop) → force on j and −force on i,
// torques with the lever arms; per-step statistics including the Newton failures.
//
// Contact point: the middle of the overlap region along the contact normal, i.e. the
// midpoint of the two surface points ShapeContact returns (for spheres exactly
// SphereContact's point, docs/dem.md), armJ = armI − d, so that the pair's forces and
// torques conserve linear and angular momentum exactly (up to round-off).
//
// Failures (ShapeContactStatus::NoConvergence / NonFinite): counted in
// shapeStatistics().newtonFailures (time series newton_failures), the pair gets no force
// this step and its history is reset (a cold start next step). Never silent.
#include <cstddef>
#include <vector>

#include "dem/forces/ContactPairs.hpp"
#include "dem/forces/CapsulePairList.hpp"
#include "dem/forces/ForceLoop.hpp"
#include "dem/shape/ShapeContact.hpp"
#include "dem/Vec3.hpp"

namespace granlc::dem {

struct ShapeLoopStatistics {
  std::size_t newtonFailures = 0;   // detections that failed (this step)
  std::size_t detections = 0;       // pairs that went past the prefilter into Newton
  std::size_t newtonIterations = 0; // Newton steps of all detections
  std::size_t coldRestarts = 0;     // warm start failed, cold start used
  std::size_t fallbacks = 0;        // dual bisection used

  ShapeLoopStatistics& operator+=(const ShapeLoopStatistics& o) {
    newtonFailures += o.newtonFailures;
    detections += o.detections;
    newtonIterations += o.newtonIterations;
    coldRestarts += o.coldRestarts;
    fallbacks += o.fallbacks;
    return *this;
  }
};

class ShapePairs : public ContactPairs {
 public:
  using ThreadStatistics = ShapeLoopStatistics;
  static constexpr const char* kName = "shape force loop";

  // candidateMargin [d]: CapsulePairList margin (only speed depends on it).
  ShapePairs(const HertzMindlinContact::Params& params, const ShapeContactOptions& options,
             double candidateMargin = CapsulePairList::kDefaultMargin);

  const ShapeLoopStatistics& shapeStatistics() const { return shapeStats_; }
  // Newton failures since construction (or setTotalFailures, after a resume).
  std::size_t totalFailures() const { return totalFailures_; }
  void setTotalFailures(std::size_t n) { totalFailures_ = n; }

  const ShapeContact& detector() const { return contact_; }
  const CapsulePairList& candidates() const { return candidates_; }

  // ForceLoop's interface (dem/forces/ForceLoop.hpp); needs p.shaped() (Particles::setShapes).
  static void checkInputs(const Particles& p);
  void prepare(Particles& p, const LeesEdwardsBox& box, const PairListView& list, int threads);
  void visitRows(std::size_t rowBegin, std::size_t rowEnd, const Particles& p, const LeesEdwardsBox& box,
                 const PairListView& list, double dt, Vec3* F, Vec3* T, ContactStatistics& s,
                 ShapeLoopStatistics& ss);
  void finish(const ShapeLoopStatistics& total);

 private:
  ShapeContact contact_;
  CapsulePairList candidates_;
  std::vector<Mat3> rotation_;  // body → lab of every grain, this step
  ShapeLoopStatistics shapeStats_;
  std::size_t totalFailures_ = 0;
};

using ShapeForceLoop = ForceLoop<ShapePairs>;

}  // namespace granlc::dem
