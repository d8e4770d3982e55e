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

void ContactForceLoop::compute(Particles& p, const LeesEdwardsBox& box, const PairListView& list, double dt) {
  const std::size_t n = p.size();
  if (list.rows > n) throw InputError("force loop: neighbour list has more rows than grains");
  if (!(std::isfinite(dt) && dt > 0.0)) throw ParameterError("dt", "finite and > 0", fmt::format("{}", dt));
  if (p.force.size() != n || p.torque.size() != n || p.radius.size() != n || p.mass.size() != n)
    throw InputError("force loop: Particles arrays of unequal length (use Particles::resize)");
  history_.bind(p, list);
  const int nThreads = std::max(1, omp_get_max_threads());
  if (buffers_.size() != static_cast<std::size_t>(nThreads)) buffers_.resize(static_cast<std::size_t>(nThreads));
  for (std::size_t t = 1; t < buffers_.size(); ++t) {
    buffers_[t].force.resize(n);
    buffers_[t].torque.resize(n);
  }
  const std::uint32_t* offsets = list.offsets;
  const std::uint32_t* nbr = list.neighbors;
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
    const double* m = p.mass.data();
    const std::uint64_t* id = p.id.data();
    ContactGeometry g;
    Vec3 d;
    int images = 0;

#pragma omp for schedule(static)
    for (long ii = 0; ii < rows; ++ii) {
      const auto i = static_cast<std::size_t>(ii);
      const Vec3 xi = x[i];
      const double ri = r[i];
      Vec3 fi = Vec3::Zero(), ti = Vec3::Zero();
      for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
        const std::size_t j = nbr[k];
        if (!SphereContact::detect(xi, ri, x[j], r[j], box, g, d, images)) {
          if (hist.active(k)) hist.erase(k);
          continue;
        }
        if (!hist.active(k)) hist.touch(k, id[i], id[j]);
        Vec3 vRel = v[j] - v[i];
        if (images != 0) vRel.x() += box.velocityCorrection(images);
        const double mStar = m[i] * m[j] / (m[i] + m[j]);
        Vec3& spring = hist.state(k).spring;
        const ContactForce c = law.compute(g, vRel, w[i], w[j], mStar, spring, dt);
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
