#pragma once
// Viscous normal damping of the Hertz contact, in the LIGGGHTS/Tsuji form (docs/model.md §3):
//   F_d = −η_n v_n,   η_n = C √(m* S_n),   S_n = 2 E* √(R* δ)   (HertzNormal::stiffness),
// with v_n = v_rel·n the normal relative velocity (positive when separating, docs/dem.md)
// and m* = m_i m_j/(m_i + m_j). The total normal force on j along +n is
// F_n = k √R* δ^{3/2} − η_n v_n.
//
// The prefactor C is calibrated, not taken from the linear-oscillator formula
// C_Tsuji = −2√(5/6) ln e/√(ln²e + π²): with x = δ/δ₀, τ = t v₀/δ₀, δ₀ = (m* v₀²/(k√R*))^{2/5}
// a head-on collision obeys the parameter-free ODE
//   x'' = −(x^{3/2} + b x^{1/4} x'),  b = √(3/2) C,  x(0) = 0, x'(0) = 1,
// so its restitution e(b) depends on C alone. The constructor finds C with e(C) = e by a
// GSL Brent root search over an accurate GSL odeiv2 (rk8pd) integration of that ODE
// (calibrations are cached per (e, mode), the force loop never repeats them).
//
// Tensile forces (two modes, each with its own calibration so that e is returned):
//   Keep  (default, as LAMMPS pair granular and the LAMMPS benchmark): F_n may become
//         attractive near the end of the contact;
//   Clamp: F_n = max(F_n, 0).
// e ∈ (0, 1]; e = 1 means no damping (C = 0).
// The damping part of a composed contact law (dem/contact/ContactModel.hpp).
#include <cmath>

#include "dem/contact/ContactInputs.hpp"

namespace granlc::dem {

class NormalDamping {
 public:
  struct Params {
    double restitution = 0.1;
    TensileMode tensile = TensileMode::Keep;
    static Params from(const ContactInputs& in) { return {in.restitution, in.tensile}; }
  };

  // Throws ParameterError("restitution", …) unless e ∈ (0, 1].
  explicit NormalDamping(const Params& p);

  const Params& params() const { return p_; }
  double prefactor() const { return C_; }  // C
  bool clampsTensile() const { return p_.tensile == TensileMode::Clamp; }
  // The pair constant eta = C √(s m* √R*) of η_n = eta δ^{1/4}, for a normal stiffness
  // S_n = s √(R* δ) (s = HertzNormal::stiffnessScale() = 2 E*).
  double pairConstant(double stiffnessScale, double sqrtR, double effectiveMass) const {
    return C_ * std::sqrt(stiffnessScale * effectiveMass * sqrtR);
  }
  [[gnu::always_inline]] static inline double coefficientLane(double eta, double sqrtDelta) {
    return eta * std::sqrt(sqrtDelta);  // C √(m* S_n)
  }

  // C of the linear spring–dashpot relation (what LIGGGHTS uses), for comparison.
  static double tsujiPrefactor(double restitution);

  // The dimensionless head-on impact for a given C: restitution −x'(end) and contact
  // duration τ_c (x back to 0), in units δ₀/v₀ (see above).
  struct Impact {
    double restitution;
    double duration;
    double maxOverlap;  // x_max
  };
  static Impact dimensionlessImpact(double prefactor, TensileMode mode);
  // The C for which dimensionlessImpact(C, mode).restitution = e (no cache).
  static double calibrate(double restitution, TensileMode mode);

 private:
  Params p_;
  double C_ = 0.0;
};

}  // namespace granlc::dem
