#pragma once
// A contact law composed of independent parts (docs/dem.md, "Contact law"), in the manner
// of LAMMPS's `pair granular` sub-models: a normal elastic force, a normal damping, a
// tangential force with its Coulomb limit and a rolling resistance, each a value type with
// its own Params built from the physical inputs (ContactInputs). ContactModel composes
// them; it sees only a ContactGeometry, so it works for any shape. A law is registered as
// one alias in dem/contact/ContactLaws.hpp.
//
// Signs (docs/dem.md): n points from i to j; the returned force is the force on j (i gets
// its opposite); torques τ_i = armI × F_i, τ_j = armJ × F_j. Per contact:
//   v_c = v_rel + ω_j × armJ − ω_i × armI (v_rel = centre velocity of the image of j minus
//   that of i), v_n = v_c·n, v_t = v_c − v_n n;
//   F_n = Normal(δ) − η_n v_n  (η_n from Damping; clamped at 0 when Damping clamps),
//   F_t from Tangential with F_c = max(F_n, 0) in the Coulomb limit,
//   F_j = F_n n + F_t, then Rolling adds its torques.
//
// What each part provides (all lane functions are static and branch-free, so that the
// SIMD sphere loop can inline the whole law):
//   Normal:     Params::from(ContactInputs); pairConstant(√R*) = k√R*;
//               elasticLane(kn, δ, √δ) = the elastic force; stiffnessScale()
//               (the S_n prefactor the damping needs).
//   Damping:    Params::from(ContactInputs); pairConstant(stiffnessScale, √R*, m*);
//               coefficientLane(eta, √δ) = η_n; clampsTensile().
//   Tangential: Params::from(ContactInputs); pairConstant(√R*); stiffnessLane(kt, √δ) = k_t;
//               updateLane(...) (spring update, force, Coulomb limit); friction(), dampingRatio().
//   Rolling:    Params::from(ContactInputs); torqueLane(lane) (adds to τ_i, τ_j).
#include <cmath>

#include "dem/contact/ContactGeometry.hpp"
#include "dem/contact/ContactInputs.hpp"
#include "dem/Vec3.hpp"

namespace granlc::dem {

struct ContactForce {
  Vec3 forceJ;        // on j (on i: −forceJ)
  Vec3 torqueI, torqueJ;
  double normalForce; // F_n (signed: negative = attractive, only without clamping)
  double elasticForce; // elastic part of F_n (Hertz: elastic energy = (2/5) elasticForce δ)
  double tangentialStiffness;  // k_t (for the spring energy ½ k_t |ξ|²)
  bool sliding;
};

// One contact in plain scalars, the form in which the force loops hand contacts to a law.
struct ContactLane {
  // in: geometry (ContactGeometry), centre relative velocity v_rel, ω_i, ω_j, pair constants
  double nx, ny, nz, overlap, aIx, aIy, aIz, aJx, aJy, aJz;
  double vx, vy, vz, wIx, wIy, wIz, wJx, wJy, wJz;
  double kn, kt, eta;
  // in/out: the spring ξ
  double sx, sy, sz;
  // out: force on j, torques, F_n, elastic part, k_t, Coulomb limit active
  double fx, fy, fz, tIx, tIy, tIz, tJx, tJy, tJz, fn, fel, ktOut;
  double sliding;  // 1 when |F_t| ≥ (1 − 1e-6) μp |F_n|, else 0 (a double: SIMD-friendly)
};

template <class Normal, class Damping, class Tangential, class Rolling>
class ContactModel {
 public:
  struct Params {
    typename Normal::Params normal;
    typename Damping::Params damping;
    typename Tangential::Params tangential;
    typename Rolling::Params rolling;
    static Params from(const ContactInputs& in) {
      return {Normal::Params::from(in), Damping::Params::from(in), Tangential::Params::from(in),
              Rolling::Params::from(in)};
    }
    // From physical inputs: material (E, ν), restitution e ∈ (0, 1], friction μp ∈ [0, 100].
    static Params fromMaterial(const MaterialParams& m, double restitution, double friction,
                               TensileMode tensile = TensileMode::Keep, double tangentialDamping = 0.0) {
      return from(ContactInputs{m, restitution, friction, tensile, tangentialDamping});
    }
  };

  explicit ContactModel(const Params& p)
      : normal_(p.normal), damping_(p.damping), tangential_(p.tangential), rolling_(p.rolling) {}

  const Normal& normal() const { return normal_; }
  const Damping& damping() const { return damping_; }
  const Tangential& tangential() const { return tangential_; }
  const Rolling& rolling() const { return rolling_; }

  // The factors of a pair that do not change while it touches (R*, m* fixed); the force
  // loops compute them once per neighbour-list build.
  struct PairConstants {
    double kn = 0.0;   // normal
    double kt = 0.0;   // tangential
    double eta = 0.0;  // damping
  };
  PairConstants pairConstants(double Rstar, double mStar) const {
    const double sqrtR = std::sqrt(Rstar);
    return {normal_.pairConstant(sqrtR), tangential_.pairConstant(sqrtR),
            damping_.pairConstant(normal_.stiffnessScale(), sqrtR, mStar)};
  }

  // One contact, one step: spring is the contact's history (updated). mStar = m_i m_j/(m_i + m_j).
  ContactForce compute(const ContactGeometry& g, const Vec3& vRel, const Vec3& omegaI, const Vec3& omegaJ,
                       double mStar, Vec3& spring, double dt) const {
    return compute(g, pairConstants(g.effectiveRadius, mStar), vRel, omegaI, omegaJ, spring, dt);
  }
  // The same with the pair's constants given (g.effectiveRadius is then not used).
  ContactForce compute(const ContactGeometry& g, const PairConstants& pc, const Vec3& vRel, const Vec3& omegaI,
                       const Vec3& omegaJ, Vec3& spring, double dt) const {
    ContactLane c = toLane(g, pc, vRel, omegaI, omegaJ, spring);
    computeLane(laneParams(), c, dt);
    spring = Vec3(c.sx, c.sy, c.sz);
    return fromLane(c);
  }

  // The law's constants as plain values (hoisted out of SIMD loops).
  struct LaneParams {
    double friction, dampingRatio, clamp;  // μp, η_t/η_n, 1 when the damping clamps F_n ≥ 0 else 0
    double coulombAbsolute;                // 1: F_c = |F_n| (LIGGGHTS), 0: max(F_n, 0)
    [[no_unique_address]] typename Rolling::LaneParams rolling;
  };
  LaneParams laneParams() const {
    return {tangential_.params().friction, tangential_.params().dampingRatio, damping_.clampsTensile() ? 1.0 : 0.0,
            tangential_.params().coulomb == CoulombNormal::Absolute ? 1.0 : 0.0, rolling_.laneParams()};
  }
  // The whole law on one lane, without data-dependent branches; forced inline (GCC would
  // not inline it into the SIMD loop, and the call costs ~7 % of the DEM step).
  [[gnu::always_inline]] static inline void computeLane(const LaneParams lp, ContactLane& c, double dt) {
    // v_c = v_rel + ω_j × armJ − ω_i × armI
    const double vcx = c.vx + (c.wJy * c.aJz - c.wJz * c.aJy) - (c.wIy * c.aIz - c.wIz * c.aIy);
    const double vcy = c.vy + (c.wJz * c.aJx - c.wJx * c.aJz) - (c.wIz * c.aIx - c.wIx * c.aIz);
    const double vcz = c.vz + (c.wJx * c.aJy - c.wJy * c.aJx) - (c.wIx * c.aIy - c.wIy * c.aIx);
    const double vn = vcx * c.nx + vcy * c.ny + vcz * c.nz;
    const double vtx = vcx - vn * c.nx, vty = vcy - vn * c.ny, vtz = vcz - vn * c.nz;
    const double delta = c.overlap;
    const double sqrtD = std::sqrt(delta);
    c.fel = Normal::elasticLane(c.kn, delta, sqrtD);
    const double etaN = Damping::coefficientLane(c.eta, sqrtD);
    double fn = c.fel - etaN * vn;
    const double fpos = fn > 0.0 ? fn : 0.0;
    fn = lp.clamp != 0.0 ? fpos : fn;
    const double fabsn = fn < 0.0 ? -fn : fn;
    const double fcoul = lp.coulombAbsolute != 0.0 ? fabsn : fpos;
    c.ktOut = Tangential::stiffnessLane(c.kt, sqrtD);
    double ftx, fty, ftz;
    Tangential::updateLane(lp.friction, lp.dampingRatio, c.sx, c.sy, c.sz, c.nx, c.ny, c.nz, vtx, vty, vtz,
                                 c.ktOut, etaN, fcoul, dt, ftx, fty, ftz);
    // sliding: |F_t| ≥ (1 − 1e-6) μp |F_n| (docs/dem.md "Contact law")
    const double slideAt = (1.0 - 1e-6) * lp.friction * fabsn;
    c.sliding = ftx * ftx + fty * fty + ftz * ftz >= slideAt * slideAt ? 1.0 : 0.0;
    c.fn = fn;
    c.fx = fn * c.nx + ftx;
    c.fy = fn * c.ny + fty;
    c.fz = fn * c.nz + ftz;
    // τ_j = armJ × F_j, τ_i = armI × (−F_j)
    c.tJx = c.aJy * c.fz - c.aJz * c.fy;
    c.tJy = c.aJz * c.fx - c.aJx * c.fz;
    c.tJz = c.aJx * c.fy - c.aJy * c.fx;
    c.tIx = c.aIz * c.fy - c.aIy * c.fz;
    c.tIy = c.aIx * c.fz - c.aIz * c.fx;
    c.tIz = c.aIy * c.fx - c.aIx * c.fy;
    Rolling::torqueLane(lp.rolling, c, dt);
  }

 private:
  static ContactLane toLane(const ContactGeometry& g, const PairConstants& pc, const Vec3& vRel, const Vec3& omegaI,
                            const Vec3& omegaJ, const Vec3& spring) {
    ContactLane c;
    c.nx = g.normal.x(), c.ny = g.normal.y(), c.nz = g.normal.z(), c.overlap = g.overlap;
    c.aIx = g.armI.x(), c.aIy = g.armI.y(), c.aIz = g.armI.z();
    c.aJx = g.armJ.x(), c.aJy = g.armJ.y(), c.aJz = g.armJ.z();
    c.vx = vRel.x(), c.vy = vRel.y(), c.vz = vRel.z();
    c.wIx = omegaI.x(), c.wIy = omegaI.y(), c.wIz = omegaI.z();
    c.wJx = omegaJ.x(), c.wJy = omegaJ.y(), c.wJz = omegaJ.z();
    c.kn = pc.kn, c.kt = pc.kt, c.eta = pc.eta;
    c.sx = spring.x(), c.sy = spring.y(), c.sz = spring.z();
    return c;
  }
  static ContactForce fromLane(const ContactLane& c) {
    ContactForce out;
    out.forceJ = Vec3(c.fx, c.fy, c.fz);
    out.torqueJ = Vec3(c.tJx, c.tJy, c.tJz);
    out.torqueI = Vec3(c.tIx, c.tIy, c.tIz);
    out.normalForce = c.fn;
    out.elasticForce = c.fel;
    out.tangentialStiffness = c.ktOut;
    out.sliding = c.sliding != 0.0;
    return out;
  }

  Normal normal_;
  Damping damping_;
  Tangential tangential_;
  Rolling rolling_;
};

}  // namespace granlc::dem
