#include "dem/forces/SpherePairs.hpp"

#include <algorithm>
#include <cmath>

#include "core/Error.hpp"
#include "dem/LeesEdwardsBox.hpp"
#include "dem/Particles.hpp"
#include "dem/contact/SphereContact.hpp"
#include "dem/forces/ForceLoopImpl.hpp"
#include "dem/forces/NeighborList.hpp"

namespace granlc::dem {

SpherePairs::SpherePairs(const HertzMindlinContact::Params& params) : ContactPairs(params) {}

void SpherePairs::checkInputs(const Particles& p) {
  const std::size_t n = p.size();
  if (p.force.size() != n || p.torque.size() != n || p.radius.size() != n || p.mass.size() != n)
    throw InputError("force loop: Particles arrays of unequal length (use Particles::resize)");
}

void SpherePairs::prepare(Particles& p, const LeesEdwardsBox&, const PairListView& list, int) {
  history_.bind(p, list);  // validates a new list
  refreshPairData(p, list);
}

void SpherePairs::refreshPairData(const Particles& p, const PairListView& list) {
  if (pairsValid_ && list.version == pairsVersion_ && list.rows == pairsRows_ && list.pairs == pairsCount_ &&
      p.size() == pairsGrains_)
    return;
  pairs_.resize(list.pairs);
  pairRow_.resize(list.pairs);
  pairRadiusSum2_.resize(list.pairs);
  for (std::size_t i = 0; i < list.rows; ++i) {
    for (std::uint32_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k) {
      const std::size_t j = list.neighbors[k];
      PairData& d = pairs_[k];
      d.radiusSum = p.radius[i] + p.radius[j];
      pairRow_[k] = static_cast<std::uint32_t>(i);
      pairRadiusSum2_[k] = d.radiusSum * d.radiusSum;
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

namespace {

// Touching contacts of a thread, packed for the SIMD kernel (structure of arrays).
struct Batch {
  static constexpr std::size_t kCapacity = 64;
  // gathered (fill): separation, radii, centre relative velocity, ω_i, ω_j, pair constants, spring
  alignas(64) double dx[kCapacity], dy[kCapacity], dz[kCapacity], d2[kCapacity];
  alignas(64) double ri[kCapacity], rj[kCapacity];
  alignas(64) double vx[kCapacity], vy[kCapacity], vz[kCapacity];
  alignas(64) double wIx[kCapacity], wIy[kCapacity], wIz[kCapacity], wJx[kCapacity], wJy[kCapacity], wJz[kCapacity];
  alignas(64) double kn[kCapacity], kt[kCapacity], eta[kCapacity];
  alignas(64) double sx[kCapacity], sy[kCapacity], sz[kCapacity];
  // results: force on j, torques
  alignas(64) double fx[kCapacity], fy[kCapacity], fz[kCapacity];
  alignas(64) double tIx[kCapacity], tIy[kCapacity], tIz[kCapacity], tJx[kCapacity], tJy[kCapacity], tJz[kCapacity];
  alignas(64) double overlap[kCapacity], sliding[kCapacity], normalEnergy[kCapacity], springEnergy[kCapacity];
  std::uint32_t i[kCapacity], j[kCapacity], slot[kCapacity];
  int images[kCapacity];
};

// SphereContact geometry + HertzMindlinContact law for every lane (per-lane results only,
// no reductions, so GCC vectorizes it). Cloned for AVX-512 and AVX2 next to baseline x86-64,
// chosen at load time for the CPU, so no -march flag is needed.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#endif
void contactKernel(Batch& b, std::size_t count, const HertzMindlinContact::LaneParams lp, double dt) {
  const int m = static_cast<int>(count);
#pragma GCC ivdep
  for (int l = 0; l < m; ++l) {
    ContactLane c;
    SphereContact::touchingLane(b.dx[l], b.dy[l], b.dz[l], b.d2[l], b.ri[l], b.rj[l], c.nx, c.ny, c.nz, c.overlap,
                                c.aIx, c.aIy, c.aIz, c.aJx, c.aJy, c.aJz);
    c.vx = b.vx[l], c.vy = b.vy[l], c.vz = b.vz[l];
    c.wIx = b.wIx[l], c.wIy = b.wIy[l], c.wIz = b.wIz[l];
    c.wJx = b.wJx[l], c.wJy = b.wJy[l], c.wJz = b.wJz[l];
    c.kn = b.kn[l], c.kt = b.kt[l], c.eta = b.eta[l];
    c.sx = b.sx[l], c.sy = b.sy[l], c.sz = b.sz[l];
    HertzMindlinContact::computeLane(lp, c, dt);
    b.sx[l] = c.sx, b.sy[l] = c.sy, b.sz[l] = c.sz;
    b.fx[l] = c.fx, b.fy[l] = c.fy, b.fz[l] = c.fz;
    b.tIx[l] = c.tIx, b.tIy[l] = c.tIy, b.tIz[l] = c.tIz;
    b.tJx[l] = c.tJx, b.tJy[l] = c.tJy, b.tJz[l] = c.tJz;
    b.overlap[l] = c.overlap;
    b.sliding[l] = c.sliding;
    b.normalEnergy[l] = 0.4 * c.fel * c.overlap;  // (2/5)·(4/3)E*√R* δ^{5/2}
    b.springEnergy[l] = 0.5 * c.ktOut * (c.sx * c.sx + c.sy * c.sy + c.sz * c.sz);  // ½ k_t |ξ|²
  }
}

// Separations of a run of listed pairs (the same minimum image as LeesEdwardsBox, applied
// unconditionally: for a pair inside the primary image nearbyint gives 0 and d is unchanged,
// bitwise) and whether they touch. Vectorised (gathers), cloned as contactKernel.
struct Screen {
  static constexpr std::size_t kLength = 64;
  alignas(64) double dx[kLength], dy[kLength], dz[kLength], d2[kLength], images[kLength], touching[kLength];
};
struct ScreenBox {
  double Lx, Ly, Lz, offset;
};
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#endif
void screenKernel(std::size_t k0, std::size_t count, const std::uint32_t* __restrict row,
                  const std::uint32_t* __restrict nbr, const double* __restrict rs2, const double* __restrict x,
                  const ScreenBox bx, Screen& out) {
  const int m = static_cast<int>(count);
#pragma GCC ivdep
  for (int l = 0; l < m; ++l) {
    const std::size_t k = k0 + static_cast<std::size_t>(l);
    const std::size_t i = 3 * static_cast<std::size_t>(row[k]), j = 3 * static_cast<std::size_t>(nbr[k]);
    double dx = x[j] - x[i], dy = x[j + 1] - x[i + 1], dz = x[j + 2] - x[i + 2];
    const double ny = std::nearbyint(dy / bx.Ly);
    dx -= ny * bx.offset;
    dy -= ny * bx.Ly;
    dx -= bx.Lx * std::nearbyint(dx / bx.Lx);
    dz -= bx.Lz * std::nearbyint(dz / bx.Lz);
    const double d2 = dx * dx + dy * dy + dz * dz;
    out.dx[l] = dx, out.dy[l] = dy, out.dz[l] = dz, out.d2[l] = d2;
    out.images[l] = ny;
    out.touching[l] = d2 < rs2[k] ? 1.0 : 0.0;
  }
}

// The same for a list with explicit images (PairListView): the slot's image instead of the
// minimum image; images[l] = n in LeesEdwardsBox::minimumImage's convention.
struct ImageBox {
  double Lx, Ly, Lz, offset;
  int offsetTurns;
};
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#endif
void screenImagesKernel(std::size_t k0, std::size_t count, const std::uint32_t* __restrict row,
                        const std::uint32_t* __restrict nbr, const double* __restrict rs2,
                        const std::uint32_t* __restrict code, const double* __restrict x,
                        const int* __restrict imageRow, const ImageBox bx, Screen& out) {
  const int m = static_cast<int>(count);
  for (int l = 0; l < m; ++l) {
    const std::size_t k = k0 + static_cast<std::size_t>(l);
    const std::size_t ii = row[k], jj = nbr[k];
    const std::size_t i = 3 * ii, j = 3 * jj;
    const std::uint32_t c = code[k];
    const int my = imageY(c), mx = imageX(c) + my * bx.offsetTurns, mz = imageZ(c);
    const double dx = x[j] - x[i] + (mx * bx.Lx + my * bx.offset);
    const double dy = x[j + 1] - x[i + 1] + my * bx.Ly;
    const double dz = x[j + 2] - x[i + 2] + mz * bx.Lz;
    const double d2 = dx * dx + dy * dy + dz * dz;
    out.dx[l] = dx, out.dy[l] = dy, out.dz[l] = dz, out.d2[l] = d2;
    out.images[l] = -(my + imageRow[jj] - imageRow[ii]);
    out.touching[l] = d2 < rs2[k] ? 1.0 : 0.0;
  }
}

}  // namespace

void SpherePairs::visitRows(std::size_t rowBegin, std::size_t rowEnd, const Particles& p, const LeesEdwardsBox& box,
                            const PairListView& list, double dt, Vec3* F, Vec3* T, ContactStatistics& s,
                            ThreadStatistics&) {
  const std::uint32_t* offsets = list.offsets;
  const std::uint32_t* nbr = list.neighbors;
  const PairData* pd = pairs_.data();
  const HertzMindlinContact::LaneParams lp = law_.laneParams();
  ContactHistory& hist = history_;
  double sliding = 0.0;
  const Vec3* v = p.v.data();
  const Vec3* w = p.omega.data();
  const double* r = p.radius.data();
  const std::uint64_t* id = p.id.data();
  const Vec3 L = box.lengths();
  Batch b;
  std::size_t count = 0;

  // Gather the packed contacts, run the kernel, scatter forces, torques and springs.
  auto flush = [&]() {
    for (std::size_t l = 0; l < count; ++l) {
      const std::uint32_t i = b.i[l], j = b.j[l], k = b.slot[l];
      if (!hist.active(k)) hist.touch(k, id[i], id[j]);
      const Vec3& spring = hist.state(k).spring;
      b.sx[l] = spring.x(), b.sy[l] = spring.y(), b.sz[l] = spring.z();
      double vx = v[j].x() - v[i].x();
      if (b.images[l] != 0) vx += box.velocityCorrection(b.images[l]);
      b.vx[l] = vx, b.vy[l] = v[j].y() - v[i].y(), b.vz[l] = v[j].z() - v[i].z();
      b.wIx[l] = w[i].x(), b.wIy[l] = w[i].y(), b.wIz[l] = w[i].z();
      b.wJx[l] = w[j].x(), b.wJy[l] = w[j].y(), b.wJz[l] = w[j].z();
      b.ri[l] = r[i], b.rj[l] = r[j];
      b.kn[l] = pd[k].c.kn, b.kt[l] = pd[k].c.kt, b.eta[l] = pd[k].c.eta;
    }
    contactKernel(b, count, lp, dt);
    for (std::size_t l = 0; l < count; ++l) {
      const std::uint32_t i = b.i[l], j = b.j[l];
      const Vec3 f(b.fx[l], b.fy[l], b.fz[l]);
      F[j] += f;
      F[i] -= f;
      T[i] += Vec3(b.tIx[l], b.tIy[l], b.tIz[l]);
      T[j] += Vec3(b.tJx[l], b.tJy[l], b.tJz[l]);
      hist.state(b.slot[l]).spring = Vec3(b.sx[l], b.sy[l], b.sz[l]);
      // statistics: virial d ⊗ F_j, energies, Coulomb-limited contacts, max δ
      s.virial.noalias() += Vec3(b.dx[l], b.dy[l], b.dz[l]) * f.transpose();
      sliding += b.sliding[l];
      s.maxOverlap = std::max(s.maxOverlap, b.overlap[l]);
      s.normalEnergy += b.normalEnergy[l];
      s.tangentialEnergy += b.springEnergy[l];
    }
    s.contacts += count;
    count = 0;
  };

  // The pairs of this block of rows.
  const std::size_t kBegin = rowEnd > rowBegin ? offsets[rowBegin] : 0;
  const std::size_t kEnd = rowEnd > rowBegin ? offsets[rowEnd] : 0;
  const ScreenBox sbox{L.x(), L.y(), L.z(), box.offset()};
  const ImageBox ibox{L.x(), L.y(), L.z(), box.offset(), list.offsetTurns};
  const double* xs = list.explicitImages() ? list.imagePositions->data() : p.x.data()->data();
  Screen scr;
  for (std::size_t k0 = kBegin; k0 < kEnd; k0 += Screen::kLength) {
    const std::size_t m = std::min(Screen::kLength, kEnd - k0);
    if (list.explicitImages())
      screenImagesKernel(k0, m, pairRow_.data(), nbr, pairRadiusSum2_.data(), list.imageCode, xs, list.imageRows, ibox,
                         scr);
    else
      screenKernel(k0, m, pairRow_.data(), nbr, pairRadiusSum2_.data(), xs, sbox, scr);
    // Pack the touching pairs (no branch on "touching").
    for (std::size_t l = 0; l < m; ++l) {
      const auto k = static_cast<std::uint32_t>(k0 + l);
      const bool touching = scr.touching[l] != 0.0;
      b.dx[count] = scr.dx[l], b.dy[count] = scr.dy[l], b.dz[count] = scr.dz[l], b.d2[count] = scr.d2[l];
      b.i[count] = pairRow_[k], b.j[count] = nbr[k], b.slot[count] = k;
      b.images[count] = static_cast<int>(scr.images[l]);
      count += touching ? 1u : 0u;
      if (!touching & hist.active(k)) hist.erase(k);  // separated
      if (count == Batch::kCapacity) flush();
    }
  }
  if (count > 0) flush();
  s.sliding = static_cast<std::size_t>(sliding);
}

template class ForceLoop<SpherePairs>;

}  // namespace granlc::dem
