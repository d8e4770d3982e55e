#pragma once
// The composed contact model (DESIGN.md §4): HertzNormal + NormalDamping (normal),
// MindlinTangential (tangential, Coulomb limit). It sees only a ContactGeometry, so it
// works for any shape. Signs (docs/dem.md): n points from i to j; the returned force is
// the force on j (i gets its opposite); torques τ_i = armI × F_i, τ_j = armJ × F_j.
//
// Per contact: v_c = v_rel + ω_j × armJ − ω_i × armI (v_rel = centre velocity of the image
// of j minus that of i), v_n = v_c·n, v_t = v_c − v_n n;
//   F_n = k√R* δ^{3/2} − η_n v_n   (clamped at 0 in TensileMode::Clamp),
//   F_t from MindlinTangential with F_c = max(F_n, 0) in the Coulomb limit,
//   F_j = F_n n + F_t.
#include "dem/ContactGeometry.hpp"
#include "dem/HertzNormal.hpp"
#include "dem/MaterialParams.hpp"
#include "dem/MindlinTangential.hpp"
#include "dem/NormalDamping.hpp"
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

  // One contact, one step: spring is the contact's history (updated). mStar = m_i m_j/(m_i + m_j).
  ContactForce compute(const ContactGeometry& g, const Vec3& vRel, const Vec3& omegaI, const Vec3& omegaJ,
                       double mStar, Vec3& spring, double dt) const {
    const Vec3& n = g.normal;
    const double delta = g.overlap;
    const Vec3 vc = vRel + omegaJ.cross(g.armJ) - omegaI.cross(g.armI);
    const double vn = vc.dot(n);
    const Vec3 vt = vc - vn * n;
    const double sqrtRd = std::sqrt(g.effectiveRadius * delta);
    const double fel = k43Estar_ * sqrtRd * delta;  // (4/3) E* √R* δ^{3/2}
    const double Sn = twoEstar_ * sqrtRd;
    const double etaN = C_ * std::sqrt(mStar * Sn);
    double fn = fel - etaN * vn;
    const double fc = fn > 0.0 ? fn : 0.0;
    if (clamp_) fn = fc;
    const double kt = eightGstar_ * sqrtRd;
    const MindlinTangential::Result t = tangential_.update(spring, n, vt, kt, etaN, fc, dt);
    ContactForce out;
    out.forceJ = fn * n + t.force;
    out.torqueJ = g.armJ.cross(out.forceJ);
    out.torqueI = -g.armI.cross(out.forceJ);
    out.normalForce = fn;
    out.elasticForce = fel;
    out.tangentialStiffness = kt;
    out.sliding = t.sliding;
    return out;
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
