#pragma once
// The composed contact model (docs/model.md §3): HertzNormal + NormalDamping (normal),
// MindlinTangential (tangential, Coulomb limit). It sees only a ContactGeometry, so it
// works for any shape. Signs (docs/dem.md): n points from i to j; the returned force is
// the force on j (i gets its opposite); torques τ_i = armI × F_i, τ_j = armJ × F_j.
//
// Per contact: v_c = v_rel + ω_j × armJ − ω_i × armI (v_rel = centre velocity of the image
// of j minus that of i), v_n = v_c·n, v_t = v_c − v_n n;
//   F_n = k√R* δ^{3/2} − η_n v_n   (clamped at 0 in TensileMode::Clamp),
//   F_t from MindlinTangential with F_c = max(F_n, 0) in the Coulomb limit,
//   F_j = F_n n + F_t.
#include <cmath>

#include "dem/contact/ContactGeometry.hpp"
#include "dem/contact/HertzNormal.hpp"
#include "dem/contact/MaterialParams.hpp"
#include "dem/contact/MindlinTangential.hpp"
#include "dem/contact/NormalDamping.hpp"
#include "dem/Vec3.hpp"

namespace granlc::dem {

struct ContactForce {
  Vec3 forceJ;        // on j (on i: −forceJ)
  Vec3 torqueI, torqueJ;
  double normalForce; // F_n (signed: negative = attractive, only in TensileMode::Keep)
  double elasticForce; // Hertz part k√R* δ^{3/2} (elastic energy = (2/5) elasticForce δ)
  double tangentialStiffness;  // k_t (for the spring energy ½ k_t |ξ|²)
  bool sliding;
};

class HertzMindlinContact {
 public:
  struct Params {
    HertzNormal::Params normal;
    NormalDamping::Params damping;
    MindlinTangential::Params tangential;
    // From physical inputs: material (E, ν), restitution e ∈ (0, 1], friction μp ∈ [0, 100].
    static Params fromMaterial(const MaterialParams& m, double restitution, double friction,
                               TensileMode tensile = TensileMode::Keep, double tangentialDamping = 0.0);
  };

  explicit HertzMindlinContact(const Params& p);

  const HertzNormal& normal() const { return normal_; }
  const NormalDamping& damping() const { return damping_; }
  const MindlinTangential& tangential() const { return tangential_; }

  // The factors of a pair that do not change while it touches (R*, m* fixed): with them a
  // contact needs only δ^{1/2} and δ^{1/4} (one square root each):
  //   (4/3) E* √R* δ^{3/2} = kn δ √δ,   k_t = 8 G* √(R* δ) = kt √δ,
  //   η_n = C √(m* 2 E* √(R* δ)) = eta δ^{1/4}.
  // The force loop computes them once per neighbour-list build.
  struct PairConstants {
    double kn = 0.0;   // (4/3) E* √R*
    double kt = 0.0;   // 8 G* √R*
    double eta = 0.0;  // C √(2 E* m* √R*)
  };
  PairConstants pairConstants(double Rstar, double mStar) const {
    const double sqrtR = std::sqrt(Rstar);
    return {k43Estar_ * sqrtR, eightGstar_ * sqrtR, C_ * std::sqrt(twoEstar_ * mStar * sqrtR)};
  }

  // One contact, one step: spring is the contact's history (updated). mStar = m_i m_j/(m_i + m_j).
  ContactForce compute(const ContactGeometry& g, const Vec3& vRel, const Vec3& omegaI, const Vec3& omegaJ,
                       double mStar, Vec3& spring, double dt) const {
    return compute(g, pairConstants(g.effectiveRadius, mStar), vRel, omegaI, omegaJ, spring, dt);
  }
  // The same with the pair's constants given (g.effectiveRadius is then not used).
  ContactForce compute(const ContactGeometry& g, const PairConstants& pc, const Vec3& vRel, const Vec3& omegaI,
                       const Vec3& omegaJ, Vec3& spring, double dt) const {
    ContactLane c;
    c.nx = g.normal.x(), c.ny = g.normal.y(), c.nz = g.normal.z(), c.overlap = g.overlap;
    c.aIx = g.armI.x(), c.aIy = g.armI.y(), c.aIz = g.armI.z();
    c.aJx = g.armJ.x(), c.aJy = g.armJ.y(), c.aJz = g.armJ.z();
    c.vx = vRel.x(), c.vy = vRel.y(), c.vz = vRel.z();
    c.wIx = omegaI.x(), c.wIy = omegaI.y(), c.wIz = omegaI.z();
    c.wJx = omegaJ.x(), c.wJy = omegaJ.y(), c.wJz = omegaJ.z();
    c.kn = pc.kn, c.kt = pc.kt, c.eta = pc.eta;
    c.sx = spring.x(), c.sy = spring.y(), c.sz = spring.z();
    computeLane(laneParams(), c, dt);
    spring = Vec3(c.sx, c.sy, c.sz);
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

  // One contact in plain scalars: the whole law above, without data-dependent branches, so
  // that a loop over many contacts (ContactForceLoop) can inline it (forced: GCC would not,
  // and the call costs ~7 % of the DEM step).
  struct ContactLane {
    // in: geometry (ContactGeometry), centre relative velocity v_rel, ω_i, ω_j, pair constants
    double nx, ny, nz, overlap, aIx, aIy, aIz, aJx, aJy, aJz;
    double vx, vy, vz, wIx, wIy, wIz, wJx, wJy, wJz;
    double kn, kt, eta;
    // in/out: the spring ξ
    double sx, sy, sz;
    // out: force on j, torques, F_n, Hertz part, k_t, Coulomb limit active
    double fx, fy, fz, tIx, tIy, tIz, tJx, tJy, tJz, fn, fel, ktOut;
    double sliding;  // 1 at the Coulomb limit, else 0 (a double: SIMD-friendly)
  };
  // The law's constants as plain values (hoisted out of SIMD loops).
  struct LaneParams {
    double friction, dampingRatio, clamp;  // μp, η_t/η_n, 1 for TensileMode::Clamp else 0
  };
  LaneParams laneParams() const {
    return {tangential_.params().friction, tangential_.params().dampingRatio, clamp_ ? 1.0 : 0.0};
  }
  [[gnu::always_inline]] static inline void computeLane(const LaneParams lp, ContactLane& c, double dt) {
    // v_c = v_rel + ω_j × armJ − ω_i × armI
    const double vcx = c.vx + (c.wJy * c.aJz - c.wJz * c.aJy) - (c.wIy * c.aIz - c.wIz * c.aIy);
    const double vcy = c.vy + (c.wJz * c.aJx - c.wJx * c.aJz) - (c.wIz * c.aIx - c.wIx * c.aIz);
    const double vcz = c.vz + (c.wJx * c.aJy - c.wJy * c.aJx) - (c.wIx * c.aIy - c.wIy * c.aIx);
    const double vn = vcx * c.nx + vcy * c.ny + vcz * c.nz;
    const double vtx = vcx - vn * c.nx, vty = vcy - vn * c.ny, vtz = vcz - vn * c.nz;
    const double delta = c.overlap;
    const double sqrtD = std::sqrt(delta);
    c.fel = c.kn * delta * sqrtD;                  // (4/3) E* √R* δ^{3/2}
    const double etaN = c.eta * std::sqrt(sqrtD);  // C √(m* S_n), S_n = 2 E* √(R* δ)
    double fn = c.fel - etaN * vn;
    const double fcoul = fn > 0.0 ? fn : 0.0;
    fn = lp.clamp != 0.0 ? fcoul : fn;
    c.ktOut = c.kt * sqrtD;                        // 8 G* √(R* δ)
    double ftx, fty, ftz;
    const bool sliding = MindlinTangential::updateLane(lp.friction, lp.dampingRatio, c.sx, c.sy, c.sz, c.nx, c.ny, c.nz, vtx, vty, vtz, c.ktOut, etaN, fcoul, dt,
                                       ftx, fty, ftz);
    c.sliding = sliding ? 1.0 : 0.0;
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
  }

  // Elastic energies: Hertz (2/5)·(4/3)E*√R* δ^{5/2}; Mindlin spring ½ k_t |ξ|².
  double normalEnergy(double overlap, double Rstar) const { return normal_.energy(overlap, Rstar); }

 private:
  HertzNormal normal_;
  NormalDamping damping_;
  MindlinTangential tangential_;
  double k43Estar_, twoEstar_, eightGstar_, C_;
  bool clamp_;
};

}  // namespace granlc::dem
