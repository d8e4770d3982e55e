#pragma once
// The rotational half of the time step, as a strategy: VelocityVerlet calls halfKick(dt)
// (ω changed by the torque over dt/2) before and after the force evaluation and drift(dt)
// once in between, so a
// shape-specific scheme (SphereRotation for spheres; NoSquishRotation with body-frame angular
// momentum for spheroids and rods) plugs in without touching the translation.
// Frames: Particles.hpp (ω and the torque in the lab frame, q body → lab).
#include <cstddef>

namespace granlc::dem {

struct Particles;

class RotationIntegrator {
 public:
  virtual ~RotationIntegrator() = default;
  // Angular velocity update by the torque over dt/2.
  virtual void halfKick(Particles& p, double dt) const = 0;
  // Orientation update over the full step dt.
  virtual void drift(Particles& p, double dt) const = 0;
};

}  // namespace granlc::dem
