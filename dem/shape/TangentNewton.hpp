#pragma once
// Newton's method for the common normal of two convex shapes (docs/shapes.md, "Common
// normal"), shared by the general body-frame solver (ShapeContact) and the closed-form
// spheroid solver (SpheroidCommonNormal): the unknown is the unit normal n; at n the
// separation G of the two support points has a normal part φ = n·G and a tangential part
// G_t, which vanishes at the solution. One step:
//   1. tangent basis e1 = G_t/|G_t|, e2 = n × e1, and the 2×2 system (W − φ) Δ = −G_t with W
//      the sum of the two support Hessians in that basis (given by the caller);
//   2. kept positive definite (deep overlaps, where φ exceeds a radius of curvature): where
//      it is not, a Levenberg shift of both diagonal entries to 5 % of the scale;
//   3. a trust region of 0.5 rad per step;
//   4. backtracking: accept a decrease of φ or of |G_t|.
// A Point has members n, phi, gradT; evaluate(Point&) fills phi and gradT at a unit n;
// tangentMatrix(const Point&, e1, e2, m11, m22, m12) gives W's entries in the basis.
#include <algorithm>
#include <cmath>

#include "dem/Vec3.hpp"

namespace granlc::dem {

enum class NewtonOutcome { Converged, NoConvergence, NonFinite };

// Steps 2 and 3: the tangential step (s1, s2) in the basis (e1, e2) for the matrix of
// (W − φ) and the residual |G_t| = g.
[[gnu::always_inline]] inline void levenbergTangentStep(double m11, double m22, double m12, double g, double& s1, double& s2) {
  const double scale = std::abs(m11) + std::abs(m22) + 1e-300;
  const double tr = 0.5 * (m11 + m22), det = m11 * m22 - m12 * m12;
  const double lmin = tr - std::sqrt(std::max(tr * tr - det, 0.0));
  if (lmin <= 1e-12 * scale) {
    m11 += 0.05 * scale - lmin;
    m22 += 0.05 * scale - lmin;
  }
  const double dd = m11 * m22 - m12 * m12;
  s1 = -(m22 * g) / dd, s2 = (m12 * g) / dd;
  const double len2 = s1 * s1 + s2 * s2;  // trust region: at most 0.5 rad per step
  if (len2 > 0.25) {
    const double len = std::isfinite(len2) ? std::sqrt(len2) : std::hypot(s1, s2);  // hypot: no overflow
    s1 *= 0.5 / len, s2 *= 0.5 / len;
  }
}

// Newton from c.n to |G_t| ≤ tolLength (c already evaluated when `evaluated`); adds the
// steps taken to `iterations`.
// (Forced inline: the call would cost 3 % of the spheroid solver's instructions.)
template <class Point, class Evaluate, class TangentMatrix>
[[gnu::always_inline]] inline NewtonOutcome solveTangentNewton(Point& c, int maxIterations, double tolLength, int& iterations, bool evaluated,
                                 const Evaluate& evaluate, const TangentMatrix& tangentMatrix) {
  if (!evaluated) {
    c.n.normalize();
    evaluate(c);
  }
  for (int it = 0;; ++it) {
    const double g = c.gradT.norm();
    if (!std::isfinite(g) || !std::isfinite(c.phi)) return NewtonOutcome::NonFinite;
    if (g <= tolLength) return NewtonOutcome::Converged;
    if (it == maxIterations) return NewtonOutcome::NoConvergence;
    const Vec3 e1 = c.gradT / g;
    const Vec3 e2 = c.n.cross(e1);
    double m11, m22, m12;
    tangentMatrix(c, e1, e2, m11, m22, m12);
    m11 -= c.phi;
    m22 -= c.phi;
    double s1, s2;
    levenbergTangentStep(m11, m22, m12, g, s1, s2);
    ++iterations;
    if (!std::isfinite(s1) || !std::isfinite(s2)) return NewtonOutcome::NonFinite;
    Point trial = c;
    double t = 1.0;
    bool accepted = false;
    for (int ls = 0; ls < 40; ++ls) {
      trial.n = (c.n + t * (s1 * e1 + s2 * e2)).normalized();
      evaluate(trial);
      if (std::isfinite(trial.phi) && (trial.phi < c.phi || trial.gradT.norm() < (1.0 - 1e-4 * t) * g)) {
        accepted = true;
        c = trial;
        break;
      }
      t *= 0.5;
    }
    if (!accepted) return g <= 100.0 * tolLength ? NewtonOutcome::Converged : NewtonOutcome::NoConvergence;
  }
}

}  // namespace granlc::dem
