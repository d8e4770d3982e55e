#include "dem/setup/Insertion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "core/Error.hpp"
#include "dem/setup/GrainGenerator.hpp"
#include "dem/forces/NeighborList.hpp"

namespace granlc::dem {

Vec3 Insertion::boxForPackingFraction(const Particles& p, double phi) {
  const double volume = GrainGenerator::solidVolume(p) / phi;
  const double aspect = 2.0 * std::numbers::sqrt2;
  const double lx = std::cbrt(volume / aspect);
  return Vec3(lx, aspect * lx, lx);
}

Vec3 Insertion::boxForBoundingPackingFraction(const Particles& p, double phi) {
  double v = 0.0;
  for (double r : p.radius) v += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double aspect = 2.0 * std::numbers::sqrt2;
  const double lx = std::cbrt(v / phi / aspect);
  return Vec3(lx, aspect * lx, lx);
}

void Insertion::random(Particles& p, const LeesEdwardsBox& box, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Vec3& L = box.lengths();
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.x[i] = Vec3(u(rng) * L.x(), u(rng) * L.y(), u(rng) * L.z());
    p.v[i].setZero();
    p.omega[i].setZero();
  }
}

void Insertion::sequential(Particles& p, const LeesEdwardsBox& box, std::mt19937_64& rng,
                           std::size_t maxAttempts) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Vec3& L = box.lengths();
  double rmax = 0.0;
  for (double r : p.radius) rmax = std::max(rmax, r);
  // A simple cell grid of side >= 2 r_max: a candidate only meets grains in 27 cells.
  const int nx = std::max(1, static_cast<int>(L.x() / (2.0 * rmax)));
  const int ny = std::max(1, static_cast<int>(L.y() / (2.0 * rmax)));
  const int nz = std::max(1, static_cast<int>(L.z() / (2.0 * rmax)));
  std::vector<std::vector<std::size_t>> cells(static_cast<std::size_t>(nx * ny * nz));
  auto coord = [](double x, double len, int n) { return std::clamp(static_cast<int>(x / len * n), 0, n - 1); };
  auto wrapc = [](int k, int n) { return ((k % n) + n) % n; };
  const double solid = GrainGenerator::solidVolume(p);
  double placedVolume = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    bool placed = false;
    for (std::size_t attempt = 0; attempt < maxAttempts && !placed; ++attempt) {
      const Vec3 x(u(rng) * L.x(), u(rng) * L.y(), u(rng) * L.z());
      const int cx = coord(x.x(), L.x(), nx), cy = coord(x.y(), L.y(), ny), cz = coord(x.z(), L.z(), nz);
      bool free = true;
      // y neighbours across the LE boundary: search every x cell of the wrapped rows.
      for (int dy = -1; dy <= 1 && free; ++dy) {
        const int ry = cy + dy;
        const bool across = ry < 0 || ry >= ny;
        const int wy = wrapc(ry, ny);
        for (int dz = -1; dz <= 1 && free; ++dz) {
          const int wz = wrapc(cz + dz, nz);
          const int x0 = across ? 0 : cx - 1, x1 = across ? nx - 1 : cx + 1;
          for (int kx = x0; kx <= x1 && free; ++kx) {
            for (std::size_t j : cells[static_cast<std::size_t>((wy * nz + wz) * nx + wrapc(kx, nx))]) {
              Vec3 d = p.x[j] - x;
              box.minimumImage(d);
              const double rc = p.radius[i] + p.radius[j];
              if (d.squaredNorm() < rc * rc) {
                free = false;
                break;
              }
            }
          }
        }
      }
      if (free) {
        p.x[i] = x;
        cells[static_cast<std::size_t>((cy * nz + cz) * nx + cx)].push_back(i);
        placed = true;
      }
    }
    if (!placed) {
      throw ParameterError(
          "phi-insert",
          fmt::format("a packing fraction that random sequential insertion reaches (it stalled at "
                      "phi = {:.3f} after {} attempts for grain {} of {}; use a lower phi-insert or "
                      "insertion = random)",
                      placedVolume / box.volume(), maxAttempts, i + 1, p.size()),
          fmt::format("{:.4g}", solid / box.volume()));
    }
    placedVolume += 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[i], 3);
    p.v[i].setZero();
    p.omega[i].setZero();
  }
}

Insertion::RelaxResult Insertion::relaxOverlaps(Particles& p, const LeesEdwardsBox& box, double tolerance,
                                                std::size_t maxIterations) {
  RelaxResult res;
  double rmax = 0.0;
  for (double r : p.radius) rmax = std::max(rmax, r);
  NeighborList list(0.5 * rmax);
  std::vector<Vec3> shift(p.size());
  std::vector<Vec3> dummyV(p.size(), Vec3::Zero());
  const double cap = 0.05;
  const double margin = 0.1 * tolerance;
  for (res.iterations = 0; res.iterations < maxIterations; ++res.iterations) {
    if (list.needsRebuild(p, box)) list.build(p, box);
    std::fill(shift.begin(), shift.end(), Vec3::Zero());
    double worst = 0.0;
    const auto& off = list.offsets();
    const auto& nb = list.neighbors();
    for (std::size_t i = 0; i < p.size(); ++i) {
      for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
        const std::size_t j = nb[k];
        Vec3 d = p.x[j] - p.x[i];
        box.minimumImage(d);
        const double dist = d.norm();
        const double overlap = p.radius[i] + p.radius[j] - dist;
        if (overlap <= 0.0) continue;
        worst = std::max(worst, overlap);
        const Vec3 n = dist > 0.0 ? Vec3(d / dist) : Vec3::UnitX();
        const Vec3 push = (0.4 * (overlap + margin)) * n;
        shift[i] -= push;
        shift[j] += push;
      }
    }
    res.maxOverlap = worst;
    if (worst < tolerance) {
      res.converged = true;
      break;
    }
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double len = shift[i].norm();
      if (len > cap) shift[i] *= cap / len;
      p.x[i] += shift[i];
      box.wrap(p.x[i], dummyV[i]);
    }
  }
  return res;
}

}  // namespace granlc::dem
