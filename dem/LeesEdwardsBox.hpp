#pragma once
// The periodic simulation box with Lees–Edwards boundaries in y (docs/model.md §1, §3).
//
// One object owns the box lengths L = (Lx, Ly, Lz), the shear rate γ̇, the image offset
// and the velocity jump, and is used both to wrap grains into the primary box and to
// form minimum-image separations — so images and contacts can never disagree.
//
// Convention: the image of the box above (y + Ly) is displaced by +offset in x and moves
// with +γ̇ Ly in x (v = γ̇ y x̂). offset = ∫ γ̇ Ly dt, kept in [0, Lx). Periodic in x and z.
// Velocities are total (lab) velocities, so the jump is applied to them on crossing.
#include <cmath>

#include "dem/Vec3.hpp"

namespace granlc::dem {

struct Particles;

class LeesEdwardsBox {
 public:
  // lengths > 0; shearRate may be 0 (plain periodic box). Throws InputError otherwise.
  LeesEdwardsBox(const Vec3& lengths, double shearRate, double offset = 0.0);

  const Vec3& lengths() const { return L_; }
  double volume() const { return L_.x() * L_.y() * L_.z(); }
  double shearRate() const { return shearRate_; }
  double offset() const { return offset_; }
  // The unwrapped accumulated shift ∫ γ̇ Ly dt (offset = shift mod Lx); the neighbour list
  // uses its change since a build to predict the streaming displacement of the grains.
  double shift() const { return shift_; }
  void setShift(double shift) { shift_ = shift; }  // checkpoint restore
  // Velocity of the image above relative to the primary box: γ̇ Ly.
  double velocityJump() const { return shearRate_ * L_.y(); }
  // Streaming velocity at height y: γ̇ (y − Ly/2) x̂ (zero mean over the box).
  double streamingVelocity(double y) const { return shearRate_ * (y - 0.5 * L_.y()); }

  void setShearRate(double rate) { shearRate_ = rate; }
  // Advance the offset by γ̇ Ly dt (modulo Lx).
  void advance(double dt);

  // Minimum image of the separation d = x_j − x_i (in place); returns the number of
  // y images crossed, n (d was shifted by −n (offset, Ly, 0)); the relative velocity
  // v_j − v_i of the image pair is then (v_j − v_i) − n γ̇ Ly x̂ (see velocityCorrection).
  // (Inline: the force loop calls it for every pair.)
  int minimumImage(Vec3& d) const {
    int n = 0;
    if (d.y() > 0.5 * L_.y() || d.y() < -0.5 * L_.y()) {
      n = static_cast<int>(std::nearbyint(d.y() / L_.y()));
      d.x() -= n * offset_;
      d.y() -= n * L_.y();
    }
    if (d.x() > 0.5 * L_.x() || d.x() < -0.5 * L_.x()) d.x() -= L_.x() * std::nearbyint(d.x() / L_.x());
    if (d.z() > 0.5 * L_.z() || d.z() < -0.5 * L_.z()) d.z() -= L_.z() * std::nearbyint(d.z() / L_.z());
    return n;
  }
  double velocityCorrection(int n) const { return -n * velocityJump(); }

  // Wrap a grain into [0, L): crossing y applies the offset to x and the jump to v_x.
  // With `image`, its image flags (Particles::image) are counted so that the unwrapped
  // position x + (n_x L_x + n_y shift, n_y L_y, n_z L_z) does not change.
  void wrap(Vec3& x, Vec3& v) const;
  void wrap(Vec3& x, Vec3& v, Lattice3& image) const;
  void wrapAll(Particles& p) const;  // also sizes and counts p.image
  // The whole turns of the offset: shift = offset + turns·L_x (an integer, rounded).
  std::int64_t offsetTurns() const { return static_cast<std::int64_t>(std::llround((shift_ - offset_) / L_.x())); }

  // Change Ly to newLy by an affine remap y → y newLy/Ly of every grain, keeping each
  // grain's velocity relative to the local streaming flow (the barostat's move).
  void remapHeight(double newLy, Particles& p);
  // Change Ly alone, leaving the grains where they are (a moving boundary: grains beyond the
  // new height are wrapped at the next step).
  void setHeight(double newLy);
  // Change all lengths by an affine remap (compression stage); same velocity rule.
  void remapLengths(const Vec3& newL, Particles& p);

 private:
  Vec3 L_;
  double shearRate_;
  double offset_;
  double shift_;
};

}  // namespace granlc::dem
