#include "dem/integrate/MomentumControl.hpp"

#include "dem/LeesEdwardsBox.hpp"
#include "dem/Particles.hpp"

namespace granlc::dem {

Vec3 MomentumControl::removeDrift(Particles& p, const LeesEdwardsBox& box) {
  // Σ m v′ = Σ m v − γ̇ (Σ m y − M Ly/2) x̂ (streaming velocity γ̇ (y − Ly/2)).
  const std::size_t n = p.size();
  Vec3 momentum = Vec3::Zero();
  double mass = 0.0, my = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    momentum += p.mass[i] * p.v[i];
    mass += p.mass[i];
    my += p.mass[i] * p.x[i].y();
  }
  momentum.x() -= box.shearRate() * (my - 0.5 * mass * box.lengths().y());
  const Vec3 mean = momentum / mass;
  for (std::size_t i = 0; i < n; ++i) p.v[i] -= mean;
  return mean;
}

Mat3 MomentumControl::kineticTensor(const Particles& p, const LeesEdwardsBox& box) {
  Mat3 k = Mat3::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) {
    Vec3 vp = p.v[i];
    vp.x() -= box.streamingVelocity(p.x[i].y());
    k += p.mass[i] * vp * vp.transpose();
  }
  return k;
}

double MomentumControl::kineticYY(const Particles& p) {
  double s = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) s += p.mass[i] * p.v[i].y() * p.v[i].y();
  return s;
}

std::pair<double, double> MomentumControl::kineticEnergies(const Particles& p, const LeesEdwardsBox& box) {
  double t = 0.0, r = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    Vec3 vp = p.v[i];
    vp.x() -= box.streamingVelocity(p.x[i].y());
    t += 0.5 * p.mass[i] * vp.squaredNorm();
    // Body-frame principal moments: ω·Iω with I = R diag(inertia) Rᵀ.
    const Vec3 wb = p.q[i].conjugate() * p.omega[i];
    r += 0.5 * (p.inertia[i].array() * wb.array() * wb.array()).sum();
  }
  return {t, r};
}

}  // namespace granlc::dem
