#pragma once
// Hertz elastic normal force between two grains (docs/model.md §3):
//   F_n = k √R* δ^{3/2},  k = (4/3) E*,
// with δ the overlap and R* the effective radius from ContactGeometry. The force is
// repulsive (on j along +normal, docs/dem.md). Also the normal stiffness
// S_n = dF_n/dδ = 2 E* √(R* δ) (used by NormalDamping) and the elastic energy
// U = (2/5) F_n δ = (8/15) E* √R* δ^{5/2}.
#include <cmath>

#include "dem/contact/MaterialParams.hpp"

namespace granlc::dem {

class HertzNormal {
 public:
  struct Params {
    double effectiveYoungs = 0.0;  // E*
    static Params fromMaterial(const MaterialParams& m) { return {m.effectiveYoungs()}; }
  };

  explicit HertzNormal(const Params& p) : Estar_(p.effectiveYoungs) {}

  double effectiveYoungs() const { return Estar_; }
  // k √R* of the pair: F_n = stiffnessPrefactor(R*) δ^{3/2}.
  double stiffnessPrefactor(double Rstar) const { return (4.0 / 3.0) * Estar_ * std::sqrt(Rstar); }
  double force(double overlap, double Rstar) const { return stiffnessPrefactor(Rstar) * overlap * std::sqrt(overlap); }
  double stiffness(double overlap, double Rstar) const { return 2.0 * Estar_ * std::sqrt(Rstar * overlap); }
  double energy(double overlap, double Rstar) const { return 0.4 * force(overlap, Rstar) * overlap; }

 private:
  double Estar_;
};

}  // namespace granlc::dem
