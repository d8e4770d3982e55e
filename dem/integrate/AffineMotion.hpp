#pragma once
// The affine motion of a Lees–Edwards box since a reference time (a neighbour-list build),
// and each grain's peculiar displacement relative to it (box convention: docs/model.md §1,
// LeesEdwardsBox). Used by NeighborList and CapsulePairList for their rebuild criteria.
//
// Between the reference and now the box maps every coordinate by L/L_ref (the barostat's
// and the compression's affine remaps, LeesEdwardsBox::remapLengths) and streams x by
// (y_ref/Ly_ref − 1/2) ΔS, ΔS the change of the unwrapped shift (LeesEdwardsBox::shift,
// which scales with Lx under a remap). The peculiar displacement of a grain is its position
// minus that prediction, as a minimum image. strain() = |ΔS|/Ly_ref + max_α |L_α/L_α,ref − 1|
// bounds the affine strain: it changes any separation r by at most strain()·r.
#include <cmath>

#include "dem/LeesEdwardsBox.hpp"
#include "dem/Vec3.hpp"

namespace granlc::dem {

class AffineMotion {
 public:
  AffineMotion(const Vec3& lengthsRef, double shiftRef, const LeesEdwardsBox& box)
      : box_(box), scale_(box.lengths().cwiseQuotient(lengthsRef)), invLyRef_(1.0 / lengthsRef.y()) {
    dShift_ = box.shift() - shiftRef * scale_.x();
    strain_ = std::abs(dShift_) / lengthsRef.y() + (scale_.array() - 1.0).abs().maxCoeff();
  }

  double strain() const { return strain_; }

  // x − (affine image of xRef), minimum image.
  Vec3 peculiar(const Vec3& x, const Vec3& xRef) const {
    Vec3 d(x.x() - (xRef.x() * scale_.x() + (xRef.y() * invLyRef_ - 0.5) * dShift_), x.y() - xRef.y() * scale_.y(),
           x.z() - xRef.z() * scale_.z());
    const Vec3& L = box_.lengths();
    if (std::abs(d.y()) > 0.5 * L.y() || std::abs(d.x()) > 0.5 * L.x() || std::abs(d.z()) > 0.5 * L.z())
      box_.minimumImage(d);
    return d;
  }

 private:
  const LeesEdwardsBox& box_;
  Vec3 scale_;
  double invLyRef_;
  double dShift_ = 0.0, strain_ = 0.0;
};

}  // namespace granlc::dem
