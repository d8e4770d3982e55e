#include "dem/forces/NeighborList.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "core/Error.hpp"
#include "dem/integrate/AffineMotion.hpp"
#include "dem/LeesEdwardsBox.hpp"
#include "dem/Particles.hpp"

namespace granlc::dem {

namespace {

int wrapIndex(int k, int n) {
  k %= n;
  return k < 0 ? k + n : k;
}

int cellCoord(double x, double width, int n) {
  const int k = static_cast<int>(std::floor(x / width));
  return std::clamp(k, 0, n - 1);
}

// The cell grid: cells at least `cutoff` wide in every direction.
struct CellGrid {
  int nx, ny, nz;
  Vec3 w;  // cell widths
  std::size_t count() const {
    return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) * static_cast<std::size_t>(nz);
  }
  std::uint32_t index(int cx, int cy, int cz) const { return static_cast<std::uint32_t>((cy * nz + cz) * nx + cx); }
};

CellGrid makeGrid(const Vec3& L, double cutoff) {
  if (L.minCoeff() < 2.0 * cutoff)
    throw InputError(fmt::format(
        "box {:.4g} x {:.4g} x {:.4g} is too small for the neighbour cutoff {:.4g} (2 r_max + skin): "
        "every length must be >= {:.4g}; use more grains or a smaller skin",
        L.x(), L.y(), L.z(), cutoff, 2.0 * cutoff));
  CellGrid g;
  g.nx = std::max(1, static_cast<int>(std::floor(L.x() / cutoff)));
  g.ny = std::max(1, static_cast<int>(std::floor(L.y() / cutoff)));
  g.nz = std::max(1, static_cast<int>(std::floor(L.z() / cutoff)));
  g.w = Vec3(L.x() / g.nx, L.y() / g.ny, L.z() / g.nz);
  return g;
}

// Counting sort of the grains into cells (grain order kept inside a cell): the cell of every
// grain, the start of every cell's run in `items` (one past the end at [count]), the runs.
void sortIntoCells(const std::vector<Vec3>& x, const CellGrid& g, std::vector<std::uint32_t>& cellOf,
                   std::vector<std::uint32_t>& start, std::vector<std::uint32_t>& items) {
  const std::size_t n = x.size(), ncell = g.count();
  cellOf.assign(n, 0);
  start.assign(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t c = g.index(cellCoord(x[i].x(), g.w.x(), g.nx), cellCoord(x[i].y(), g.w.y(), g.ny),
                                    cellCoord(x[i].z(), g.w.z(), g.nz));
    cellOf[i] = c;
    ++start[c + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) start[c + 1] += start[c];
  items.assign(n, 0);
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < n; ++i) items[fill[cellOf[i]]++] = static_cast<std::uint32_t>(i);
}

// The cells around cell c (sorted, each once), with the Lees–Edwards shift of the rows seen
// through the images below and above (offsetCells = box offset / cell width).
void stencilOf(std::uint32_t c, const CellGrid& g, double offsetCells, std::vector<std::uint32_t>& stencil) {
  const int nx = g.nx, ny = g.ny, nz = g.nz;
  const int cx = static_cast<int>(c % static_cast<std::uint32_t>(nx));
  const int cz = static_cast<int>((c / static_cast<std::uint32_t>(nx)) % static_cast<std::uint32_t>(nz));
  const int cy = static_cast<int>(c / static_cast<std::uint32_t>(nx * nz));
  stencil.clear();
  for (int dy = -1; dy <= 1; ++dy) {
    const int ry = cy + dy;
    int x0 = cx - 1, x1 = cx + 1;
    if (ry < 0) {  // the partner is seen through the image below: x_j − offset
      x0 = static_cast<int>(std::floor(cx - 1 + offsetCells));
      x1 = x0 + 3;
    } else if (ry >= ny) {  // through the image above: x_j + offset
      x0 = static_cast<int>(std::floor(cx - 1 - offsetCells));
      x1 = x0 + 3;
    }
    const int wy = wrapIndex(ry, ny);
    for (int dz = -1; dz <= 1; ++dz) {
      const int wz = wrapIndex(cz + dz, nz);
      for (int kx = x0; kx <= x1; ++kx) stencil.push_back(g.index(wrapIndex(kx, nx), wy, wz));
    }
  }
  std::sort(stencil.begin(), stencil.end());
  stencil.erase(std::unique(stencil.begin(), stencil.end()), stencil.end());
}

}  // namespace

NeighborList::NeighborList(double skin) : skin_(skin) {
  if (!(skin > 0.0) || !std::isfinite(skin)) throw ParameterError("skin", "> 0", fmt::format("{}", skin));
}

void NeighborList::build(const Particles& p, const LeesEdwardsBox& box) { buildFrom(p.x, p.radius, box); }

void NeighborList::buildFrom(const std::vector<Vec3>& x, const std::vector<double>& radius,
                             const LeesEdwardsBox& box) {
  const std::size_t n = x.size();
  maxRadius_ = 0.0;
  for (double r : radius) maxRadius_ = std::max(maxRadius_, r);
  const Vec3& L = box.lengths();
  const CellGrid grid = makeGrid(L, 2.0 * maxRadius_ + skin_);
  sortIntoCells(x, grid, cellOf_, cellStart_, cellItems_);

  offsets_.assign(n + 1, 0);
  neighbors_.clear();
  std::vector<std::uint32_t> stencil;
  stencil.reserve(64);
  const double offsetCells = box.offset() / grid.w.x();
  for (std::size_t i = 0; i < n; ++i) {
    stencilOf(cellOf_[i], grid, offsetCells, stencil);
    const std::size_t rowStart = neighbors_.size();
    for (std::uint32_t cell : stencil) {
      for (std::uint32_t k = cellStart_[cell]; k < cellStart_[cell + 1]; ++k) {
        const std::uint32_t j = cellItems_[k];
        // Each pair once, in row i if i < j and i + j is odd or i > j and i + j is even:
        // every row holds about half of its grain's partners, so a static split of the
        // rows over threads is balanced (a plain j > i list gives row 0 all its partners
        // and the last row none).
        if (j == i || ((j > i) != (((i + j) & 1u) == 1))) continue;
        Vec3 d = x[j] - x[i];
        box.minimumImage(d);
        const double rc = radius[i] + radius[j] + skin_;
        if (d.squaredNorm() < rc * rc) neighbors_.push_back(j);
      }
    }
    std::sort(neighbors_.begin() + static_cast<std::ptrdiff_t>(rowStart), neighbors_.end());
    offsets_[i + 1] = static_cast<std::uint32_t>(neighbors_.size());
  }

  xAtBuild_ = x;
  lengthsAtBuild_ = L;
  offsetAtBuild_ = box.offset();
  shiftAtBuild_ = box.shift();
  shearRateAtBuild_ = box.shearRate();
  ++version_;
}

bool NeighborList::needsRebuild(const Particles& p, const LeesEdwardsBox& box) const {
  const std::size_t n = p.size();
  if (offsets_.empty() || xAtBuild_.size() != n) return true;
  const AffineMotion motion(lengthsAtBuild_, shiftAtBuild_, box);
  const double budget = skin_ - motion.strain() * (2.0 * maxRadius_ + skin_);  // allowed 2 max|u|
  if (budget <= 0.0) return true;
  const double limit2 = 0.25 * budget * budget;
  const long nn = static_cast<long>(n);
  bool moved = false;
#pragma omp parallel for schedule(static) reduction(|| : moved) if (nn > 512)
  for (long ii = 0; ii < nn; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    moved = moved || motion.peculiar(p.x[i], xAtBuild_[i]).squaredNorm() > limit2;
  }
  return moved;
}

NeighborList::BuildState NeighborList::buildState() const {
  BuildState s;
  s.x = xAtBuild_;
  s.lengths = lengthsAtBuild_;
  s.offset = offsetAtBuild_;
  s.shift = shiftAtBuild_;
  s.shearRate = shearRateAtBuild_;
  s.version = version_;
  return s;
}

void NeighborList::restore(const Particles& p, const BuildState& s) {
  if (s.x.size() != p.size()) throw InputError("neighbour-list state: grain count differs from the particles");
  LeesEdwardsBox box(s.lengths, s.shearRate, s.offset);
  box.setShift(s.shift);
  buildFrom(s.x, p.radius, box);
  offsetAtBuild_ = s.offset;  // exactly as stored (the box constructor reduces modulo Lx)
  version_ = s.version;
}

}  // namespace granlc::dem
