#include "dem/DemEngine.hpp"

#include "dem/integrate/MomentumControl.hpp"
#include "dem/integrate/StateCheck.hpp"

namespace granlc::dem {

DemEngine::DemEngine(Particles particles, const LeesEdwardsBox& box, const HertzMindlinContact::Params& contact,
                     const Options& options)
    : p_(std::move(particles)),
      box_(box),
      options_(options),
      list_(options.skin),
      forces_(contact),
      shapeForces_(p_.shaped() ? std::make_unique<ShapeForceLoop>(contact, options.shapeContact, options.candidateMargin) : nullptr),
      verlet_(p_.shaped() ? static_cast<const RotationIntegrator&>(noSquish_)
                          : static_cast<const RotationIntegrator&>(rotation_)) {
  if (p_.shaped()) NoSquishRotation::validate(p_);
}

void DemEngine::computeForces() {
  if (shapeForces_)
    shapeForces_->compute(p_, box_, list_, options_.dt);
  else
    forces_.compute(p_, box_, list_, options_.dt);
}

void DemEngine::initialize() {
  box_.wrapAll(p_);
  list_.build(p_, box_);
  ++builds_;
  computeForces();
}

void DemEngine::step() {
  const double dt = options_.dt;
  verlet_.firstHalf(p_, box_, dt);
  if (list_.needsRebuild(p_, box_)) {
    checkState();
    list_.build(p_, box_);
    ++builds_;
  }
  computeForces();
  verlet_.secondHalf(p_, dt);
  if (options_.momentumRemoval) MomentumControl::removeDrift(p_, box_);
}

void DemEngine::checkState() const { StateCheck::require(p_, box_, options_.dt, options_.skin); }

Mat3 DemEngine::pressureTensor() const {
  return (MomentumControl::kineticTensor(p_, box_) + contactStatistics().virial) / box_.volume();
}

double DemEngine::pressureYY() const {
  return (MomentumControl::kineticYY(p_) + contactStatistics().virial(1, 1)) / box_.volume();
}

double DemEngine::pressureMean() const {
  double k = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    double vx = p_.v[i].x() - box_.streamingVelocity(p_.x[i].y());
    k += p_.mass[i] * (vx * vx + p_.v[i].y() * p_.v[i].y() + p_.v[i].z() * p_.v[i].z());
  }
  return (k + contactStatistics().virial.trace()) / (3.0 * box_.volume());
}

double DemEngine::totalEnergy() const {
  const auto [t, r] = MomentumControl::kineticEnergies(p_, box_);
  return t + r + contactStatistics().normalEnergy;
}

}  // namespace granlc::dem
