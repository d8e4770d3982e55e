#pragma once
// Contact detection between two superellipsoid grains by the "midway point" method
// (DESIGN.md §4; docs/shapes.md gives the definitions, the failure handling and the
// measured accuracy and cost).
//
// With F_I, F_J the inside–outside functions of Superellipsoid (in the lab frame through
// the poses), the midway point X and the multiplier μ solve
//     ∇F_I(X) + μ² ∇F_J(X) = 0,   F_I(X) = F_J(X)
// (X is the minimiser of max(F_I, F_J), unique because both are convex). Newton on these
// four equations in grain i's body frame, with a backtracking line search on the residual,
// warm-started from the previous step's midway point (ContactWarmStart, stored in grain i's
// body frame relative to x_i, so it survives periodic wraps and Lees–Edwards shifts), or,
// for a new pair, from the sphere limit (the point dividing the centre line in the ratio of
// the two radial extents along it, exact for spheres).
//
// Geometry: normal n = ∇F_I(X)/|∇F_I(X)| (from i to j). The line X + s n leaves grain i at
// s_I (largest root of F_I) and grain j at s_J (smallest root of F_J); overlap
// δ = s_I − s_J (negative: the gap along that line). The contact point of
// ContactGeometry is the midway point X itself. R* from the Gaussian curvature at the two
// surface points (R = 1/√K, capped, see ShapeContactOptions), the mean curvature, or the
// volume-equivalent radii (constant per pair).
//
// If Newton from the warm start fails it restarts cold; if that fails too, a slower but
// globally convergent dual bisection (λ in λF_I + (1 − λ)F_J) brackets X and Newton polishes.
// Failures that remain (no convergence within maxIterations, non-finite numbers) are
// returned as a status; the caller counts them (the time series' newton_failures), never drops them.
// No allocation; safe to call concurrently.
#include "dem/ContactGeometry.hpp"
#include "dem/Superellipsoid.hpp"
#include "dem/Vec3.hpp"

namespace granlc::dem {

// What the contact history keeps per pair between steps. The pair order (i, j) must be
// the same at every call (docs/dem.md: id_i < id_j).
struct ContactWarmStart {
  Vec3 pointInBodyI = Vec3::Zero();  // midway point X − x_i in grain i's body frame
  double mu = 0.0;                   // the multiplier μ (> 0)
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
  // converged when every scaled residual, L·|∇F_I + μ²∇F_J| (L = min(a_i, a_j)) and
  // |F_I − F_J|, is ≤ tolerance (dimensionless; the normal's error is ≈ tolerance/2)
  double tolerance = 1e-11;
  bool usePrefilter = true;        // bounding spheres + capsules before Newton
  EffectiveRadiusModel radius = EffectiveRadiusModel::GaussianCurvature;
  // Cap of the local radius of each grain: R ≤ radiusCap × max(a, c) of that grain
  // (flat faces of rods have K → 0). Must be > 0.
  double radiusCap = 1.0;
};

struct ShapeContactResult {
  ShapeContactStatus status = ShapeContactStatus::Prefiltered;
  ContactGeometry geometry;     // touching, normal, overlap, arms, R* (when Touching)
  double separation = 0.0;      // δ when converged (negative when apart)
  Vec3 surfacePointI = Vec3::Zero();  // lab frame, relative to x_i (when converged)
  Vec3 surfacePointJ = Vec3::Zero();  // lab frame, relative to x_i (when converged)
  double radiusI = 0.0, radiusJ = 0.0;  // local radii (when Touching)
  int iterations = 0;           // Newton steps taken (all attempts)
  bool coldRestart = false;     // a warm start failed and the cold start was used
  bool usedFallback = false;    // the cold start failed too: dual bisection, then Newton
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

 private:
  ShapeContactOptions opt_;
};

}  // namespace granlc::dem
