#pragma once
// Cheap rejection of non-touching pairs of superellipsoid grains before the contact-detection
// Newton of ShapeContact (docs/shapes.md): first the bounding spheres, then the bounding
// capsules (segment of half-length Superellipsoid::capsuleHalfLength() along the
// symmetry axis, radius maxRadialExtent()), which for α = 7 removes most of the pairs the
// bounding spheres let through (DESIGN.md §4). Both tests are conservative: a pair they
// reject cannot touch. Pair separation d = x_j − x_i (minimum image), docs/dem.md.
#include "dem/Superellipsoid.hpp"
#include "dem/Vec3.hpp"

namespace granlc::dem {

class ShapePrefilter {
 public:
  enum class Result { FarBoundingSpheres, FarCapsules, Candidate };

  // uI, uJ: lab-frame unit symmetry axes (q·ẑ). margin ≥ 0 widens both tests (a skin,
  // e.g. to build a neighbour list of possible contacts).
  static Result test(const Superellipsoid& shapeI, const Vec3& uI, const Superellipsoid& shapeJ,
                     const Vec3& uJ, const Vec3& d, double margin = 0.0);

  // Distance between the segments [p1, q1] and [p2, q2] (Ericson, Real-Time Collision
  // Detection §5.1.9); degenerate (point) segments allowed.
  static double segmentDistance(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2);
};

}  // namespace granlc::dem
