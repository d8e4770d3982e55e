#pragma once
// Cheap rejection of non-touching pairs of superellipsoid grains before the contact-detection
// Newton of ShapeContact (docs/shapes.md): first the bounding spheres, then the bounding
// capsules (segment of half-length Superellipsoid::capsuleHalfLength() along the
// symmetry axis, radius maxRadialExtent()), which for α = 7 removes most of the pairs the
// bounding spheres let through (docs/model.md §3). Both tests are conservative: a pair they
// reject cannot touch. Pair separation d = x_j − x_i (minimum image), docs/dem.md.
#include <cmath>

#include "dem/shape/Superellipsoid.hpp"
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
  // Detection §5.1.9); degenerate (point) segments allowed. The squared form avoids the root.
  static double segmentDistance(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2) {
    return std::sqrt(segmentDistanceSquared(p1, q1, p2, q2));
  }
  static double segmentDistanceSquared(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2);
  // The capsule test alone (the bounding spheres already passed): true when the capsules
  // (widened by margin) are apart, so the grains cannot touch.
  static bool capsulesApart(const Superellipsoid& shapeI, const Vec3& uI, const Superellipsoid& shapeJ,
                            const Vec3& uJ, const Vec3& d, double margin = 0.0) {
    const double hI = shapeI.capsuleHalfLength(), hJ = shapeJ.capsuleHalfLength();
    if (hI == 0.0 && hJ == 0.0) return false;  // capsules are the spheres
    const double rc = shapeI.maxRadialExtent() + shapeJ.maxRadialExtent() + margin;
    // the axis lines first (no division; a segment is never nearer than its line): rejects
    // most side-by-side neighbours of a nematic before the exact segment distance
    const Vec3 cr = uI.cross(uJ);
    const double proj = d.dot(cr);
    if (proj * proj > rc * rc * cr.squaredNorm()) return true;
    return segmentDistanceSquared(-hI * uI, hI * uI, d - hJ * uJ, d + hJ * uJ) > rc * rc;
  }
};

}  // namespace granlc::dem
