#pragma once
// Velocity Verlet for the translation of the grains in the Lees–Edwards box, with the
// rotation delegated to a RotationIntegrator (SphereRotation for spheres).
//
// One step is   firstHalf(dt) → forces at the new positions → secondHalf(dt):
//   firstHalf:  v += F/m dt/2, ω kick dt/2; x += v dt; q drift dt; box.advance(dt)
//               (offset += γ̇ Ly dt); wrap into the primary box (a y crossing shifts x by
//               the offset and v_x by the velocity jump γ̇ Ly, LeesEdwardsBox.hpp);
//   secondHalf: v += F/m dt/2, ω kick dt/2.
// Velocities are total (lab) velocities (docs/dem.md), so the streaming flow needs no
// extra term: a grain keeps its lab velocity in the bulk and its peculiar velocity across
// the boundary.
namespace granlc::dem {

struct Particles;
class LeesEdwardsBox;
class RotationIntegrator;

class VelocityVerlet {
 public:
  explicit VelocityVerlet(const RotationIntegrator& rotation) : rotation_(rotation) {}
  void firstHalf(Particles& p, LeesEdwardsBox& box, double dt) const;
  void secondHalf(Particles& p, double dt) const;

 private:
  const RotationIntegrator& rotation_;
};

}  // namespace granlc::dem
