#include "dem/shape/ShapePrefilter.hpp"

#include <algorithm>
#include <cmath>

namespace granlc::dem {

double ShapePrefilter::segmentDistanceSquared(const Vec3& p1, const Vec3& q1, const Vec3& p2,
                                              const Vec3& q2) {
  const Vec3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  const double eps = 1e-300;
  double s = 0.0, t = 0.0;
  if (a <= eps && e <= eps) return r.squaredNorm();
  if (a <= eps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= eps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 1e-14 * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p1 + s * d1) - (p2 + t * d2)).squaredNorm();
}

ShapePrefilter::Result ShapePrefilter::test(const Superellipsoid& shapeI, const Vec3& uI,
                                            const Superellipsoid& shapeJ, const Vec3& uJ,
                                            const Vec3& d, double margin) {
  const double rb = shapeI.boundingRadius() + shapeJ.boundingRadius() + margin;
  if (d.squaredNorm() > rb * rb) return Result::FarBoundingSpheres;
  return capsulesApart(shapeI, uI, shapeJ, uJ, d, margin) ? Result::FarCapsules : Result::Candidate;
}

}  // namespace granlc::dem
