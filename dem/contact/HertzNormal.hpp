#pragma once
// Hertz elastic normal force between two grains (docs/model.md §3):
//   F_n = k √R* δ^{3/2},  k = (4/3) E*,
// with δ the overlap and R* the effective radius from ContactGeometry. The force is
// repulsive (on j along +normal, docs/dem.md). Also the normal stiffness
// S_n = dF_n/dδ = 2 E* √(R* δ) (used by NormalDamping) and the elastic energy
// U = (2/5) F_n δ = (8/15) E* √R* δ^{5/2}.
// The normal part of a composed contact law (dem/contact/ContactModel.hpp).
#include <cmath>

#include "dem/contact/ContactInputs.hpp"

namespace granlc::dem {

class HertzNormal {
 public:
  struct Params {
    double effectiveYoungs = 0.0;  // E*
    static Params fromMaterial(const MaterialParams& m) { return {m.effectiveYoungs()}; }
    static Params from(const ContactInputs& in) { return fromMaterial(in.material); }
  };

  // Throws ParameterError unless E* is finite and > 0.
  explicit HertzNormal(const Params& p);

  double effectiveYoungs() const { return Estar_; }

  // The pair constant kn = (4/3) E* √R* (given √R*), so that F_n = kn δ √δ needs one root.
  double pairConstant(double sqrtR) const { return k43Estar_ * sqrtR; }
  // S_n = stiffnessScale() √(R* δ): the prefactor the damping needs.
  double stiffnessScale() const { return twoEstar_; }
  [[gnu::always_inline]] static inline double elasticLane(double kn, double delta, double sqrtDelta) {
    return kn * delta * sqrtDelta;  // (4/3) E* √R* δ^{3/2}
  }

 private:
  double Estar_, k43Estar_, twoEstar_;
};



}  // namespace granlc::dem
