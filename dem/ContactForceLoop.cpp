#include "dem/ContactForceLoop.hpp"

#include <algorithm>

#include <cmath>

#include <fmt/format.h>
#include <omp.h>

#include "core/Error.hpp"
#include "dem/LeesEdwardsBox.hpp"
#include "dem/NeighborList.hpp"
#include "dem/Particles.hpp"
#include "dem/SphereContact.hpp"

namespace granlc::dem {

ContactForceLoop::ContactForceLoop(const HertzMindlinContact::Params& params) : law_(params) {}

void ContactForceLoop::compute(Particles& p, const LeesEdwardsBox& box, const NeighborList& list, double dt) {
  compute(p, box, PairListView::of(list), dt);
}

void ContactForceLoop::refreshPairData(const Particles& p, const PairListView& list) {
  if (pairsValid_ && list.version == pairsVersion_ && list.rows == pairsRows_ && list.pairs == pairsCount_ &&
      p.size() == pairsGrains_)
    return;
  pairs_.resize(list.pairs);
  maxRow_ = 0;
  for (std::size_t i = 0; i < list.rows; ++i) {
    maxRow_ = std::max<std::size_t>(maxRow_, list.offsets[i + 1] - list.offsets[i]);
    for (std::uint32_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k) {
      const std::size_t j = list.neighbors[k];
      PairData& d = pairs_[k];
      d.radiusSum = p.radius[i] + p.radius[j];
      d.Rstar = p.radius[i] * p.radius[j] / d.radiusSum;
      d.c = law_.pairConstants(d.Rstar, p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]));
    }
  }
  pairsValid_ = true;
  pairsVersion_ = list.version;
  pairsRows_ = list.rows;
  pairsCount_ = list.pairs;
  pairsGrains_ = p.size();
}

void ContactForceLoop::compute(Particles& p, const LeesEdwardsBox& box, const PairListView& list, double dt) {
  const std::size_t n = p.size();
  if (list.rows > n) throw InputError("force loop: neighbour list has more rows than grains");
  if (!(std::isfinite(dt) && dt > 0.0)) throw ParameterError("dt", "finite and > 0", fmt::format("{}", dt));
  if (p.force.size() != n || p.torque.size() != n || p.radius.size() != n || p.mass.size() != n)
    throw InputError("force loop: Particles arrays of unequal length (use Particles::resize)");
  history_.bind(p, list);  // validates a new list
  refreshPairData(p, list);
  const int nThreads = std::max(1, omp_get_max_threads());
  if (buffers_.size() != static_cast<std::size_t>(nThreads)) buffers_.resize(static_cast<std::size_t>(nThreads));
  for (std::size_t t = 0; t < buffers_.size(); ++t) {
    ThreadBuffer& b = buffers_[t];
    if (t > 0) {
      b.force.resize(n);
      b.torque.resize(n);
    }
    if (b.hitSlot.size() < maxRow_) {
      b.hitSlot.resize(maxRow_);
      b.hitSeparation.resize(maxRow_);
      b.hitDistance2.resize(maxRow_);
      b.hitImages.resize(maxRow_);
    }
  }
  const std::uint32_t* offsets = list.offsets;
  const std::uint32_t* nbr = list.neighbors;
  const PairData* pd = pairs_.data();
  const long rows = static_cast<long>(list.rows);
  const HertzMindlinContact& law = law_;
  ContactHistory& hist = history_;

#pragma omp parallel num_threads(nThreads)
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    ThreadBuffer& buf = buffers_[t];
    Vec3* F = t == 0 ? p.force.data() : buf.force.data();
    Vec3* T = t == 0 ? p.torque.data() : buf.torque.data();
    std::fill(F, F + n, Vec3::Zero());
    std::fill(T, T + n, Vec3::Zero());
    ContactStatistics s;
    const Vec3* x = p.x.data();
    const Vec3* v = p.v.data();
    const Vec3* w = p.omega.data();
    const double* r = p.radius.data();
    const std::uint64_t* id = p.id.data();
    std::uint32_t* hitSlot = buf.hitSlot.data();
    Vec3* hitD = buf.hitSeparation.data();
    double* hitD2 = buf.hitDistance2.data();
    int* hitImg = buf.hitImages.data();
    const Vec3 L = box.lengths();
    ContactGeometry g;

#pragma omp for schedule(static)
    for (long ii = 0; ii < rows; ++ii) {
      const auto i = static_cast<std::size_t>(ii);
      const Vec3 xi = x[i];
      const double ri = r[i];
      // Pass 1: screen the row, pack the touching partners (no branch on "touching").
      std::size_t hits = 0;
      for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
        Vec3 d = x[nbr[k]] - xi;
        int images = 0;
        if (!SphereContact::inPrimaryImage(d, L)) images = box.minimumImage(d);
        const double d2 = d.squaredNorm();
        const double rs = pd[k].radiusSum;
        const bool touching = d2 < rs * rs;
        hitSlot[hits] = k;
        hitD[hits] = d;
        hitD2[hits] = d2;
        hitImg[hits] = images;
        hits += touching ? 1u : 0u;
        if (!touching & hist.active(k)) hist.erase(k);  // separated
      }
      // Pass 2: forces of the touching pairs.
      Vec3 fi = Vec3::Zero(), ti = Vec3::Zero();
      for (std::size_t h = 0; h < hits; ++h) {
        const std::uint32_t k = hitSlot[h];
        const std::size_t j = nbr[k];
        const Vec3& d = hitD[h];
        SphereContact::fromTouchingSeparation(d, hitD2[h], ri, r[j], pd[k].Rstar, g);
        if (!hist.active(k)) hist.touch(k, id[i], id[j]);
        Vec3 vRel = v[j] - v[i];
        if (hitImg[h] != 0) vRel.x() += box.velocityCorrection(hitImg[h]);
        Vec3& spring = hist.state(k).spring;
        const ContactForce c = law.compute(g, pd[k].c, vRel, w[i], w[j], spring, dt);
        F[j] += c.forceJ;
        T[j] += c.torqueJ;
        fi -= c.forceJ;
        ti += c.torqueI;
        // statistics
        s.virial.noalias() += d * c.forceJ.transpose();
        ++s.contacts;
        s.sliding += c.sliding ? 1u : 0u;
        s.maxOverlap = std::max(s.maxOverlap, g.overlap);
        s.normalEnergy += 0.4 * c.elasticForce * g.overlap;  // (2/5)·(4/3)E*√R* δ^{5/2}
        s.tangentialEnergy += 0.5 * c.tangentialStiffness * spring.squaredNorm();
      }
      F[i] += fi;
      T[i] += ti;
    }  // implicit barrier: every thread's buffer is complete
    buf.stats = s;
    if (nThreads > 1) {
#pragma omp for schedule(static)
      for (long ii = 0; ii < static_cast<long>(n); ++ii) {
        const auto i = static_cast<std::size_t>(ii);
        for (std::size_t u = 1; u < buffers_.size(); ++u) {
          p.force[i] += buffers_[u].force[i];
          p.torque[i] += buffers_[u].torque[i];
        }
      }
    }
  }

  stats_ = ContactStatistics{};
  for (const ThreadBuffer& b : buffers_) {
    stats_.virial += b.stats.virial;
    stats_.contacts += b.stats.contacts;
    stats_.sliding += b.stats.sliding;
    stats_.maxOverlap = std::max(stats_.maxOverlap, b.stats.maxOverlap);
    stats_.normalEnergy += b.stats.normalEnergy;
    stats_.tangentialEnergy += b.stats.tangentialEnergy;
  }
}

}  // namespace granlc::dem
