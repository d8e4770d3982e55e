#include "dem/integrate/SphereRotation.hpp"

#include <cmath>

#include "dem/Particles.hpp"

namespace granlc::dem {

namespace {
// Element-wise loops run on the OpenMP threads above this size (the result does not
// depend on the thread count).
constexpr long kParallelMin = 512;
}  // namespace

void SphereRotation::halfKick(Particles& p, double dt) const {
  const std::size_t n = p.size();
  const double h = 0.5 * dt;
  const long nn = static_cast<long>(n);
#pragma omp parallel for schedule(static) if (nn > kParallelMin)
  for (long ii = 0; ii < nn; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    p.omega[i] += (h / p.inertia[i].x()) * p.torque[i];
  }
}

void SphereRotation::drift(Particles& p, double dt) const {
  const long nn = static_cast<long>(p.size());
#pragma omp parallel for schedule(static) if (nn > kParallelMin)
  for (long ii = 0; ii < nn; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    const Vec3& w = p.omega[i];
    const double rate2 = w.squaredNorm();
    if (rate2 == 0.0) continue;  // (inside an OpenMP loop body: continue is allowed)
    // Half angle h = |ω| dt / 2; the rotation quaternion is (cos h, sin h ω/|ω|).
    const double h2 = 0.25 * rate2 * dt * dt;
    double c, sOverRate;
    if (h2 < 1e-4) {
      // |h| < 0.01: Taylor series of cos h and sin(h)/h to h^10 (remainder < 1e-22, i.e.
      // exact in double precision) — avoids sin/cos in the common case.
      // (Multiplications by the reciprocal constants: no divisions in the hot loop.)
      constexpr double k2 = 1.0 / 2, k12 = 1.0 / 12, k30 = 1.0 / 30, k56 = 1.0 / 56, k90 = 1.0 / 90;
      constexpr double k6 = 1.0 / 6, k20 = 1.0 / 20, k42 = 1.0 / 42, k72 = 1.0 / 72, k110 = 1.0 / 110;
      c = 1.0 - h2 * k2 * (1.0 - h2 * k12 * (1.0 - h2 * k30 * (1.0 - h2 * k56 * (1.0 - h2 * k90))));
      const double sinc = 1.0 - h2 * k6 * (1.0 - h2 * k20 * (1.0 - h2 * k42 * (1.0 - h2 * k72 * (1.0 - h2 * k110))));
      sOverRate = 0.5 * dt * sinc;  // sin(h)/|ω| = (dt/2) sin(h)/h
    } else {
      const double rate = std::sqrt(rate2);
      const double half = 0.5 * rate * dt;
      c = std::cos(half);
      sOverRate = std::sin(half) / rate;
    }
    const Quat r(c, sOverRate * w.x(), sOverRate * w.y(), sOverRate * w.z());
    Quat q = r * p.q[i];
    // Renormalise with one Newton step for 1/|q| (|q| − 1 is round-off, so this is exact
    // to double precision and needs no square root).
    q.coeffs() *= 0.5 * (3.0 - q.squaredNorm());
    p.q[i] = q;
  }
}

}  // namespace granlc::dem
