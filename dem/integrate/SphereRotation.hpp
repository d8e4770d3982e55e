#pragma once
// Rotation of spheres (isotropic inertia I = inertia.x(), docs/model.md §3): the angular
// velocity is integrated with the torque, ω ← ω + τ (dt/2) / I per half kick (no gyroscopic term for an
// isotropic body), and the quaternion is rotated exactly by the angle |ω| dt about ω:
// q ← exp(½ ω dt) q, renormalised (sin/cos replaced by their Taylor series to
// double precision for |ω| dt < 0.02). For spheres the orientation never feeds back into the
// forces; it is integrated so that u = q·ẑ (snapshots, dumps) follows the grain's spin.
#include "dem/integrate/RotationIntegrator.hpp"

namespace granlc::dem {

class SphereRotation final : public RotationIntegrator {
 public:
  void halfKick(Particles& p, double dt) const override;
  void drift(Particles& p, double dt) const override;
};

}  // namespace granlc::dem
