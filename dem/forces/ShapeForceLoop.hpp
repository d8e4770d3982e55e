#pragma once
// The contact force loop for non-spherical grains (spheroids, superellipsoid rods;
// docs/dem-shapes.md): zero forces and torques, then for every candidate pair (the pairs
// of the neighbour half list whose capsules, widened by candidateMargin, overlap:
// CapsulePairList; bit for bit the result of visiting every listed pair): ShapeContact::detect
// (ShapePrefilter bounding spheres and capsules, then the common-normal Newton,
// warm-started from the contact history) →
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
//
// Stress, energy and threading exactly as ContactForceLoop (dem/forces/ContactForceLoop.hpp):
// virial Σ d ⊗ F_j, OpenMP over rows with a static schedule, per-thread buffers added in
// thread order (bitwise reproducible for a given thread count).
#include <cstddef>
#include <vector>

#include "dem/forces/CapsulePairList.hpp"
#include "dem/forces/ContactForceLoop.hpp"
#include "dem/contact/ContactHistory.hpp"
#include "dem/contact/HertzMindlinContact.hpp"
#include "dem/shape/ShapeContact.hpp"
#include "dem/Vec3.hpp"

namespace granlc::dem {

struct Particles;
class LeesEdwardsBox;
class NeighborList;

struct ShapeLoopStatistics {
  std::size_t newtonFailures = 0;   // detections that failed (this step)
  std::size_t detections = 0;       // pairs that went past the prefilter into Newton
  std::size_t newtonIterations = 0; // Newton steps of all detections
  std::size_t coldRestarts = 0;     // warm start failed, cold start used
  std::size_t fallbacks = 0;        // dual bisection used
};

class ShapeForceLoop {
 public:
  // candidateMargin [d]: CapsulePairList margin (only speed depends on it).
  ShapeForceLoop(const HertzMindlinContact::Params& params, const ShapeContactOptions& options,
                 double candidateMargin = CapsulePairList::kDefaultMargin);

  // One step: needs p.shaped() (Particles::setShapes). As ContactForceLoop::compute.
  void compute(Particles& p, const LeesEdwardsBox& box, const NeighborList& list, double dt);
  void compute(Particles& p, const LeesEdwardsBox& box, const PairListView& list, double dt);

  const ContactStatistics& statistics() const { return stats_; }
  const ShapeLoopStatistics& shapeStatistics() const { return shapeStats_; }
  // Newton failures since construction (or setTotalFailures, after a resume).
  std::size_t totalFailures() const { return totalFailures_; }
  void setTotalFailures(std::size_t n) { totalFailures_ = n; }
  Mat3 contactStress(double volume) const { return stats_.virial / volume; }

  const HertzMindlinContact& law() const { return law_; }
  const ShapeContact& detector() const { return contact_; }
  const CapsulePairList& candidates() const { return candidates_; }
  ContactHistory& history() { return history_; }
  const ContactHistory& history() const { return history_; }

 private:
  struct ThreadBuffer {
    std::vector<Vec3> force, torque;
    ContactStatistics stats;
    ShapeLoopStatistics shape;
  };

  HertzMindlinContact law_;
  ShapeContact contact_;
  ContactHistory history_;
  CapsulePairList candidates_;
  std::vector<ThreadBuffer> buffers_;
  std::vector<Mat3> rotation_;  // body → lab of every grain, this step
  ContactStatistics stats_;
  ShapeLoopStatistics shapeStats_;
  std::size_t totalFailures_ = 0;
};

}  // namespace granlc::dem
