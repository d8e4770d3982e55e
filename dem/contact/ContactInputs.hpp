#pragma once
// The physical inputs of a contact law (docs/model.md §3), from which every part of a
// composed law (dem/contact/ContactModel.hpp) builds its Params.
#include "dem/contact/MaterialParams.hpp"

namespace granlc::dem {

// The normal force of the Coulomb limit |F_t| <= μp F_c (dem/contact/MindlinTangential.hpp):
// Positive F_c = max(F_n, 0) (no friction while the damped force is tensile); Absolute
// F_c = |F_n| (LIGGGHTS-PUBLIC's tangential history model).
enum class CoulombNormal { Positive, Absolute };

// Tensile part of the normal force (dem/contact/NormalDamping.hpp): Keep lets F_n become
// attractive near the end of a damped contact (as LAMMPS pair granular); Clamp F_n ≥ 0.
enum class TensileMode { Keep, Clamp };

struct ContactInputs {
  MaterialParams material;          // E, ν
  double restitution = 0.1;         // e ∈ (0, 1]
  double friction = 0.5;            // μp ∈ [0, 100]
  TensileMode tensile = TensileMode::Keep;
  double tangentialDamping = 0.0;   // η_t/η_n ≥ 0
  CoulombNormal coulomb = CoulombNormal::Positive;
};

}  // namespace granlc::dem
