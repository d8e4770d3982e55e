#pragma once
// The cap of the curvature radius of a non-spherical contact (docs/dem-shapes.md "Radius
// cap"): where the local radius R = 1/√K (or 1/H) grows without bound — the flat flank of a
// rod, K → 0 — the Hertz force needs a finite R*. Two rules, the factor f = radius-cap:
//   LongSemiAxis          each grain's R ≤ f · max(a, c) of that grain (granlc's default);
//   PairVolumeEquivalent  the pair's R* ≤ f · R*_v, R*_v = r_i r_j/(r_i + r_j) of the grains'
//                         volume-equivalent radii, the local radii themselves uncapped
//                         (LIGGGHTS-PUBLIC's curvatureLimitFactor).
// On a prolate spheroid 1/√K lies in [a²/c, c] (tip, equator), so neither rule binds there
// at f ≥ 1 (a test holds the two equal for spheroids); for rods they differ.
#include <algorithm>
#include <limits>

#include "dem/shape/Superellipsoid.hpp"

namespace granlc::dem {

enum class RadiusCapBasis { LongSemiAxis, PairVolumeEquivalent };

struct RadiusCap {
  RadiusCapBasis basis = RadiusCapBasis::LongSemiAxis;
  double factor = 1.0;  // > 0

  // The largest local radius of one grain (infinite under the pair rule).
  double grainLimit(const Superellipsoid& s) const {
    return basis == RadiusCapBasis::LongSemiAxis ? factor * std::max(s.a(), s.c())
                                                 : std::numeric_limits<double>::infinity();
  }
  // R* of the pair from the local radii (either may be infinite under the pair rule).
  double effective(double rI, double rJ, const Superellipsoid& sI, const Superellipsoid& sJ) const {
    if (basis == RadiusCapBasis::LongSemiAxis) return rI * rJ / (rI + rJ);
    const double vI = sI.volumeEquivalentRadius(), vJ = sJ.volumeEquivalentRadius();
    return std::min(1.0 / (1.0 / rI + 1.0 / rJ), factor * vI * vJ / (vI + vJ));
  }
};

}  // namespace granlc::dem
