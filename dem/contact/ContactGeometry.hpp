#pragma once
// The geometry of one contact between grains i and j, produced by a shape's contact
// detection (SphereContact; ShapeContact for spheroids and superellipsoids) and consumed
// by the contact law (dem/contact/ContactModel.hpp). Shape and law meet only through this struct.
#include "dem/Vec3.hpp"

namespace granlc::dem {

struct ContactGeometry {
  bool touching = false;
  Vec3 normal = Vec3::UnitX();  // unit, pointing from i to j
  double overlap = 0.0;         // δ > 0 when touching
  Vec3 armI = Vec3::Zero();     // contact point − x_i (minimum image), lab frame
  Vec3 armJ = Vec3::Zero();     // contact point − x_j (minimum image), lab frame
  double effectiveRadius = 0.0; // R* of the pair (Hertz)
};

}  // namespace granlc::dem
