#pragma once
// Sphere–sphere contact detection, the fast path of the "shape" side (docs/dem.md): it
// fills a ContactGeometry, which is all the contact law sees.
//
// Conventions (docs/dem.md): d = x_j − x_i is the LeesEdwardsBox minimum image, the normal
// n = d/|d| points from i to j, the overlap is δ = r_i + r_j − |d|, R* = r_i r_j/(r_i + r_j).
// The contact point is the middle of the overlap region on the line of centres, i.e. at
// distance r_i − δ/2 from x_i along n (equivalently r_j − δ/2 from x_j along −n), so
//   armI = (r_i − δ/2) n,  armJ = −(r_j − δ/2) n,  x_i + armI = x_j + armJ (image of j).
// The image pair's relative velocity is v_j − v_i + box.velocityCorrection(images) x̂.
// Coincident centres (|d| = 0, never physical) get n = x̂.
#include <algorithm>
#include <cmath>
#include <limits>

#include "dem/contact/ContactGeometry.hpp"
#include "dem/LeesEdwardsBox.hpp"
#include "dem/Vec3.hpp"

namespace granlc::dem {

class SphereContact {
 public:
  // Geometry from an already minimum-imaged separation d = x_j − x_i. Returns g.touching.
  static bool fromSeparation(const Vec3& d, double ri, double rj, ContactGeometry& g) {
    const double rs = ri + rj;
    const double d2 = d.squaredNorm();
    if (!(d2 < rs * rs)) {
      g.touching = false;
      return false;
    }
    const double dist = std::sqrt(d2);
    g.touching = true;
    // One division for both 1/|d| and R* = r_i r_j / (r_i + r_j).
    const double inv = 1.0 / (dist * rs);
    g.normal = dist > 0.0 ? Vec3(d * (inv * rs)) : Vec3(Vec3::UnitX());
    g.overlap = rs - dist;
    g.armI = (ri - 0.5 * g.overlap) * g.normal;
    g.armJ = -(rj - 0.5 * g.overlap) * g.normal;
    g.effectiveRadius = dist > 0.0 ? ri * rj * dist * inv : ri * rj / rs;
    return true;
  }

  // Geometry of a pair already known to touch: d the minimum-imaged separation, d2 = |d|²
  // < (r_i + r_j)², R* of the pair given (the force loop keeps it per listed pair). The
  // same geometry as fromSeparation (one division less).
  static void fromTouchingSeparation(const Vec3& d, double d2, double ri, double rj, double Rstar,
                                     ContactGeometry& g) {
    const double dist = std::sqrt(d2);
    g.touching = true;
    g.normal = dist > 0.0 ? Vec3(d * (1.0 / dist)) : Vec3(Vec3::UnitX());
    g.overlap = ri + rj - dist;
    g.armI = (ri - 0.5 * g.overlap) * g.normal;
    g.armJ = -(rj - 0.5 * g.overlap) * g.normal;
    g.effectiveRadius = Rstar;
  }

  // The same on plain scalars without branches (for SIMD loops): n, δ, armI, armJ.
  [[gnu::always_inline]] static inline void touchingLane(double dx, double dy, double dz, double d2, double ri, double rj, double& nx, double& ny,
                           double& nz, double& overlap, double& aIx, double& aIy, double& aIz, double& aJx,
                           double& aJy, double& aJz) {
    const double dist = std::sqrt(d2);
    const bool apart = dist > 0.0;
    const double inv = 1.0 / std::max(dist, std::numeric_limits<double>::min());
    const double ux = dx * inv, uy = dy * inv, uz = dz * inv;
    nx = apart ? ux : 1.0;  // coincident centres: n = x̂
    ny = apart ? uy : 0.0;
    nz = apart ? uz : 0.0;
    overlap = ri + rj - dist;
    const double a = ri - 0.5 * overlap, b = -(rj - 0.5 * overlap);
    aIx = a * nx, aIy = a * ny, aIz = a * nz;
    aJx = b * nx, aJy = b * ny, aJz = b * nz;
  }

  // True when the minimum image of d is d itself (|d_α| < L_α/2 for every α; one branch).
  static bool inPrimaryImage(const Vec3& d, const Vec3& L) {
    return (std::abs(d.x()) < 0.5 * L.x()) & (std::abs(d.y()) < 0.5 * L.y()) & (std::abs(d.z()) < 0.5 * L.z());
  }

  // Full detection: d = x_j − x_i is minimum-imaged through the box (returned in d, with
  // the number of y images crossed in images, see LeesEdwardsBox::minimumImage). Fast path:
  // when |d_α| < L_α/2 for every α, minimumImage would return n = 0 and leave d unchanged
  // (nearbyint(d_α/L_α) = 0), so it is skipped — the result is bitwise the same.
  static bool detect(const Vec3& xi, double ri, const Vec3& xj, double rj, const LeesEdwardsBox& box,
                     ContactGeometry& g, Vec3& d, int& images) {
    d = xj - xi;
    const Vec3& L = box.lengths();
    if (inPrimaryImage(d, L))
      images = 0;
    else
      images = box.minimumImage(d);
    return fromSeparation(d, ri, rj, g);
  }
};

}  // namespace granlc::dem
