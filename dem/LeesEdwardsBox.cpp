#include "dem/LeesEdwardsBox.hpp"

#include <cmath>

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
  // y first (it moves x), then x and z. A coordinate many box heights away (a blown-up
  // state) is brought back in one step, never by an endless loop; a non-finite one is left
  // for the engine's state check (dem/integrate/StateCheck.hpp) to report.
  if (!std::isfinite(x.y())) return;
  if (std::abs(x.y()) > 8.0 * L_.y()) {
    double r = std::fmod(x.y(), L_.y());  // exact, in (-L_y, L_y)
    if (r < 0.0) r += L_.y();
    if (!(r < L_.y())) r = 0.0;
    const double n = std::round((x.y() - r) / L_.y());  // box heights crossed (approximate for huge y)
    x.y() = r;
    x.x() -= n * offset_;
    v.x() -= n * velocityJump();
  }
  while (x.y() >= L_.y()) {
    x.y() -= L_.y();
    x.x() -= offset_;
    v.x() -= velocityJump();
  }
  while (x.y() < 0.0) {
    x.y() += L_.y();
    x.x() += offset_;
    v.x() += velocityJump();
  }
  if (x.x() >= 0.0 && x.x() < L_.x() && x.z() >= 0.0 && x.z() < L_.z()) return;  // the common case
  x.x() -= L_.x() * std::floor(x.x() / L_.x());
  x.z() -= L_.z() * std::floor(x.z() / L_.z());
  // floor can round a tiny negative value up to exactly L.
  if (x.x() >= L_.x()) x.x() -= L_.x();
  if (x.z() >= L_.z()) x.z() -= L_.z();
}

void LeesEdwardsBox::wrapAll(Particles& p) const {
  for (std::size_t i = 0; i < p.size(); ++i) wrap(p.x[i], p.v[i]);
}

void LeesEdwardsBox::remapHeight(double newLy, Particles& p) {
  remapLengths(Vec3(L_.x(), newLy, L_.z()), p);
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
