#include "dem/LeesEdwardsBox.hpp"

#include <cmath>
#include <cstdint>

#include "core/Error.hpp"
#include "dem/Particles.hpp"

namespace granlc::dem {

LeesEdwardsBox::LeesEdwardsBox(const Vec3& lengths, double shearRate, double offset)
    : L_(lengths), shearRate_(shearRate), offset_(0.0), shift_(0.0) {
  if (!(L_.minCoeff() > 0.0) || !L_.allFinite()) throw InputError("box lengths must be finite and > 0");
  if (!std::isfinite(shearRate)) throw InputError("shear rate must be finite");
  offset_ = std::fmod(offset, L_.x());
  if (offset_ < 0.0) offset_ += L_.x();
  shift_ = offset_;
}

void LeesEdwardsBox::advance(double dt) {
  shift_ += velocityJump() * dt;
  offset_ = std::fmod(offset_ + velocityJump() * dt, L_.x());
  if (offset_ < 0.0) offset_ += L_.x();
}

void LeesEdwardsBox::wrap(Vec3& x, Vec3& v) const {
  Lattice3 unused = Lattice3::Zero();
  wrap(x, v, unused);
}

void LeesEdwardsBox::wrap(Vec3& x, Vec3& v, Lattice3& image) const {
  // y first (it moves x), then x and z. A coordinate many box heights away (a blown-up
  // state) is brought back in one step, never by an endless loop; a non-finite one is left
  // for the engine's state check (dem/integrate/StateCheck.hpp) to report.
  // ny, kx, kz: the lattice crossed, x_old = x_new + (kx L_x + ny offset, ny L_y, kz L_z).
  if (!std::isfinite(x.y())) return;
  std::int64_t ny = 0;
  if (std::abs(x.y()) > 8.0 * L_.y()) {
    double r = std::fmod(x.y(), L_.y());  // exact, in (-L_y, L_y)
    if (r < 0.0) r += L_.y();
    if (!(r < L_.y())) r = 0.0;
    const double n = std::round((x.y() - r) / L_.y());  // box heights crossed (approximate for huge y)
    x.y() = r;
    x.x() -= n * offset_;
    v.x() -= n * velocityJump();
    ny += static_cast<std::int64_t>(n);
  }
  while (x.y() >= L_.y()) {
    x.y() -= L_.y();
    x.x() -= offset_;
    v.x() -= velocityJump();
    ++ny;
  }
  while (x.y() < 0.0) {
    x.y() += L_.y();
    x.x() += offset_;
    v.x() += velocityJump();
    --ny;
  }
  std::int64_t kx = 0, kz = 0;
  if (!(x.x() >= 0.0 && x.x() < L_.x() && x.z() >= 0.0 && x.z() < L_.z())) {
    const double fx = std::floor(x.x() / L_.x()), fz = std::floor(x.z() / L_.z());
    x.x() -= L_.x() * fx;
    x.z() -= L_.z() * fz;
    kx = static_cast<std::int64_t>(fx);
    kz = static_cast<std::int64_t>(fz);
    // floor can round a tiny negative value up to exactly L.
    if (x.x() >= L_.x()) x.x() -= L_.x(), ++kx;
    if (x.z() >= L_.z()) x.z() -= L_.z(), ++kz;
  }
  if (ny == 0 && kx == 0 && kz == 0) return;
  // In the frame of the shift (offset = shift − turns L_x): x_old = x_new + Λ_S(kx − ny turns, ny, kz).
  image += Lattice3(kx - ny * offsetTurns(), ny, kz);
}

void LeesEdwardsBox::wrapAll(Particles& p) const {
  if (p.image.size() != p.size()) p.image.resize(p.size(), Lattice3::Zero());
  for (std::size_t i = 0; i < p.size(); ++i) wrap(p.x[i], p.v[i], p.image[i]);
}

void LeesEdwardsBox::remapHeight(double newLy, Particles& p) {
  remapLengths(Vec3(L_.x(), newLy, L_.z()), p);
}

void LeesEdwardsBox::setHeight(double newLy) {
  if (!(newLy > 0.0) || !std::isfinite(newLy)) throw InputError("box lengths must be finite and > 0");
  L_.y() = newLy;
}

void LeesEdwardsBox::remapLengths(const Vec3& newL, Particles& p) {
  if (!(newL.minCoeff() > 0.0) || !newL.allFinite()) throw InputError("box lengths must be finite and > 0");
  const Vec3 s = newL.cwiseQuotient(L_);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double oldStream = streamingVelocity(p.x[i].y());
    p.x[i] = p.x[i].cwiseProduct(s);
    p.v[i].x() += shearRate_ * (p.x[i].y() - 0.5 * newL.y()) - oldStream;
  }
  offset_ *= s.x();
  shift_ *= s.x();
  L_ = newL;
}

}  // namespace granlc::dem
