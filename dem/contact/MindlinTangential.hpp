#pragma once
// Mindlin tangential spring with Coulomb limit (docs/model.md §3):
//   k_t = 8 G* √(R* δ)   (G* from MaterialParams),
// spring ξ (stored in the contact history) = accumulated tangential displacement of the
// contact point of j relative to i. Each step (order as in LIGGGHTS' tangential_history):
//   1. rotate ξ into the current tangent plane: remove its normal component and rescale
//      to the old |ξ|;
//   2. ξ += v_t dt, v_t = tangential part of the contact-point relative velocity;
//   3. F_t = −k_t ξ − η_t v_t (force on j; i gets −F_t), η_t = dampingRatio · η_n
//      (η_n the normal damping coefficient of the contact; default dampingRatio = 0);
//   4. Coulomb: if |F_t| > μp F_c, with F_c = max(F_n, 0) (coulomb Positive, default) or
//      |F_n| (Absolute, as LIGGGHTS) of the total normal force F_n (elastic + damping),
//      F_t is scaled to μp F_c and the spring reset to the sliding value
//      ξ = −(F_t + η_t v_t)/k_t.
// A contact is reported as sliding when |F_t| ≥ (1 − 1e-6) μp |F_n| (the same definition
// for either choice of F_c; ContactModel::computeLane).
// μp ∈ [0, 100]. ½ k_t |ξ|² is reported as the tangential spring energy (not an exact
// potential for Mindlin since k_t depends on δ).
// The tangential part of a composed contact law (dem/contact/ContactModel.hpp).
#include <cmath>

#include "dem/contact/ContactInputs.hpp"

namespace granlc::dem {

class MindlinTangential {
 public:
  struct Params {
    double effectiveShear = 0.0;  // G*
    double friction = 0.5;        // μp ∈ [0, 100]
    double dampingRatio = 0.0;    // η_t / η_n ≥ 0 (0: no tangential damping, the default)
    CoulombNormal coulomb = CoulombNormal::Positive;  // F_c of the Coulomb limit
    // Throws ParameterError for μp outside [0, 100] or dampingRatio < 0.
    static Params fromMaterial(const MaterialParams& m, double friction, double dampingRatio = 0.0);
    static Params from(const ContactInputs& in) {
      Params p = fromMaterial(in.material, in.friction, in.tangentialDamping);
      p.coulomb = in.coulomb;
      return p;
    }
  };

  explicit MindlinTangential(const Params& p);

  const Params& params() const { return p_; }
  // The pair constant kt = 8 G* √R* (given √R*) of k_t = kt √δ.
  double pairConstant(double sqrtR) const { return eightGstar_ * sqrtR; }
  [[gnu::always_inline]] static inline double stiffnessLane(double kt, double sqrtDelta) {
    return kt * sqrtDelta;  // 8 G* √(R* δ)
  }

  // One step of the spring on plain scalars: updates ξ = (sx, sy, sz) in place and sets the
  // tangential force (fx, fy, fz) (the sliding statistic is ContactModel::computeLane's). n unit normal (i → j), vt tangential contact-point velocity of j relative to i
  // (vt·n = 0), kt = k_t, etaN the normal damping coefficient, fnCoulomb = F_c ≥ 0.
  // Without data-dependent branches (selects only), so a SIMD loop over many contacts can
  // inline it (SpherePairs).
  // (Static, with μp and the damping ratio as values: no member load inside a SIMD loop.)
  [[gnu::always_inline]] static inline void updateLane(double friction, double dampingRatio, double& sx, double& sy, double& sz, double nx, double ny, double nz, double vtx, double vty,
                  double vtz, double kt, double etaN, double fnCoulomb, double dt, double& fx, double& fy,
                  double& fz) {
    // 1. rotate into the tangent plane, keeping |ξ|.
    const double s2 = sx * sx + sy * sy + sz * sz;
    const double sn = sx * nx + sy * ny + sz * nz;
    sx -= sn * nx;
    sy -= sn * ny;
    sz -= sn * nz;
    const double p2 = sx * sx + sy * sy + sz * sz;
    // (Every operation is evaluated unconditionally and only its result selected, so the
    // compiler can if-convert the lane without speculating a possibly trapping division.)
    const bool rescale = (s2 > 0.0) & (p2 > 0.0);
    const double keep = std::sqrt((rescale ? s2 : 1.0) / (rescale ? p2 : 1.0));
    sx *= keep;
    sy *= keep;
    sz *= keep;
    // 2. accumulate.
    sx += vtx * dt;
    sy += vty * dt;
    sz += vtz * dt;
    // 3. force.
    const double etaT = dampingRatio * etaN;
    fx = -kt * sx - etaT * vtx;
    fy = -kt * sy - etaT * vty;
    fz = -kt * sz - etaT * vtz;
    // 4. Coulomb (f2 > fmax² ≥ 0 implies f2 > 0).
    const double fmax = friction * fnCoulomb;
    const double f2 = fx * fx + fy * fy + fz * fz;
    const bool sliding = f2 > fmax * fmax;
    const double limited = (sliding ? fmax : 1.0) / std::sqrt(sliding ? f2 : 1.0);
    const double scale = sliding ? limited : 1.0;
    fx *= scale;
    fy *= scale;
    fz *= scale;
    const double back = -1.0 / kt;
    const double rx = (fx + etaT * vtx) * back, ry = (fy + etaT * vty) * back, rz = (fz + etaT * vtz) * back;
    sx = sliding ? rx : sx;
    sy = sliding ? ry : sy;
    sz = sliding ? rz : sz;
  }

 private:
  Params p_;
  double eightGstar_;
};

}  // namespace granlc::dem
