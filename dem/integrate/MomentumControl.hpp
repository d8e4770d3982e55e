#pragma once
// Peculiar velocities v′ = v − γ̇ (y − Ly/2) x̂ (docs/dem.md): removal of the momentum
// drift and the kinetic part of the stress.
//   removeDrift: subtracts the mass-weighted mean peculiar velocity (the total peculiar
//     momentum becomes zero; round-off and the Lees–Edwards crossings otherwise let it drift);
//     returns the velocity that was removed.
//   kineticTensor: Σ_i m_i v′_α v′_β (divide by the volume for the kinetic stress).
//   kineticEnergies: translational ½ Σ m v′², rotational ½ Σ ω·Iω (ω itself, docs/dem.md).
#include <utility>

#include "dem/Vec3.hpp"

namespace granlc::dem {

struct Particles;
class LeesEdwardsBox;

class MomentumControl {
 public:
  static Vec3 removeDrift(Particles& p, const LeesEdwardsBox& box);
  static Mat3 kineticTensor(const Particles& p, const LeesEdwardsBox& box);
  static double kineticYY(const Particles& p);  // Σ m v_y² (v′_y = v_y)
  static std::pair<double, double> kineticEnergies(const Particles& p, const LeesEdwardsBox& box);
};

}  // namespace granlc::dem
