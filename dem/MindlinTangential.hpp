#pragma once
// Mindlin tangential spring with Coulomb limit (DESIGN.md §4):
//   k_t = 8 G* √(R* δ)   (G* from MaterialParams),
// spring ξ (stored in the contact history) = accumulated tangential displacement of the
// contact point of j relative to i. Each step (order as in LIGGGHTS' tangential_history):
//   1. rotate ξ into the current tangent plane: remove its normal component and rescale
//      to the old |ξ|;
//   2. ξ += v_t dt, v_t = tangential part of the contact-point relative velocity;
//   3. F_t = −k_t ξ − η_t v_t (force on j; i gets −F_t), η_t = dampingRatio · η_n
//      (η_n the normal damping coefficient of the contact; default dampingRatio = 0);
//   4. Coulomb: if |F_t| > μp F_c, with F_c = max(total normal force (elastic + damping), 0),
//      F_t is scaled to μp F_c and the spring reset to the sliding value
//      ξ = −(F_t + η_t v_t)/k_t; the contact is then "sliding".
// μp ∈ [0, 100]. ½ k_t |ξ|² is reported as the tangential spring energy (not an exact
// potential for Mindlin since k_t depends on δ).
#include <cmath>

#include "dem/MaterialParams.hpp"
#include "dem/Vec3.hpp"

namespace granlc::dem {

class MindlinTangential {
 public:
  struct Params {
    double effectiveShear = 0.0;  // G*
    double friction = 0.5;        // μp ∈ [0, 100]
    double dampingRatio = 0.0;    // η_t / η_n ≥ 0 (0: no tangential damping, the default)
    // Throws ParameterError for μp outside [0, 100] or dampingRatio < 0.
    static Params fromMaterial(const MaterialParams& m, double friction, double dampingRatio = 0.0);
  };

  struct Result {
    Vec3 force;    // tangential force on j
    bool sliding;  // Coulomb limit active
  };

  explicit MindlinTangential(const Params& p);

  const Params& params() const { return p_; }
  double stiffness(double overlap, double Rstar) const { return 8.0 * p_.effectiveShear * std::sqrt(Rstar * overlap); }

  // One step of the spring: updates ξ in place. n unit normal (i → j), vt tangential
  // contact-point velocity of j relative to i (vt·n = 0), kt = stiffness(δ, R*),
  // etaN the normal damping coefficient, fnCoulomb = max(F_n total, 0).
  Result update(Vec3& spring, const Vec3& n, const Vec3& vt, double kt, double etaN, double fnCoulomb,
                double dt) const {
    // 1. rotate into the tangent plane, keeping |ξ|.
    const double s2 = spring.squaredNorm();
    if (s2 > 0.0) {
      spring -= spring.dot(n) * n;
      const double p2 = spring.squaredNorm();
      if (p2 > 0.0) spring *= std::sqrt(s2 / p2);
    }
    // 2. accumulate.
    spring += vt * dt;
    // 3. force.
    const double etaT = p_.dampingRatio * etaN;
    Vec3 f = -kt * spring - etaT * vt;
    // 4. Coulomb.
    const double fmax = p_.friction * fnCoulomb;
    const double f2 = f.squaredNorm();
    if (f2 > fmax * fmax) {
      if (f2 > 0.0) f *= fmax / std::sqrt(f2);
      spring = (f + etaT * vt) * (-1.0 / kt);
      return {f, true};
    }
    return {f, false};
  }

 private:
  Params p_;
};

}  // namespace granlc::dem
