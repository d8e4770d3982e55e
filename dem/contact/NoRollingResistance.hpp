#pragma once
// The rolling-resistance part of a composed contact law (dem/contact/ContactModel.hpp)
// when there is none: no torque beyond the contact force's. A rolling-resistance model
// (e.g. an elastic–plastic spring on the relative rolling displacement, as LAMMPS's `rolling
// sds`) takes its place with the same interface: Params::from(ContactInputs), laneParams(),
// torqueLane(LaneParams, ContactLane&, dt) adding to τ_i and τ_j.
#include "dem/contact/ContactInputs.hpp"

namespace granlc::dem {

struct ContactLane;

class NoRollingResistance {
 public:
  struct Params {
    static Params from(const ContactInputs&) { return {}; }
  };
  struct LaneParams {};
  explicit NoRollingResistance(const Params&) {}
  LaneParams laneParams() const { return {}; }
  [[gnu::always_inline]] static inline void torqueLane(LaneParams, ContactLane&, double) {}
};

}  // namespace granlc::dem
