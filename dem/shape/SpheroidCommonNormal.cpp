#include "dem/shape/SpheroidCommonNormal.hpp"

namespace granlc::dem {

NewtonOutcome SpheroidCommonNormal::solve(Point& c, int maxIterations, double tolLength,
                                          int& iterations, bool evaluated) const {
  if (!evaluated) {
    c.n.normalize();
    evaluate(c);
  }
  for (int it = 0;; ++it) {
    const double g = c.gradT.norm();
    if (!std::isfinite(g) || !std::isfinite(c.phi)) return NewtonOutcome::NonFinite;
    if (g <= tolLength) return NewtonOutcome::Converged;
    if (it == maxIterations) return NewtonOutcome::NoConvergence;
    // tangent basis and the 2×2 Newton system (W_I + W_J − φ) Δ = −G_t (header: W_t)
    const Vec3 e1 = c.gradT / g;
    const Vec3 e2 = c.n.cross(e1);
    const double w1I = e1.dot(uI_), w2I = e2.dot(uI_), w1J = e1.dot(uJ_), w2J = e2.dot(uJ_);
    const double sI = aI2_ / c.hI, tI = sI * kI_ / (c.hI * c.hI);
    const double sJ = aJ2_ / c.hJ, tJ = sJ * kJ_ / (c.hJ * c.hJ);
    double m11 = sI + tI * w1I * w1I + sJ + tJ * w1J * w1J - c.phi;
    double m22 = sI + tI * w2I * w2I + sJ + tJ * w2J * w2J - c.phi;
    const double m12 = tI * w1I * w2I + tJ * w1J * w2J;
    // positive definite as in ShapeContact's body-frame solver: a Levenberg shift to 5 % of
    // the scale where it is not (deep overlaps)
    const double scale = std::abs(m11) + std::abs(m22) + 1e-300;
    const double tr = 0.5 * (m11 + m22), det = m11 * m22 - m12 * m12;
    const double lmin = tr - std::sqrt(std::max(tr * tr - det, 0.0));
    if (lmin <= 1e-12 * scale) {
      m11 += 0.05 * scale - lmin;
      m22 += 0.05 * scale - lmin;
    }
    const double dd = m11 * m22 - m12 * m12;
    double s1 = -(m22 * g) / dd, s2 = (m12 * g) / dd;
    const double len2 = s1 * s1 + s2 * s2;  // trust region: at most 0.5 rad per step
    if (len2 > 0.25) {
      const double len = std::isfinite(len2) ? std::sqrt(len2) : std::hypot(s1, s2);
      s1 *= 0.5 / len, s2 *= 0.5 / len;
    }
    ++iterations;
    if (!std::isfinite(s1) || !std::isfinite(s2)) return NewtonOutcome::NonFinite;
    // backtracking: accept a decrease of φ or of the residual |G_t|
    Point trial = c;
    double t = 1.0;
    bool accepted = false;
    for (int ls = 0; ls < 40; ++ls) {
      trial.n = (c.n + t * (s1 * e1 + s2 * e2)).normalized();
      evaluate(trial);
      if (std::isfinite(trial.phi) &&
          (trial.phi < c.phi || trial.gradT.norm() < (1.0 - 1e-4 * t) * g)) {
        accepted = true;
        c = trial;
        break;
      }
      t *= 0.5;
    }
    if (!accepted)
      return g <= 100.0 * tolLength ? NewtonOutcome::Converged : NewtonOutcome::NoConvergence;
  }
}

}  // namespace granlc::dem
