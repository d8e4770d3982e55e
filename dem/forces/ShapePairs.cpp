#include "dem/forces/ShapePairs.hpp"

#include <algorithm>
#include <cmath>

#include <omp.h>

#include "core/Error.hpp"
#include "dem/LeesEdwardsBox.hpp"
#include "dem/Particles.hpp"
#include "dem/forces/ForceLoopImpl.hpp"
#include "dem/forces/NeighborList.hpp"
#include "dem/shape/ShapePrefilter.hpp"

namespace granlc::dem {

ShapePairs::ShapePairs(const HertzMindlinContact::Params& params, const ShapeContactOptions& options,
                       double candidateMargin)
    : ContactPairs(params), contact_(options), candidates_(candidateMargin) {
  history_.enableWarmStarts();
}

void ShapePairs::checkInputs(const Particles& p) {
  const std::size_t n = p.size();
  if (p.force.size() != n || p.torque.size() != n || p.radius.size() != n || p.mass.size() != n ||
      p.shape.size() != n)
    throw InputError("shape force loop: Particles arrays of unequal length or no shapes (Particles::setShapes)");
}

void ShapePairs::prepare(Particles& p, const LeesEdwardsBox& box, const PairListView& list, int threads) {
  history_.bind(p, list);
  const std::size_t n = p.size();
  // Body → lab rotations once per grain and step (each grain is in ≈ 30 prefilter tests per
  // step at α = 5; converting the quaternion per pair cost as much as the tests).
  rotation_.resize(n);
  const Quat* qq = p.q.data();
  Mat3* rot = rotation_.data();
#pragma omp parallel for schedule(static) num_threads(threads)
  for (long ii = 0; ii < static_cast<long>(n); ++ii) rot[ii] = qq[ii].toRotationMatrix();
  // the pairs whose widened capsules overlap (all listed pairs without the prefilter)
  candidates_.update(p, rotation_.data(), box, list, history_, !contact_.options().usePrefilter);
}

namespace {

// The statistics of one detection and the history it leaves: warm start, reset after a
// failure, erase on separation; true when the pair touches.
[[gnu::always_inline]] inline bool acceptDetection(const ShapeContactResult& res, ContactHistory& hist, std::uint32_t k,
                                                   ShapeLoopStatistics& ss) {
  if (res.status != ShapeContactStatus::Prefiltered) {
    ++ss.detections;
    ss.newtonIterations += static_cast<std::size_t>(res.iterations);
    ss.coldRestarts += res.coldRestart ? 1u : 0u;
    ss.fallbacks += res.usedFallback ? 1u : 0u;
  }
  if (isFailure(res.status)) {
    ++ss.newtonFailures;
    hist.forget(k);
    return false;
  }
  hist.setWarm(k, res.warm);
  if (res.status != ShapeContactStatus::Touching) {
    if (hist.active(k)) hist.erase(k);
    return false;
  }
  return true;
}

// The grains' arrays the pairs read.
struct GrainView {
  const Vec3 *x, *v, *w;
  const double *r, *m;
  const Superellipsoid* shape;
  const std::uint64_t* id;
};

// The law on one touching pair: force and torque on j into F, T, on i into fi, ti; statistics.
[[gnu::always_inline]] inline void addContact(const HertzMindlinContact& law, const LeesEdwardsBox& box,
                                              ContactHistory& hist, const GrainView& gr, std::size_t i,
                                              std::size_t j, std::uint32_t k, const Vec3& d, int images,
                                              const ShapeContactResult& res, double dt, Vec3* F, Vec3* T, Vec3& fi,
                                              Vec3& ti, ContactStatistics& s) {
  ContactGeometry g = res.geometry;
  g.armI = 0.5 * (res.surfacePointI + res.surfacePointJ);  // middle of the overlap region
  g.armJ = g.armI - d;
  if (!hist.active(k)) hist.touch(k, gr.id[i], gr.id[j]);
  Vec3 vRel = gr.v[j] - gr.v[i];
  if (images != 0) vRel.x() += box.velocityCorrection(images);
  const double mStar = gr.m[i] * gr.m[j] / (gr.m[i] + gr.m[j]);
  Vec3& spring = hist.state(k).spring;
  const ContactForce c = law.compute(g, vRel, gr.w[i], gr.w[j], mStar, spring, dt);
  F[j] += c.forceJ;
  T[j] += c.torqueJ;
  fi -= c.forceJ;
  ti += c.torqueI;
  s.virial.noalias() += d * c.forceJ.transpose();
  ++s.contacts;
  s.sliding += c.sliding ? 1u : 0u;
  s.maxOverlap = std::max(s.maxOverlap, g.overlap);
  s.normalEnergy += 0.4 * c.elasticForce * g.overlap;
  s.tangentialEnergy += 0.5 * c.tangentialStiffness * spring.squaredNorm();
}

}  // namespace

void ShapePairs::visitRows(std::size_t rowBegin, std::size_t rowEnd, const Particles& p, const LeesEdwardsBox& box,
                           const PairListView& list, double dt, Vec3* F, Vec3* T, ContactStatistics& s,
                           ShapeLoopStatistics& ss) {
  const std::uint32_t* nbr = list.neighbors;
  const Mat3* rot = rotation_.data();
  const bool prefilter = contact_.options().usePrefilter;
  const std::uint32_t* offsets = candidates_.offsets().data();
  const std::uint32_t* slot = candidates_.slots().data();
  ContactHistory& hist = history_;
  const GrainView gr{p.x.data(), p.v.data(), p.omega.data(), p.radius.data(), p.mass.data(), p.shape.data(),
                     p.id.data()};
  for (std::size_t i = rowBegin; i < rowEnd; ++i) {
    const double ri = gr.r[i];
    Vec3 fi = Vec3::Zero(), ti = Vec3::Zero();
    for (std::uint32_t e = offsets[i]; e < offsets[i + 1]; ++e) {
      const std::uint32_t k = slot[e];  // slot of the neighbour list (and the history)
      const std::size_t j = nbr[k];
      Vec3 d;
      const int images = list.separation(box, gr.x, i, j, k, d);
      // bounding spheres first, inline (most listed pairs stop here); then the exact capsule
      // test, except for pairs that touched at the previous step (they mostly still do, and
      // the detection decides exactly either way)
      const double rs = ri + gr.r[j];
      if (!(d.squaredNorm() < rs * rs) ||
          (prefilter && !hist.active(k) &&
           ShapePrefilter::capsulesApart(gr.shape[i], rot[i].col(2), gr.shape[j], rot[j].col(2), d))) {
        hist.forget(k);
        continue;
      }
      const ShapeContactResult res =
          contact_.detectCandidate(gr.shape[i], rot[i], gr.shape[j], rot[j], d, hist.warm(k));
      if (acceptDetection(res, hist, k, ss)) addContact(law_, box, hist, gr, i, j, k, d, images, res, dt, F, T, fi, ti, s);
    }
    F[i] += fi;
    T[i] += ti;
  }
}

void ShapePairs::finish(const ShapeLoopStatistics& total) {
  shapeStats_ = total;
  totalFailures_ += shapeStats_.newtonFailures;
}

template class ForceLoop<ShapePairs>;

}  // namespace granlc::dem
