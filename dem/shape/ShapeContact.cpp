#include "dem/shape/ShapeContact.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/LU>  // Matrix3d::inverse

#include "core/Error.hpp"
#include "dem/shape/ShapePrefilter.hpp"
#include "dem/shape/SpheroidCommonNormal.hpp"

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

using Outcome = NewtonOutcome;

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

// The common normal (docs/model.md §3, docs/shapes.md "Overlap"): in grain i's body frame,
// minimise over unit n the support-function gap
//     φ(n) = h_A(n) + h_B(−n) − n·d_J = n·G(n),   G(n) = p_A(n) − p_B(n),
// p_A the support point of A in direction n, p_B that of B in direction −n (absolute, in
// i's frame). ∇φ = G (envelope theorem); the Hessian on the sphere is W_A + W_B − φ 1 in
// the tangent plane (W the radius-of-curvature tensors, Superellipsoid::supportHessian).
// At the minimum G ∥ n: δ = φ is the penetration depth (the Minkowski distance, negative:
// the gap), the two support points lie on one line along n, and δ is a function of the
// poses whose gradient is exactly the force along n with arms at the support points.
struct CommonNormal {
  Vec3 n, pA, pB;
  double phi = 0.0;
  Vec3 gradT = Vec3::Zero();  // tangential part of G
};

void evaluateCommon(const PairFrame& P, CommonNormal& c) {
  c.pA = P.A.supportPoint(c.n);
  c.pB = P.dJ + P.R * P.B.supportPoint(P.R.transpose() * (-c.n));
  const Vec3 G = c.pA - c.pB;
  c.phi = c.n.dot(G);
  c.gradT = G - c.phi * c.n;
}

// evaluated: c already holds evaluateCommon of its unit normal (skips a repeat)
Outcome solveCommonNormal(const PairFrame& P, CommonNormal& c, int maxIt, double tolLength,
                          int& iterations, bool evaluated = false) {
  const auto evaluate = [&P](CommonNormal& p) { evaluateCommon(P, p); };
  // W_A + W_B in the tangent basis
  const auto tangentMatrix = [&P](const CommonNormal& p, const Vec3& e1, const Vec3& e2, double& m11, double& m22,
                                  double& m12) {
    const Mat3 W = P.A.supportHessian(p.n) +
                   P.R * P.B.supportHessian(P.R.transpose() * (-p.n)) * P.R.transpose();
    m11 = e1.dot(W * e1);
    m22 = e2.dot(W * e2);
    m12 = e1.dot(W * e2);
  };
  return solveTangentNewton(c, maxIt, tolLength, iterations, evaluated, evaluate, tangentMatrix);
}

double localRadius(const Superellipsoid& shape, const Vec3& Xbody, EffectiveRadiusModel model,
                   const RadiusCap& cap) {
  const double rmax = cap.grainLimit(shape);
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
      return K > 1.0 / (rmax * rmax) ? 1.0 / std::sqrt(K) : rmax;  // (rmax = ∞: K > 0 → 1/√K, K = 0 → ∞)
    }
  }
}

}  // namespace

namespace {

using Vec8 = Eigen::Matrix<double, 8, 1>;
using Mat8 = Eigen::Matrix<double, 8, 8>;

// The unknowns of solveCommonNormalPoints and F, ∇F, ∇²F of both shapes at them.
struct Pts {
  Vec3 XA, XB;
  double lam, s;
  double fA, fB;
  Vec3 gA, gB;
  Mat3 HA, HB;
};

// The Jacobian of solveCommonNormalPoints' scaled residual at q (L: the length scale).
Mat8 pointsJacobian(const Pts& q, double L) {
  Mat8 J = Mat8::Zero();
  J.block<1, 3>(0, 0) = q.gA.transpose();
  J.block<1, 3>(1, 3) = q.gB.transpose();
  J.block<3, 3>(2, 0) = L * q.HA;
  J.block<3, 3>(2, 3) = (L * q.lam) * q.HB;
  J.block<3, 1>(2, 6) = L * q.gB;
  J.block<3, 3>(5, 0) = (Mat3::Identity() - q.s * q.HA) / L;
  J.block<3, 3>(5, 3) = -Mat3::Identity() / L;
  J.block<3, 1>(5, 7) = -q.gA / L;
  return J;
}

}  // namespace

// The same common normal from the surface points, for shapes whose support function is
// not smooth enough for Newton in n (superellipsoids: h has |n_z|^{n1/(n1−1)} terms, so
// its Hessian is unbounded where a principal curvature vanishes — a rod's flank and flat
// end — and Newton in n oscillates there). Unknowns X_A, X_B (i's body frame), λ, s:
//     F_A(X_A) = 0,  F_B(X_B) = 0,  ∇F_A + λ∇F_B = 0,  X_A − X_B − s∇F_A = 0
// (opposite outward normals, the segment X_A − X_B along them), whose Jacobian involves
// only the bounded Hessians of F. Started from the support points of a normal (all but the
// last equation hold there); backtracking on the residual. δ = n·(X_A − X_B).
Outcome solveCommonNormalPoints(const PairFrame& P, CommonNormal& c, int maxIt, double tol,
                                double L, int& iterations) {
  auto eval = [&](Pts& q) {
    q.fA = P.A.valueGradientHessian(q.XA, q.gA, q.HA);
    q.fB = P.valueGradientHessianB(q.XB, q.gB, q.HB);
  };
  // scaled residual: F_A, F_B; L(∇F_A + λ∇F_B); (X_A − X_B − s∇F_A)/L
  auto residual = [&](const Pts& q) {
    Vec8 r;
    r[0] = q.fA;
    r[1] = q.fB;
    r.segment<3>(2) = L * (q.gA + q.lam * q.gB);
    r.segment<3>(5) = (q.XA - q.XB - q.s * q.gA) / L;
    return r;
  };
  Pts q;
  q.XA = c.pA;
  q.XB = c.pB;
  eval(q);
  q.lam = q.gA.norm() / std::max(q.gB.norm(), 1e-300);
  q.s = c.n.dot(q.XA - q.XB) / std::max(q.gA.norm(), 1e-300);
  Vec8 r = residual(q);
  double merit = r.squaredNorm();
  for (int it = 0;; ++it) {
    if (!std::isfinite(merit)) return Outcome::NonFinite;
    if (r.lpNorm<Eigen::Infinity>() <= tol) break;
    if (it == maxIt) return Outcome::NoConvergence;
    const Vec8 step = -pointsJacobian(q, L).partialPivLu().solve(r);
    ++iterations;
    if (!step.allFinite()) return Outcome::NonFinite;
    Pts trial = q;
    double t = 1.0;
    bool accepted = false;
    for (int ls = 0; ls < 30; ++ls) {
      trial.XA = q.XA + t * step.segment<3>(0);
      trial.XB = q.XB + t * step.segment<3>(3);
      trial.lam = q.lam + t * step[6];
      trial.s = q.s + t * step[7];
      eval(trial);
      const Vec8 rt = residual(trial);
      const double mt = rt.squaredNorm();
      if (std::isfinite(mt) && mt <= (1.0 - 1e-4 * t) * merit) {
        accepted = true;
        q = trial;
        r = rt;
        merit = mt;
        break;
      }
      t *= 0.5;
    }
    if (!accepted) {
      if (r.lpNorm<Eigen::Infinity>() <= 100.0 * tol) break;
      return Outcome::NoConvergence;
    }
  }
  if (!(q.lam > 0.0)) return Outcome::NoConvergence;  // same-side normals: not a contact
  c.n = q.gA.normalized();
  c.pA = q.XA;
  c.pB = q.XB;
  c.phi = c.n.dot(q.XA - q.XB);
  c.gradT = (q.XA - q.XB) - c.phi * c.n;
  return Outcome::Converged;
}

// Either solver, by shape. Two spheroids: Newton in n (smooth h, closed forms). Otherwise
// the surface-point Newton from the support points of the start normal (quadratic, from a
// warm start 2–3 steps); if it fails — its residual has local minima away from the root,
// seen for deep overlaps of rods — Newton in n (backtracking on φ or |G_t|, slow near flat
// faces) and the surface-point Newton again from there, accepted only if it does not raise φ.
Outcome solveCommon(const PairFrame& P, CommonNormal& c, int maxIt, double tol, double L,
                    int& iterations, bool evaluated = false) {
  if (P.A.isSpheroid() && P.B.isSpheroid())
    return solveCommonNormal(P, c, maxIt, tol * L, iterations, evaluated);
  if (!evaluated) {
    c.n.normalize();
    evaluateCommon(P, c);
  }
  const CommonNormal start = c;
  if (solveCommonNormalPoints(P, c, maxIt, tol, L, iterations) == Outcome::Converged)
    return Outcome::Converged;
  c = start;
  const Outcome descent = solveCommonNormal(P, c, 3 * maxIt, tol * L, iterations);
  if (descent != Outcome::NoConvergence) return descent;
  const CommonNormal before = c;
  const Outcome polish = solveCommonNormalPoints(P, c, maxIt, tol, L, iterations);
  if (polish != Outcome::Converged) return polish;
  return c.phi > before.phi + 1e-9 * L ? Outcome::NoConvergence : Outcome::Converged;
}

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
  const Mat3 RI = qI.toRotationMatrix();
  const Mat3 RJ = qJ.toRotationMatrix();
  if (opt_.usePrefilter &&
      ShapePrefilter::test(shapeI, RI.col(2), shapeJ, RJ.col(2), d) !=
          ShapePrefilter::Result::Candidate) {
    ShapeContactResult out;
    out.status = ShapeContactStatus::Prefiltered;
    return out;
  }
  return detectCandidate(shapeI, RI, shapeJ, RJ, d, warm);
}

namespace {

// The cold start of both paths: the midway point X of the pair from the sphere limit (the
// point dividing the centre line in the ratio of the radial extents along it), with the dual
// bisection if Newton stalls. e is the unit centre line in i's body frame.
Outcome coldMidway(PairFrame& P, const ShapeContactOptions& opt, double L, State& s, Vec3& e,
                   ShapeContactResult& out) {
  if (P.B.isSpheroid()) {  // the midway Newton's constant Hessian of B (warm starts skip it)
    Vec3 g0;
    Mat3 h0;
    P.B.valueGradientHessian(Vec3::Zero(), g0, h0);
    P.HBconst.noalias() = P.R * h0 * P.R.transpose();
  }
  const double dn = P.dJ.norm();
  e = dn > 0.0 ? Vec3(P.dJ / dn) : Vec3(Vec3::UnitX());
  const double rA = P.A.radialExtent(e);
  const double rB = P.B.radialExtent(P.R.transpose() * (-e));
  s.X = e * (dn * rA / (rA + rB));
  s.mu = 0.0;  // from the gradients
  Outcome midway = solveMidway(P, s, opt.maxIterations, opt.tolerance, L, out.iterations);
  if (midway != Outcome::Converged) {
    out.usedFallback = true;
    if (dualBracket(P, s, L, out.iterations))
      midway = solveMidway(P, s, opt.maxIterations, opt.tolerance, L, out.iterations);
  }
  return midway;
}

// X minimises max(F_I, F_J) and F > 0 there: the grains have no common point. Apart, proven
// without the common normal; the gap is the first-order estimate from F, the warm start the
// midway normal (i's body frame).
void separatedAtMidway(const State& s, ShapeContactResult& out) {
  out.status = ShapeContactStatus::Separated;
  out.separation = -s.fA / s.gA.norm();
  out.geometry.touching = false;
  out.warm.normalInBodyI = s.gA.normalized();
  out.warm.valid = true;
}

// The cold start of both paths after coldMidway: separated at X → true (out filled);
// otherwise the common normal by solveFrom(n) (n in i's body frame) from the midway normal,
// else from the centre line; `outcome` keeps the earlier failure when neither can start.
template <class SolveFrom>
bool coldStart(PairFrame& P, const ShapeContactOptions& opt, double L, ShapeContactResult& out, Outcome& outcome,
               SolveFrom solveFrom) {
  State s;
  Vec3 e;
  const Outcome midway = coldMidway(P, opt, L, s, e, out);
  if (midway == Outcome::Converged && s.fA > 0.0) {
    separatedAtMidway(s, out);
    return true;
  }
  if (midway == Outcome::Converged) outcome = solveFrom(s.gA);
  if (outcome != Outcome::Converged && midway != Outcome::NonFinite) outcome = solveFrom(e);
  return false;
}

// Apart along a warm normal (nBody, i's body frame): the separating-axis proof.
void separatedAlongAxis(double phi, const Vec3& nBody, ShapeContactResult& out) {
  out.status = ShapeContactStatus::Separated;
  out.separation = phi;
  out.geometry.touching = false;
  out.warm.normalInBodyI = nBody;
  out.warm.valid = true;
}

// The result of a converged common normal, all in the lab frame: normal n, support points
// pI, pJ relative to x_i; radii(R_I, R_J) sets the local radii (called when touching).
template <class Radii>
void fillConverged(const Vec3& n, const Vec3& nBodyI, const Vec3& pI, const Vec3& pJ, double phi,
                   const Vec3& d, Radii&& radii, const RadiusCap& cap, const Superellipsoid& shapeI,
                   const Superellipsoid& shapeJ, ShapeContactResult& out) {
  out.warm.normalInBodyI = nBodyI;
  out.warm.valid = true;
  out.separation = phi;
  out.surfacePointI = pI;
  out.surfacePointJ = pJ;
  ContactGeometry& g = out.geometry;
  g.normal = n;
  // contact point: the middle of the overlap segment between the two support points (on
  // the normal line through both, so the normal force has the same torque as at either)
  g.armI = 0.5 * (pI + pJ);
  g.armJ = g.armI - d;
  g.overlap = phi;
  if (phi > 0.0) {
    out.status = ShapeContactStatus::Touching;
    g.touching = true;
    radii(out.radiusI, out.radiusJ);
    g.effectiveRadius = cap.effective(out.radiusI, out.radiusJ, shapeI, shapeJ);
  } else {
    out.status = ShapeContactStatus::Separated;
    g.touching = false;
  }
}

void fillFailure(Outcome outcome, ShapeContactResult& out) {
  out.status = outcome == Outcome::NonFinite ? ShapeContactStatus::NonFinite
                                             : ShapeContactStatus::NoConvergence;
}

// A surface point of an axisymmetric shape (n2 = 2) in its body frame, from its lab offset p
// and axis u: (ρ, 0, z) with z = p·u, ρ = distance from the axis — the same curvatures as
// the true body-frame point, which differs only by a rotation about the axis.
Vec3 axisymmetricBodyPoint(const Vec3& p, const Vec3& u) {
  const double z = p.dot(u);
  return {std::sqrt(std::max(p.squaredNorm() - z * z, 0.0)), 0.0, z};
}

}  // namespace

ShapeContactResult ShapeContact::detectCandidate(const Superellipsoid& shapeI, const Mat3& RI,
                                                 const Superellipsoid& shapeJ, const Mat3& RJ, const Vec3& d,
                                                 const ContactWarmStart& warm) const {
  if (opt_.spheroidLabFrame && shapeI.isSpheroid() && shapeJ.isSpheroid())
    return detectSpheroids(shapeI, RI, shapeJ, RJ, d, warm);
  ShapeContactResult out;
  PairFrame P{shapeI, shapeJ, RI.transpose() * RJ, RI.transpose() * d};
  const double L = std::min(shapeI.a(), shapeJ.a());

  CommonNormal c;
  Outcome outcome = Outcome::NoConvergence;
  if (warm.valid) {  // the previous step's common normal
    c.n = warm.normalInBodyI.normalized();
    evaluateCommon(P, c);
    if (c.phi < 0.0) {
      // Separating axis: the projections of the two grains on the previous normal do not
      // overlap (φ(n) = h_I(n) + h_J(−n) − n·d < 0), a proof that they are apart; most
      // listed pairs that passed the prefilter stop here without a Newton step.
      separatedAlongAxis(c.phi, c.n, out);
      return out;
    }
    outcome = solveCommon(P, c, opt_.maxIterations, opt_.tolerance, L, out.iterations, true);
    if (outcome != Outcome::Converged) out.coldRestart = true;
  }
  if (outcome != Outcome::Converged &&
      coldStart(P, opt_, L, out, outcome, [&](const Vec3& nBody) {
        c.n = nBody;
        return solveCommon(P, c, opt_.maxIterations, opt_.tolerance, L, out.iterations);
      }))
    return out;
  if (outcome != Outcome::Converged) {
    fillFailure(outcome, out);
    return out;
  }
  fillConverged(RI * c.n, c.n, RI * c.pA, RI * c.pB, c.phi, d,
                [&](double& rI, double& rJ) {
                  rI = localRadius(shapeI, c.pA, opt_.radius, opt_.cap());
                  rJ = localRadius(shapeJ, P.R.transpose() * (c.pB - P.dJ), opt_.radius, opt_.cap());
                },
                opt_.cap(), shapeI, shapeJ, out);
  return out;
}

// Two spheroids: the common normal in the lab frame (SpheroidCommonNormal); the cold start
// as above, in i's body frame.
ShapeContactResult ShapeContact::detectSpheroids(const Superellipsoid& shapeI, const Mat3& RI,
                                                 const Superellipsoid& shapeJ, const Mat3& RJ,
                                                 const Vec3& d, const ContactWarmStart& warm) const {
  ShapeContactResult out;
  const SpheroidCommonNormal S(shapeI, RI.col(2), shapeJ, RJ.col(2), d);
  const double tolLength = opt_.tolerance * std::min(shapeI.a(), shapeJ.a());
  SpheroidCommonNormal::Point c;
  Outcome outcome = Outcome::NoConvergence;
  if (warm.valid) {
    const Vec3 nBody = warm.normalInBodyI.normalized();
    c.n = RI * nBody;
    S.evaluate(c);
    if (c.phi < 0.0) {  // separating axis (above)
      separatedAlongAxis(c.phi, nBody, out);
      return out;
    }
    outcome = S.solve(c, opt_.maxIterations, tolLength, out.iterations, true);
    if (outcome != Outcome::Converged) out.coldRestart = true;
  }
  if (outcome != Outcome::Converged) {
    PairFrame P{shapeI, shapeJ, RI.transpose() * RJ, RI.transpose() * d};
    if (coldStart(P, opt_, std::min(shapeI.a(), shapeJ.a()), out, outcome, [&](const Vec3& nBody) {
          c.n = RI * nBody;
          return S.solve(c, opt_.maxIterations, tolLength, out.iterations);
        }))
      return out;
  }
  if (outcome != Outcome::Converged) {
    fillFailure(outcome, out);
    return out;
  }
  fillConverged(c.n, RI.transpose() * c.n, c.pI, c.pJ, c.phi, d,
                [&](double& rI, double& rJ) {
                  if (opt_.radius == EffectiveRadiusModel::GaussianCurvature) {
                    // at the support point of direction s, K = h(s)⁴/(a⁴c²): R = a²c/h², capped
                    rI = std::min(shapeI.a() * shapeI.a() * shapeI.c() / (c.hI * c.hI),
                                  opt_.cap().grainLimit(shapeI));
                    rJ = std::min(shapeJ.a() * shapeJ.a() * shapeJ.c() / (c.hJ * c.hJ),
                                  opt_.cap().grainLimit(shapeJ));
                  } else {
                    rI = localRadius(shapeI, axisymmetricBodyPoint(c.pI, S.axisI()), opt_.radius,
                                     opt_.cap());
                    rJ = localRadius(shapeJ, axisymmetricBodyPoint(c.pJ - d, S.axisJ()), opt_.radius,
                                     opt_.cap());
                  }
                },
                opt_.cap(), shapeI, shapeJ, out);
  return out;
}

}  // namespace granlc::dem
