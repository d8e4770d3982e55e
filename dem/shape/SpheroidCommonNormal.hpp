#pragma once
// The common normal of two spheroids, solved in the lab frame with closed forms (the fast
// path of ShapeContact for spheroid pairs; docs/dem-shapes.md "Performance").
//
// The same minimisation as ShapeContact's (ShapeContact.hpp): over unit n,
//     φ(n) = h_I(n) + h_J(−n) − n·d,   d = x_j − x_i,
// by Newton on the sphere with the same trust region, Levenberg shift and backtracking.
// A spheroid with unit axis u (lab), semi-axes a (equatorial) and c (axial) has
// D = a² 1 + k u uᵀ with k = c² − a², and for a unit direction s
//     h(s) = √(sᵀDs) = √(a² + k (s·u)²),   p(s) = D s / h  (support point − centre),
// and the Hessian of h, W(s) = (D − p pᵀ)/h, restricted to the plane ⊥ s is
//     W_t = (a²/h) [1₂ + (k/h²) w wᵀ],   w = (e₁·u, e₂·u)
// (because e·p = k (s·u)(e·u)/h for e ⊥ s and h² − k (s·u)² = a²). Nothing is rotated into
// a body frame: per evaluation two dot products with the axes and two square roots.
#include <cmath>

#include "dem/shape/Superellipsoid.hpp"
#include "dem/shape/TangentNewton.hpp"
#include "dem/Vec3.hpp"

namespace granlc::dem {


class SpheroidCommonNormal {
 public:
  // One trial normal and what it gives.
  struct Point {
    Vec3 n = Vec3::UnitX();   // unit normal, from i to j
    Vec3 pI = Vec3::Zero();   // support point of i along n, relative to x_i
    Vec3 pJ = Vec3::Zero();   // support point of j along −n, relative to x_i (d included)
    double hI = 0.0, hJ = 0.0;  // h_I(n), h_J(−n)
    double nuI = 0.0, nuJ = 0.0;  // n·u_I, −n·u_J
    double phi = 0.0;         // φ(n): the overlap δ at the minimum (negative: a gap)
    Vec3 gradT = Vec3::Zero();  // tangential part of G = p_I − p_J (∇φ on the sphere)
  };

  // Both shapes must be spheroids (Superellipsoid::isSpheroid); uI, uJ their unit lab axes.
  SpheroidCommonNormal(const Superellipsoid& I, const Vec3& uI, const Superellipsoid& J,
                       const Vec3& uJ, const Vec3& d)
      : uI_(uI), uJ_(uJ), d_(d), aI2_(I.a() * I.a()), kI_(I.c() * I.c() - I.a() * I.a()),
        aJ2_(J.a() * J.a()), kJ_(J.c() * J.c() - J.a() * J.a()) {}

  // Fills everything of c from its unit normal c.n.
  void evaluate(Point& c) const {
    c.nuI = c.n.dot(uI_);
    c.hI = std::sqrt(aI2_ + kI_ * c.nuI * c.nuI);
    c.pI = (aI2_ * c.n + (kI_ * c.nuI) * uI_) / c.hI;
    c.nuJ = -c.n.dot(uJ_);
    c.hJ = std::sqrt(aJ2_ + kJ_ * c.nuJ * c.nuJ);
    c.pJ = d_ - (aJ2_ * c.n - (kJ_ * c.nuJ) * uJ_) / c.hJ;
    const Vec3 G = c.pI - c.pJ;
    c.phi = c.n.dot(G);
    c.gradT = G - c.phi * c.n;
  }

  // Newton from c.n to |G_t| ≤ tolLength (c already evaluated when `evaluated`). Adds the
  // Newton steps taken to `iterations`.
  NewtonOutcome solve(Point& c, int maxIterations, double tolLength, int& iterations,
                      bool evaluated = false) const;

  const Vec3& axisI() const { return uI_; }
  const Vec3& axisJ() const { return uJ_; }

 private:
  Vec3 uI_, uJ_, d_;
  double aI2_, kI_, aJ2_, kJ_;
};

}  // namespace granlc::dem
