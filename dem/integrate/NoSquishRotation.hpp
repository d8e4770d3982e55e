#pragma once
// Rotation of rigid non-spherical grains: a symplectic, time-reversible splitting in the
// NO_SQUISH family (Miller et al., J. Chem. Phys. 116, 8649 (2002); Dullweber, Leimkuhler
// and McLachlan, J. Chem. Phys. 107, 5840 (1997)). docs/rotation.md describes the scheme,
// the step order and the measured conservation.
//
// State and frames (docs/dem.md, dem/Particles.hpp): q is the body → lab rotation (R),
// Particles::omega the lab-frame angular velocity ω, Particles::inertia the principal
// moments (I1, I2, I3) about the body axes x, y, z (z = symmetry axis u), torque the lab
// torque τ. The scheme works on the body-frame angular momentum π = I ∘ (Rᵀ ω)
// (componentwise product; lab angular momentum L = R π); ω is converted to π and back
// exactly (an invertible linear map at fixed q), so ω stays the only stored state and no
// array has to be added to Particles.
//
// One time step, the same calling pattern as SphereRotation:
//   halfKick(p, dt);   // L ← L + (dt/2) τ                       (τ from the last force call)
//   drift(p, dt);      // torque-free rotation of (q, π) over dt  (the gyroscopic term)
//   … positions drift, forces and torques recomputed …
//   halfKick(p, dt);   // L ← L + (dt/2) τ
// The kick changes L by exactly (dt/2) τ; the drift conserves L and |q| (to round-off);
// the kinetic energy is conserved by the drift only up to O(dt²) bounded oscillations
// (except where the drift is exact, see Splitting).
#include <cstddef>

#include "dem/Particles.hpp"
#include "dem/integrate/RotationIntegrator.hpp"
#include "dem/Vec3.hpp"

namespace granlc::dem {

// A RotationIntegrator (dem/integrate/RotationIntegrator.hpp): VelocityVerlet takes it in place of
// SphereRotation for spheroids and rods (it also handles spheres, exactly).
class NoSquishRotation final : public RotationIntegrator {
 public:
  // How the torque-free Hamiltonian T(π) = Σ_k π_k²/(2 I_k) is split into exactly
  // integrable free rotations about body axes.
  //  Spherical (default): T = |π|²/(2 I_r) + Σ_{k≠r} (1/I_k − 1/I_r) π_k²/2, with the
  //    reference axis r chosen per grain to minimise the product of the two remaining
  //    coefficients. |π|² is a Casimir, so its flow (a rotation about the fixed lab L)
  //    commutes with the others; the drift is S(dt) ∘ A(dt/2) B(dt) A(dt/2). This is EXACT
  //    for spheres (I1 = I2 = I3: rotation by |ω| dt about ω) and for symmetric tops
  //    (I1 = I2 ≠ I3, spheroids and axisymmetric rods: one of A, B vanishes and the two
  //    remaining flows commute), second order for asymmetric tops.
  //  Classic: Miller et al.'s NO_SQUISH sequence Z(dt/2) Y(dt/2) X(dt) Y(dt/2) Z(dt/2) of
  //    free rotations with T_k = π_k²/(2 I_k); second order for every body, kept as the
  //    textbook reference.
  enum class Splitting { Spherical, Classic };

  explicit NoSquishRotation(Splitting splitting = Splitting::Spherical) : splitting_(splitting) {}
  Splitting splitting() const { return splitting_; }

  // Throws ParameterError unless every grain has finite principal moments > 0 obeying the
  // triangle inequality I_i ≤ I_j + I_k (any rigid body does), and a unit quaternion
  // (|q| within 1e-6 of 1). Call once before a run; the step functions do not re-check.
  static void validate(const Particles& p);

  // ω ← ω + (h/2) R I⁻¹ Rᵀ τ for every grain, i.e. L ← L + (h/2) τ. h may be negative
  // (backwards in time); it must be finite (ParameterError "dt" otherwise).
  void halfKick(Particles& p, double h) const override;
  void halfKick(Particles& p, double h, std::size_t begin, std::size_t end) const;
  // Torque-free rotation of every grain over h: q and ω updated, L unchanged. q is
  // renormalised after the rotation (the scheme preserves |q| exactly in exact arithmetic;
  // this removes the round-off drift, which the ω ↔ π conversion would otherwise amplify).
  void drift(Particles& p, double h) const override;
  void drift(Particles& p, double h, std::size_t begin, std::size_t end) const;

  // ---- one grain (principal-axis kernels, used by the loops above and by tests) ----
  // π = I ∘ (Rᵀ ω): body-frame angular momentum from the lab angular velocity.
  static Vec3 bodyMomentum(const Quat& q, const Vec3& inertia, const Vec3& omegaLab);
  // ω = R (π / I): lab angular velocity from the body-frame angular momentum.
  static Vec3 labOmega(const Quat& q, const Vec3& inertia, const Vec3& piBody);
  // L = R I Rᵀ ω.
  static Vec3 labAngularMomentum(const Quat& q, const Vec3& inertia, const Vec3& omegaLab);
  // T = ½ ω · (R I Rᵀ ω).
  static double kineticEnergy(const Quat& q, const Vec3& inertia, const Vec3& omegaLab);

  // Exact flow of π_k²/2 · rate over time h about body axis k ∈ {0, 1, 2}: the body turns
  // by θ = rate · π_k · h about its axis k (q ← q ⊗ exp(θ e_k / 2)) and π turns by −θ about
  // e_k, so that L = R π is unchanged.
  static void rotateAboutBodyAxis(Quat& q, Vec3& piBody, int axis, double rate, double h);
  // Exact flow of |π|²/(2 I_r) over h: the body turns by |π| h / I_r about its body axis
  // π̂ (q ← q ⊗ exp(θ π̂ / 2)); π unchanged.
  static void rotateSpherical(Quat& q, const Vec3& piBody, double inverseInertia, double h);
  // The drift of one grain over h with the given splitting.
  static void freeRotation(Quat& q, Vec3& piBody, const Vec3& inertia, double h,
                           Splitting splitting);

 private:
  Splitting splitting_;
};

}  // namespace granlc::dem
