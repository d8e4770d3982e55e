#include "dem/forces/CapsulePairList.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/Error.hpp"
#include "dem/integrate/AffineMotion.hpp"
#include "dem/contact/ContactHistory.hpp"
#include "dem/LeesEdwardsBox.hpp"
#include "dem/Particles.hpp"
#include "dem/shape/ShapePrefilter.hpp"

namespace granlc::dem {

CapsulePairList::CapsulePairList(double margin) : margin_(margin) {
  if (!(margin > 0.0) || !std::isfinite(margin))
    throw ParameterError("capsule-list margin", "finite and > 0", fmt::format("{}", margin));
}

bool CapsulePairList::needsRebuild(const Particles& p, const Mat3* rotation, const LeesEdwardsBox& box,
                                   const PairListView& parent, bool keepAll) const {
  const std::size_t n = p.size();
  if (!built_ || keepAll != keepAll_ || parent.version != parentVersion_ || parent.rows != parentRows_ ||
      parent.pairs != parentPairs_ || xAtBuild_.size() != n)
    return true;
  if (keepAll) return false;  // every parent pair is listed: valid as long as the parent is
  const AffineMotion motion(lengthsAtBuild_, shiftAtBuild_, box);
  const double eps = motion.strain();
  if (!(eps < 0.5)) return true;
  const double budget = margin_ - eps * (2.0 * maxRadius_ + margin_) / (1.0 - eps);  // allowed 2 max δ
  if (budget <= 0.0) return true;
  const double limit = 0.5 * budget;
  const long nn = static_cast<long>(n);
  bool moved = false;
#pragma omp parallel for schedule(static) reduction(|| : moved) if (nn > 512)
  for (long ii = 0; ii < nn; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    const double h = p.shape[i].capsuleHalfLength();
    const double delta =
        motion.peculiar(p.x[i], xAtBuild_[i]).norm() + h * (rotation[i].col(2) - axisAtBuild_[i]).norm();
    moved = moved || !(delta < limit);
  }
  return moved;
}

bool CapsulePairList::update(const Particles& p, const Mat3* rotation, const LeesEdwardsBox& box,
                             const PairListView& parent, ContactHistory& hist, bool keepAll) {
  const std::size_t n = p.size();
  if (p.shape.size() != n || p.radius.size() != n || parent.rows > n)
    throw InputError("capsule pair list: particles without shapes or a neighbour list with more rows than grains");
  if (!needsRebuild(p, rotation, box, parent, keepAll)) return false;

  const std::uint32_t* po = parent.offsets;
  const std::uint32_t* nbr = parent.neighbors;
  const long rows = static_cast<long>(parent.rows);
  keep_.assign(parent.pairs, 1);
  if (!keepAll) {
    const double m = margin_;
#pragma omp parallel for schedule(static)
    for (long ii = 0; ii < rows; ++ii) {
      const auto i = static_cast<std::size_t>(ii);
      const Vec3 ui = rotation[i].col(2);
      for (std::uint32_t k = po[i]; k < po[i + 1]; ++k) {
        const std::size_t j = nbr[k];
        Vec3 d;
        parent.separation(box, p.x.data(), i, j, k, d);  // as the force loop
        keep_[k] = ShapePrefilter::test(p.shape[i], ui, p.shape[j], rotation[j].col(2), d, m) ==
                           ShapePrefilter::Result::Candidate
                       ? 1
                       : 0;
      }
    }
  }
  offsets_.assign(parent.rows + 1, 0);
  slots_.clear();
  for (std::size_t i = 0; i < parent.rows; ++i) {
    for (std::uint32_t k = po[i]; k < po[i + 1]; ++k) {
      if (keep_[k]) {
        slots_.push_back(k);
      } else {  // apart: what the per-step capsule test would have done
        hist.forget(k);
      }
    }
    offsets_[i + 1] = static_cast<std::uint32_t>(slots_.size());
  }

  xAtBuild_ = p.x;
  axisAtBuild_.resize(n);
  maxRadius_ = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    axisAtBuild_[i] = rotation[i].col(2);
    maxRadius_ = std::max(maxRadius_, p.radius[i]);
  }
  lengthsAtBuild_ = box.lengths();
  shiftAtBuild_ = box.shift();
  parentVersion_ = parent.version;
  parentRows_ = parent.rows;
  parentPairs_ = parent.pairs;
  keepAll_ = keepAll;
  built_ = true;
  ++builds_;
  return true;
}

}  // namespace granlc::dem
