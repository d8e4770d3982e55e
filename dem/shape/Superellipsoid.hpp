#pragma once
// An axisymmetric superellipsoid grain shape (value type): prolate spheroids (n1 = n2 = 2),
// the paper's rods (n1 = 5, n2 = 2; paper SI "Validation of rod simulations") and spheres.
// docs/model.md §3 and docs/shapes.md.
//
// Body frame: the symmetry axis is body z (u = q·ẑ, dem/Particles.hpp); semi-axes
// a = b (x, y) and c (z). The inside–outside function is
//
//   F(X) = ((|X|^{n2} + |Y|^{n2}) / a^{n2})^{n1/n2} + |Z/c|^{n1} − 1,
//
// i.e. n2 shapes the cross-section (n2 = 2: circular) and n1 the profile along the axis
// (n1 = 5: a rounded cylinder). F < 0 inside, F = 0 on the surface, F > 0 outside;
// F + 1 is homogeneous of degree n1, so the ray from the centre in direction e meets the
// surface at distance (F(e) + 1)^{−1/n1}. Both exponents must be ≥ 2 (F is then C¹ with
// a bounded Hessian and convex). Lengths in units of d (docs/model.md §1), density ρ.
#include <cmath>

#include "dem/Vec3.hpp"

namespace granlc::dem {

class Superellipsoid {
 public:
  // Principal curvatures (κ1 ≥ κ2 ≥ 0 on a convex surface), their mean (κ1 + κ2)/2 and
  // product (Gaussian), all at a surface point, 1/length and 1/length².
  struct Curvatures {
    double k1 = 0.0, k2 = 0.0, mean = 0.0, gaussian = 0.0;
  };

  // Throws ParameterError for a, c ≤ 0 or not finite, n1 or n2 < 2 or > 100.
  Superellipsoid(double a, double c, double n1 = 2.0, double n2 = 2.0);

  static Superellipsoid sphere(double radius) { return {radius, radius, 2.0, 2.0}; }
  // Prolate spheroid with aspect ratio α = c/a.
  static Superellipsoid spheroid(double a, double alpha) { return {a, alpha * a, 2.0, 2.0}; }
  // The paper's rod: n1 = 5, n2 = 2, c = α a.
  static Superellipsoid rod(double a, double alpha, double n1 = 5.0) {
    return {a, alpha * a, n1, 2.0};
  }
  // The same shape scaled so that its volume-equivalent diameter is `diameter`.
  Superellipsoid withVolumeEquivalentDiameter(double diameter) const;

  double a() const { return a_; }
  double c() const { return c_; }
  double n1() const { return n1_; }
  double n2() const { return n2_; }
  double aspectRatio() const { return c_ / a_; }
  bool isSpheroid() const { return quadratic_; }  // n1 = n2 = 2 (includes spheres)
  bool isSphere() const { return quadratic_ && a_ == c_; }

  // --- the inside–outside function in the body frame -----------------------------------
  double value(const Vec3& X) const;
  double valueGradient(const Vec3& X, Vec3& grad) const;
  double valueGradientHessian(const Vec3& X, Vec3& grad, Mat3& hess) const;

  // Distance from the centre to the surface along the unit body-frame direction e.
  double radialExtent(const Vec3& e) const;
  // Largest s with F(origin + s·dir) = 0 for a unit direction (the exit point of the line
  // through the shape); false if the line misses the shape. Newton, monotone because F is
  // convex along any line.
  bool rayExit(const Vec3& origin, const Vec3& dir, double& s) const;
  // Surface point with outward normal n (unit, body frame): the support point, maximising
  // n·X over the shape (closed form for spheroids, Newton on the normal map otherwise).
  // (The spheroid forms are inline: the contact Newton calls them several times per step.)
  Vec3 supportPoint(const Vec3& n) const {
    if (quadratic_) {
      const Vec3 m(a_ * a_ * n.x(), a_ * a_ * n.y(), c_ * c_ * n.z());
      return m / std::sqrt(n.dot(m));
    }
    return supportPointGeneral(n);
  }
  // Support function h(n) = max n·X over the shape (= n·supportPoint(n)) for unit n.
  double supportValue(const Vec3& n) const { return n.dot(supportPoint(n)); }
  // Hessian of the support function at unit n: the tensor of principal radii of curvature
  // at supportPoint(n) (null vector n; d supportPoint = W dn). Closed form for n2 = 2; by
  // central differences of supportPoint otherwise. Where a principal curvature vanishes
  // (a rod's flank along its axis, its flat end) the radius is infinite; it is then
  // returned large but finite (the floor of docs/shapes.md).
  Mat3 supportHessian(const Vec3& n) const {
    if (quadratic_) {  // h = √(nᵀMn), M = diag(a², a², c²): ∇²h = (M − p pᵀ)/h
      const Vec3 m(a_ * a_ * n.x(), a_ * a_ * n.y(), c_ * c_ * n.z());
      const double h = std::sqrt(n.dot(m));
      Mat3 W = -(m * m.transpose()) / (h * h * h);
      W.diagonal() += Vec3(a_ * a_, a_ * a_, c_ * c_) / h;
      return W;
    }
    return supportHessianGeneral(n);
  }

  // Curvatures at a body-frame surface point (from ∇F and the Hessian, Goldman 2005).
  Curvatures curvatures(const Vec3& X) const;

  // --- integral properties (closed forms with Beta functions, docs/shapes.md) -----------
  double volume() const { return volume_; }
  double volumeEquivalentRadius() const { return rEq_; }
  // Principal moments (I_xx = I_yy, I_zz) in the body frame for density ρ.
  Vec3 principalMoments(double density = 1.0) const { return density * momentsPerDensity_; }
  double mass(double density = 1.0) const { return density * volume_; }

  // --- bounding volumes --------------------------------------------------------------------
  double boundingRadius() const { return rBound_; }    // max |X| on the surface
  double maxRadialExtent() const { return rAxial_; }   // max distance from the z axis
  // A capsule containing the shape: the segment [−h, h] on body z, radius maxRadialExtent.
  double capsuleHalfLength() const { return capsuleH_; }

 private:
  void computeProperties();
  Vec3 supportPointGeneral(const Vec3& n) const;   // n1, n2 not both 2
  Mat3 supportHessianGeneral(const Vec3& n) const;
  // the axial (x, y) part w = (|x|^{n2} + |y|^{n2})^{n1/n2} / a^{n1} and its derivatives
  double radialPart(double x, double y, double* gx, double* gy, double* hxx, double* hxy,
                    double* hyy) const;
  double axialPart(double z, double* gz, double* hzz) const;

  double a_, c_, n1_, n2_;
  bool quadratic_;           // n1 = n2 = 2
  bool n2Two_;               // n2 = 2 (circular cross-section)
  bool n1Integer_;           // n1 integer: |z/c|^{n1} by multiplication
  bool halfIntegerRatio_;    // n1/2 a half-integer multiple (for n2 = 2): sqrt-powers
  double invA2_, invC2_;
  double volume_ = 0.0, rEq_ = 0.0, rBound_ = 0.0, rAxial_ = 0.0, capsuleH_ = 0.0;
  Vec3 momentsPerDensity_ = Vec3::Zero();
};

}  // namespace granlc::dem
