#pragma once
// Contact detection between two superellipsoid grains (docs/model.md §3; docs/shapes.md gives
// the definitions, the failure handling and the measured accuracy and cost).
//
// Overlap: the penetration depth along the common normal,
//     δ = min over unit n of  h_I(n) + h_J(−n) − n·d,
// h the support functions (Superellipsoid::supportPoint/supportValue), d = x_j − x_i. At the
// minimum the support points X_I (of i along n) and X_J (of j along −n) lie on one line
// along n, with outward surface normals n and −n: the line along the contact normal meets
// the two surfaces at X_I and X_J and δ = n·(X_I − X_J) (negative: the gap between
// separated grains, the same minimisation). δ is a function of the poses whose gradient is
// the normal n with lever arms at the support points (envelope theorem), so a Hertz force
// with a constant R* is exactly conservative (docs/dem-shapes.md "Energy conservation").
//
// Solver: Newton on the unit sphere (2×2 system with the two radius-of-curvature tensors,
// backtracking; for two spheroids in the lab frame with closed forms, SpheroidCommonNormal.hpp,
// for other shapes in grain i's body frame), warm-started from the previous step's normal (ContactWarmStart, stored in
// grain i's body frame, so it survives periodic wraps and Lees–Edwards shifts). A new pair
// starts from the "midway point" X and multiplier μ solving
//     ∇F_I(X) + μ²∇F_J(X) = 0,   F_I(X) = F_J(X)
// (X minimises max(F_I, F_J), unique because both are convex; Newton from the sphere limit,
// the point dividing the centre line in the ratio of the two radial extents along it; a
// globally convergent dual bisection if that stalls), whose normal ∇F_I(X)/|∇F_I(X)| is
// within O(δ/R) of the common normal. If Newton from the warm start fails the pair restarts
// cold. Failures that remain (no convergence within maxIterations, non-finite numbers) are
// returned as a status; the caller counts them (the time series' newton_failures), never
// drops them.
//
// Geometry: normal n (from i to j); contact point the middle of X_I and X_J; R* from the
// Gaussian curvature at X_I and X_J (R = 1/√K, capped, see ShapeContactOptions), the mean
// curvature, or the volume-equivalent radii (constant per pair).
// No allocation; safe to call concurrently.
#include "dem/contact/ContactGeometry.hpp"
#include "dem/shape/RadiusCap.hpp"
#include "dem/shape/Superellipsoid.hpp"
#include "dem/Vec3.hpp"

namespace granlc::dem {

// What the contact history keeps per pair between steps. The pair order (i, j) must be
// the same at every call (docs/dem.md: id_i < id_j).
struct ContactWarmStart {
  Vec3 normalInBodyI = Vec3::UnitX();  // the common normal n (from i to j) in i's body frame
  bool valid = false;
};

enum class ShapeContactStatus {
  Separated,      // converged, δ ≤ 0
  Touching,       // converged, δ > 0 (geometry filled)
  Prefiltered,    // rejected by ShapePrefilter (cannot touch); no Newton
  NoConvergence,  // Newton hit the iteration cap (a failure: count it)
  NonFinite       // NaN/Inf met (a failure: count it)
};

inline bool isFailure(ShapeContactStatus s) {
  return s == ShapeContactStatus::NoConvergence || s == ShapeContactStatus::NonFinite;
}

enum class EffectiveRadiusModel {
  GaussianCurvature,  // R = 1/√K at each surface point (default; the authors' choice)
  MeanCurvature,      // R = 1/H
  VolumeEquivalent    // R = volume-equivalent radius (constant per pair)
};

struct ShapeContactOptions {
  int maxIterations = 40;          // Newton steps before NoConvergence
  // converged when the lateral offset of the two support points, |G − (n·G) n|, is
  // ≤ tolerance × L (L = min(a_i, a_j); the normal's error is then ≲ tolerance, δ's error
  // second order); the midway-point start uses the same tolerance on its scaled residuals.
  // 1e-7: normal error ~1e-7 rad and δ error ~1e-14 L, far inside the accuracy asked of the
  // geometry (1e-3 rad, 1 % of δ at δ/d = 1e-3) — and a warm-started pair, whose normal
  // moves by ~1e-6 per step, then mostly needs no Newton step: 0.72 instead of 1.36 steps
  // per detection, −18 % instructions per step in the sheared α = 5 state, against a tolerance of 1e-11.
  double tolerance = 1e-7;
  bool usePrefilter = true;        // bounding spheres + capsules before Newton
  // Two spheroids: the common normal in the lab frame with closed forms
  // (SpheroidCommonNormal; −45 % instructions per detection). false: the general
  // body-frame solver that superellipsoids use, kept so that a test can hold the two equal.
  bool spheroidLabFrame = true;
  EffectiveRadiusModel radius = EffectiveRadiusModel::GaussianCurvature;
  // Cap of the curvature radius (flat faces of rods have K → 0), dem/shape/RadiusCap.hpp:
  // R ≤ radiusCap × max(a, c) of each grain, or R* ≤ radiusCap × the pair's
  // volume-equivalent R* (capBasis PairVolumeEquivalent, LIGGGHTS's rule). Must be > 0.
  double radiusCap = 1.0;
  RadiusCapBasis capBasis = RadiusCapBasis::LongSemiAxis;
  RadiusCap cap() const { return RadiusCap{capBasis, radiusCap}; }
};

struct ShapeContactResult {
  ShapeContactStatus status = ShapeContactStatus::Prefiltered;
  ContactGeometry geometry;     // touching, normal, overlap, arms, R* (when Touching)
  double separation = 0.0;      // δ when touching; negative when apart: −(a lower bound of
                                // the gap) — exact when the common normal was solved, the
                                // gap along the warm normal when that axis separates them
  Vec3 surfacePointI = Vec3::Zero();  // support point X_I, lab frame, relative to x_i
  Vec3 surfacePointJ = Vec3::Zero();  // support point X_J, lab frame, relative to x_i
  double radiusI = 0.0, radiusJ = 0.0;  // local radii (when Touching)
  int iterations = 0;           // Newton steps taken (all attempts, midway and common normal)
  bool coldRestart = false;     // a warm start failed and the cold start was used
  bool usedFallback = false;    // the midway start stalled: dual bisection, then Newton
  ContactWarmStart warm;        // to store for the next step (valid when converged)
};

class ShapeContact {
 public:
  explicit ShapeContact(const ShapeContactOptions& options = {});
  const ShapeContactOptions& options() const { return opt_; }

  // qI, qJ body → lab rotations; d = x_j − x_i (minimum image). `warm` may be invalid.
  ShapeContactResult detect(const Superellipsoid& shapeI, const Quat& qI,
                            const Superellipsoid& shapeJ, const Quat& qJ, const Vec3& d,
                            const ContactWarmStart& warm = {}) const;
  // The same for a pair that already passed ShapePrefilter (no prefilter here), with the
  // body → lab rotation matrices given (a force loop computes them once per grain and step).
  ShapeContactResult detectCandidate(const Superellipsoid& shapeI, const Mat3& RI, const Superellipsoid& shapeJ,
                                     const Mat3& RJ, const Vec3& d, const ContactWarmStart& warm = {}) const;

 private:
  ShapeContactResult detectSpheroids(const Superellipsoid& shapeI, const Mat3& RI, const Superellipsoid& shapeJ,
                                     const Mat3& RJ, const Vec3& d, const ContactWarmStart& warm) const;
  ShapeContactOptions opt_;
};

}  // namespace granlc::dem
