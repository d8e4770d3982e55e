#pragma once
// The time stepper of the DEM engine: grains, Lees–Edwards box, neighbour list, contact
// force loop and velocity Verlet (with SphereRotation), one step() at a time. The protocol
// (stages, barostat, sampling) is DemSimulation's; tests drive DemEngine directly.
//
// One step (docs/dem.md; VelocityVerlet.hpp):
//   firstHalf (kick, drift, box.advance, wrap) → rebuild the neighbour list if
//   needsRebuild() → forces (ContactForceLoop) → secondHalf (kick) → remove the momentum
//   drift (optional).
// No allocation happens per step (the list and the force loop keep their buffers).
//
// Shapes (docs/dem-shapes.md): when the grains carry shapes (Particles::shaped()), the
// forces come from ShapeForceLoop (prefilter → common-normal Newton → the same contact law)
// and the rotation from NoSquishRotation; spheres keep ContactForceLoop and SphereRotation.
// contactStatistics() and history() give the active loop's.
#include <cstdint>
#include <memory>

#include "dem/forces/SpherePairs.hpp"
#include "dem/contact/ContactLaws.hpp"
#include "dem/LeesEdwardsBox.hpp"
#include "dem/forces/NeighborList.hpp"
#include "dem/Particles.hpp"
#include "dem/integrate/NoSquishRotation.hpp"
#include "dem/shape/ShapeContact.hpp"
#include "dem/forces/ShapePairs.hpp"
#include "dem/integrate/SphereRotation.hpp"
#include "dem/integrate/VelocityVerlet.hpp"

namespace granlc::dem {

class DemEngine {
 public:
  struct Options {
    double dt = 1e-3;
    double skin = 0.3;
    bool momentumRemoval = true;
    ShapeContactOptions shapeContact;  // used only for shaped grains
    // shaped grains: margin of the candidate list (CapsulePairList) [d]; speed only
    double candidateMargin = CapsulePairList::kDefaultMargin;
  };

  DemEngine(Particles particles, const LeesEdwardsBox& box, const HertzMindlinContact::Params& contact,
            const Options& options);

  // Build the neighbour list and compute the forces of the current state (before the
  // first step; not after a restore, which brings the forces with it).
  void initialize();
  void step();
  // NumericalError when the state is not finite or a grain moved more than half the skin in
  // one step (dem/integrate/StateCheck.hpp); step() runs it at every neighbour-list rebuild.
  void checkState() const;

  Particles& particles() { return p_; }
  const Particles& particles() const { return p_; }
  LeesEdwardsBox& box() { return box_; }
  const LeesEdwardsBox& box() const { return box_; }
  NeighborList& neighbors() { return list_; }
  const NeighborList& neighbors() const { return list_; }
  ContactForceLoop& forces() { return forces_; }
  const ContactForceLoop& forces() const { return forces_; }
  // The shape loop (null for spheres).
  bool shaped() const { return shapeForces_ != nullptr; }
  ShapeForceLoop* shapeForces() { return shapeForces_.get(); }
  const ShapeForceLoop* shapeForces() const { return shapeForces_.get(); }
  // The active loop's statistics and contact history.
  const ContactStatistics& contactStatistics() const {
    return shapeForces_ ? shapeForces_->statistics() : forces_.statistics();
  }
  ContactHistory& history() { return shapeForces_ ? shapeForces_->history() : forces_.history(); }
  const ContactHistory& history() const { return shapeForces_ ? shapeForces_->history() : forces_.history(); }
  // Newton failures of the shape loop: last step, and in total (0 for spheres).
  std::size_t newtonFailures() const { return shapeForces_ ? shapeForces_->shapeStatistics().newtonFailures : 0; }
  std::size_t totalNewtonFailures() const { return shapeForces_ ? shapeForces_->totalFailures() : 0; }
  const Options& options() const { return options_; }
  double dt() const { return options_.dt; }

  std::uint64_t builds() const { return builds_; }
  void setBuilds(std::uint64_t b) { builds_ = b; }

  // Pressure tensor (kinetic + contact virial)/V of the current state (docs/dem.md).
  Mat3 pressureTensor() const;
  // Its yy and trace/3 parts, cheaply (per step for the barostat).
  double pressureYY() const;
  double pressureMean() const;
  // Kinetic (peculiar, translational + rotational) + Hertz elastic energy.
  double totalEnergy() const;

 private:
  Particles p_;
  LeesEdwardsBox box_;
  Options options_;
  NeighborList list_;
  ContactForceLoop forces_;
  std::unique_ptr<ShapeForceLoop> shapeForces_;
  SphereRotation rotation_;
  NoSquishRotation noSquish_;
  VelocityVerlet verlet_;
  std::uint64_t builds_ = 0;

  void computeForces();
};

}  // namespace granlc::dem
