#include "dem/ShapeContact.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/LU>  // Matrix3d::inverse

#include "core/Error.hpp"
#include "dem/ShapePrefilter.hpp"

namespace granlc::dem {

namespace {

using Vec4 = Eigen::Vector4d;

// Both grains seen from grain i's body frame: i at the origin, unrotated; j at dJ with
// the rotation R (j body → i body).
struct PairFrame {
  const Superellipsoid& A;
  const Superellipsoid& B;
  Mat3 R;
  Vec3 dJ;
  Mat3 HBconst = Mat3::Zero();  // R H_B Rᵀ, constant for a spheroid B

  double valueB(const Vec3& X) const { return B.value(R.transpose() * (X - dJ)); }
  double valueGradientB(const Vec3& X, Vec3& g) const {
    Vec3 gy;
    const double f = B.valueGradient(R.transpose() * (X - dJ), gy);
    g = R * gy;
    return f;
  }
  double valueGradientHessianB(const Vec3& X, Vec3& g, Mat3& H) const {
    Vec3 gy;
    if (B.isSpheroid()) {
      const double f = B.valueGradient(R.transpose() * (X - dJ), gy);
      g = R * gy;
      H = HBconst;
      return f;
    }
    Mat3 hy;
    const double f = B.valueGradientHessian(R.transpose() * (X - dJ), gy, hy);
    g = R * gy;
    H.noalias() = R * hy * R.transpose();
    return f;
  }
};

enum class Outcome { Converged, NoConvergence, NonFinite };

struct State {
  Vec3 X;
  double mu;
  double fA, fB;
  Vec3 gA, gB;
  Mat3 HA, HB;
};

void evaluate(const PairFrame& P, State& s) {
  s.fA = P.A.valueGradientHessian(s.X, s.gA, s.HA);
  s.fB = P.valueGradientHessianB(s.X, s.gB, s.HB);
}

// Scaled residual: rows 0–2 L(∇F_A + μ²∇F_B), row 3 F_A − F_B (all dimensionless).
Vec4 residual(const State& s, double L) {
  const Vec3 r = L * (s.gA + s.mu * s.mu * s.gB);
  return {r.x(), r.y(), r.z(), s.fA - s.fB};
}

// μ from the gradients (least squares of ∇F_A + μ²∇F_B = 0).
double muFromGradients(const Vec3& gA, const Vec3& gB) {
  const double nu = -gA.dot(gB) / std::max(gB.squaredNorm(), 1e-300);
  return std::sqrt(std::max(nu, 1e-6));
}

Outcome solveMidway(const PairFrame& P, State& s, int maxIt, double tolR, double L,
                    int& iterations) {
  evaluate(P, s);
  if (!(s.mu > 1e-8) || !std::isfinite(s.mu)) s.mu = muFromGradients(s.gA, s.gB);
  Vec4 r = residual(s, L);
  double merit = r.squaredNorm();
  for (int it = 0;; ++it) {
    if (!std::isfinite(merit)) return Outcome::NonFinite;
    if (r.lpNorm<Eigen::Infinity>() <= tolR) return Outcome::Converged;
    if (it == maxIt) return Outcome::NoConvergence;
    // Newton system [[M, b], [cᵀ, 0]] (ΔX, Δμ) = −r with M = L(H_A + μ²H_B),
    // b = 2Lμ∇F_B, c = ∇F_A − ∇F_B, solved by its Schur complement (M is symmetric and
    // positive semi-definite because both F are convex)
    Mat3 M = L * (s.HA + (s.mu * s.mu) * s.HB);
    // Levenberg-type regularisation: keeps M invertible where a Hessian is singular
    // (e.g. the flat flank of a rod, d²|z|^{n1}/dz² = 0 at z = 0); negligible otherwise
    M.diagonal().array() += 1e-12 * M.trace() + 1e-300;
    const Mat3 Minv = M.inverse();
    const Vec3 b = (2.0 * L * s.mu) * s.gB;
    const Vec3 c = s.gA - s.gB;
    const Vec3 Mr = Minv * r.head<3>();
    const Vec3 Mb = Minv * b;
    const double dmu = (r[3] - c.dot(Mr)) / c.dot(Mb);
    const Vec3 dX = -(Mr + dmu * Mb);
    Vec4 step;
    step << dX, dmu;
    ++iterations;
    if (!step.allFinite()) return Outcome::NonFinite;
    // backtracking line search on |r|²
    State trial = s;
    double t = 1.0;
    bool accepted = false;
    for (int ls = 0; ls < 30; ++ls) {
      trial.X = s.X + t * dX;
      trial.mu = std::abs(s.mu + t * dmu);
      if (!(trial.mu > 1e-8)) trial.mu = 1e-8;
      evaluate(P, trial);
      const Vec4 rt = residual(trial, L);
      const double mt = rt.squaredNorm();
      if (std::isfinite(mt) && mt <= (1.0 - 1e-4 * t) * merit) {
        accepted = true;
        s = trial;
        r = rt;
        merit = mt;
        break;
      }
      t *= 0.5;
    }
    if (!accepted) {
      // no decrease possible: round-off level is converged, anything else a failure
      return r.lpNorm<Eigen::Infinity>() <= 100.0 * tolR ? Outcome::Converged
                                                           : Outcome::NoConvergence;
    }
  }
}

// Fallback when Newton on the four equations stalls (its merit |r|² can have local minima
// away from the root, seen for far-apart elongated pairs): the dual of min_X max(F_A, F_B).
// For λ ∈ (0, 1), X(λ) = argmin λF_A + (1 − λ)F_B (convex: damped Newton, globally
// convergent), and h(λ) = F_A − F_B at X(λ) decreases with λ; bisection on h = 0 brackets
// the midway point, μ² = (1 − λ)/λ, and the caller polishes with solveMidway.
bool dualBracket(const PairFrame& P, State& s, double L, int& iterations) {
  double lo = 1e-12, hi = 1.0 - 1e-12;
  Vec3 X = s.X;
  for (int outer = 0; outer < 60 && hi - lo > 1e-11; ++outer) {
    const double lam = 0.5 * (lo + hi);
    State t;
    t.X = X;
    evaluate(P, t);
    double phi = lam * t.fA + (1.0 - lam) * t.fB;
    for (int inner = 0; inner < 50; ++inner) {
      const Vec3 g = lam * t.gA + (1.0 - lam) * t.gB;
      Mat3 H = lam * t.HA + (1.0 - lam) * t.HB;
      H.diagonal().array() += 1e-12 * H.trace() + 1e-300;
      const Vec3 dX = -H.ldlt().solve(g);
      ++iterations;
      if (!dX.allFinite()) return false;
      const double slope = g.dot(dX);
      if (dX.norm() <= 1e-13 * L || slope > -1e-300) break;
      double step = 1.0;
      State u = t;
      bool ok = false;
      for (int ls = 0; ls < 40; ++ls) {
        u.X = t.X + step * dX;
        evaluate(P, u);
        const double pu = lam * u.fA + (1.0 - lam) * u.fB;
        if (pu <= phi + 1e-4 * step * slope) {
          ok = true;
          phi = pu;
          break;
        }
        step *= 0.5;
      }
      if (!ok) break;
      t = u;
    }
    if (!std::isfinite(t.fA - t.fB)) return false;
    X = t.X;
    (t.fA - t.fB > 0.0 ? lo : hi) = lam;
    s.X = X;
    s.mu = std::sqrt((1.0 - lam) / lam);
  }
  return true;
}

// Largest root of F_A(X + s n) (grain i's exit), Newton from s = 0: monotone after the
// first step because F is convex along the line and dF/ds > 0 at s = 0.
template <class Eval>
bool lineRoot(Eval eval, const Vec3& X, const Vec3& n, double L, double& s) {
  s = 0.0;
  Vec3 g;
  double prev = 1e300;
  for (int it = 0; it < 60; ++it) {
    const double f = eval(X + s * n, g);
    const double fp = g.dot(n);
    if (!(std::abs(fp) > 0.0) || !std::isfinite(f)) return false;
    const double ds = f / fp;
    s -= ds;
    const double ads = std::abs(ds);
    if (ads <= 1e-14 * L) return true;
    if (ads >= prev && ads <= 1e-11 * L) return true;  // round-off floor reached
    prev = ads;
  }
  return false;
}

double localRadius(const Superellipsoid& shape, const Vec3& Xbody, EffectiveRadiusModel model,
                   double cap) {
  const double rmax = cap * std::max(shape.a(), shape.c());
  switch (model) {
    case EffectiveRadiusModel::VolumeEquivalent:
      return shape.volumeEquivalentRadius();
    case EffectiveRadiusModel::MeanCurvature: {
      const double H = shape.curvatures(Xbody).mean;
      return H > 1.0 / rmax ? 1.0 / H : rmax;
    }
    case EffectiveRadiusModel::GaussianCurvature:
    default: {
      double K;
      if (shape.isSpheroid()) {  // ellipsoid: K = 1/(a⁴c² (x²/a⁴ + y²/a⁴ + z²/c⁴)²)
        const double a2 = shape.a() * shape.a(), c2 = shape.c() * shape.c();
        const double s = (Xbody.x() * Xbody.x() + Xbody.y() * Xbody.y()) / (a2 * a2) +
                         Xbody.z() * Xbody.z() / (c2 * c2);
        K = 1.0 / (a2 * a2 * c2 * s * s);
      } else {
        K = shape.curvatures(Xbody).gaussian;
      }
      return K > 1.0 / (rmax * rmax) ? 1.0 / std::sqrt(K) : rmax;
    }
  }
}

}  // namespace

ShapeContact::ShapeContact(const ShapeContactOptions& options) : opt_(options) {
  if (opt_.maxIterations < 1 || opt_.maxIterations > 1000)
    throw ParameterError("shape-newton-max-iterations", "in [1, 1000]",
                         std::to_string(opt_.maxIterations));
  if (!(opt_.tolerance > 0.0 && opt_.tolerance < 1e-3))
    throw ParameterError("shape-newton-tolerance", "in (0, 1e-3)", std::to_string(opt_.tolerance));
  if (!(opt_.radiusCap > 0.0 && std::isfinite(opt_.radiusCap)))
    throw ParameterError("radius-cap", "> 0 and finite", std::to_string(opt_.radiusCap));
}

ShapeContactResult ShapeContact::detect(const Superellipsoid& shapeI, const Quat& qI,
                                        const Superellipsoid& shapeJ, const Quat& qJ,
                                        const Vec3& d, const ContactWarmStart& warm) const {
  ShapeContactResult out;
  const Mat3 RI = qI.toRotationMatrix();
  const Mat3 RJ = qJ.toRotationMatrix();
  if (opt_.usePrefilter &&
      ShapePrefilter::test(shapeI, RI.col(2), shapeJ, RJ.col(2), d) !=
          ShapePrefilter::Result::Candidate) {
    out.status = ShapeContactStatus::Prefiltered;
    return out;
  }
  PairFrame P{shapeI, shapeJ, RI.transpose() * RJ, RI.transpose() * d};
  if (shapeJ.isSpheroid()) {
    Vec3 g0;
    Mat3 h0;
    shapeJ.valueGradientHessian(Vec3::Zero(), g0, h0);
    P.HBconst.noalias() = P.R * h0 * P.R.transpose();
  }
  const double L = std::min(shapeI.a(), shapeJ.a());

  State s;
  Outcome outcome = Outcome::NoConvergence;
  if (warm.valid) {
    s.X = warm.pointInBodyI;
    s.mu = warm.mu;
    outcome = solveMidway(P, s, opt_.maxIterations, opt_.tolerance, L, out.iterations);
    if (outcome != Outcome::Converged) out.coldRestart = true;
  }
  if (outcome != Outcome::Converged) {
    // sphere limit: divide the centre line in the ratio of the radial extents along it
    const double dn = P.dJ.norm();
    const Vec3 e = dn > 0.0 ? Vec3(P.dJ / dn) : Vec3(Vec3::UnitX());
    const double rA = shapeI.radialExtent(e);
    const double rB = shapeJ.radialExtent(P.R.transpose() * (-e));
    s.X = e * (dn * rA / (rA + rB));
    s.mu = 0.0;  // from the gradients
    outcome = solveMidway(P, s, opt_.maxIterations, opt_.tolerance, L, out.iterations);
  }
  if (outcome != Outcome::Converged) {
    out.usedFallback = true;
    if (dualBracket(P, s, L, out.iterations)) {
      outcome = solveMidway(P, s, opt_.maxIterations, opt_.tolerance, L, out.iterations);
    }
  }
  if (outcome != Outcome::Converged) {
    out.status = outcome == Outcome::NonFinite ? ShapeContactStatus::NonFinite
                                               : ShapeContactStatus::NoConvergence;
    return out;
  }

  const Vec3 n = s.gA.normalized();
  out.warm.pointInBodyI = s.X;
  out.warm.mu = s.mu;
  out.warm.valid = true;
  // X minimises max(F_I, F_J): the grains overlap iff F(X) < 0 there
  const bool inside = s.fA < 0.0;
  double sA = 0.0, sB = 0.0;
  const bool okA = lineRoot(
      [&](const Vec3& Y, Vec3& g) { return shapeI.valueGradient(Y, g); }, s.X, n, L, sA);
  const bool okB = lineRoot([&](const Vec3& Y, Vec3& g) { return P.valueGradientB(Y, g); }, s.X,
                            n, L, sB);
  if (!okA || !okB || !std::isfinite(sA - sB)) {
    if (inside) {  // from inside both grains the line must cross both surfaces
      out.status = ShapeContactStatus::NonFinite;
      return out;
    }
    // apart, and the normal line misses a grain: first-order estimate of the gap
    sA = -s.fA / s.gA.norm();
    sB = s.fB / s.gB.norm();
  }
  const Vec3 PA = s.X + sA * n, PB = s.X + sB * n;
  out.separation = sA - sB;
  out.surfacePointI = RI * PA;
  out.surfacePointJ = RI * PB;

  ContactGeometry& g = out.geometry;
  g.normal = RI * n;
  g.armI = RI * s.X;
  g.armJ = g.armI - d;
  g.overlap = out.separation;
  if (inside && out.separation > 0.0) {
    out.status = ShapeContactStatus::Touching;
    g.touching = true;
    out.radiusI = localRadius(shapeI, PA, opt_.radius, opt_.radiusCap);
    out.radiusJ = localRadius(shapeJ, P.R.transpose() * (PB - P.dJ), opt_.radius, opt_.radiusCap);
    g.effectiveRadius = out.radiusI * out.radiusJ / (out.radiusI + out.radiusJ);
  } else {
    out.status = ShapeContactStatus::Separated;
    g.touching = false;
  }
  return out;
}

}  // namespace granlc::dem
