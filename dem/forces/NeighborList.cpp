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

int cellCoord(double x, double width, int n) {
  const int k = static_cast<int>(std::floor(x / width));
  return std::clamp(k, 0, n - 1);
}

int floorDiv(int k, int n) { return k >= 0 ? k / n : -((-k + n - 1) / n); }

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
  if (!(L.minCoeff() >= cutoff))
    throw NumericalError(fmt::format(
        "box {:.4g} x {:.4g} x {:.4g} is smaller than the neighbour cutoff {:.4g} (2 r_max + skin): every length "
        "must be >= {:.4g} (a grain would reach its own image); use more grains",
        L.x(), L.y(), L.z(), cutoff, cutoff));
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

// A cell of the stencil and the lattice vector its grains are seen through.
struct StencilCell {
  std::uint32_t cell;
  std::uint32_t code;  // packImage(M)
};

// The cells around cell c with their images: rows seen through the image below or above are
// shifted by the Lees–Edwards offset (offsetCells = offset / cell width). Each (cell, image)
// appears once: the unwrapped cell coordinates are distinct.
void stencilOf(std::uint32_t c, const CellGrid& g, double offsetCells, std::vector<StencilCell>& stencil) {
  const int nx = g.nx, ny = g.ny, nz = g.nz;
  const int cx = static_cast<int>(c % static_cast<std::uint32_t>(nx));
  const int cz = static_cast<int>((c / static_cast<std::uint32_t>(nx)) % static_cast<std::uint32_t>(nz));
  const int cy = static_cast<int>(c / static_cast<std::uint32_t>(nx * nz));
  stencil.clear();
  for (int dy = -1; dy <= 1; ++dy) {
    const int ry = cy + dy, my = floorDiv(ry, ny);
    int x0 = cx - 1, x1 = cx + 1;
    if (my < 0) {  // the partner is seen through the image below: x_j − offset
      x0 = static_cast<int>(std::floor(cx - 1 + offsetCells));
      x1 = x0 + 3;
    } else if (my > 0) {  // through the image above: x_j + offset
      x0 = static_cast<int>(std::floor(cx - 1 - offsetCells));
      x1 = x0 + 3;
    }
    const int wy = ry - my * ny;
    for (int dz = -1; dz <= 1; ++dz) {
      const int rz = cz + dz, mz = floorDiv(rz, nz), wz = rz - mz * nz;
      for (int kx = x0; kx <= x1; ++kx) {
        const int mx = floorDiv(kx, nx);
        stencil.push_back({g.index(kx - mx * nx, wy, wz), packImage(mx, my, mz)});
      }
    }
  }
}

}  // namespace

NeighborList::NeighborList(double skin) : skin_(skin) {
  if (!(skin > 0.0) || !std::isfinite(skin)) throw ParameterError("skin", "> 0", fmt::format("{}", skin));
}

void NeighborList::build(const Particles& p, const LeesEdwardsBox& box) {
  buildFrom(p.x, p.radius, p.image, box);
}

void NeighborList::buildFrom(const std::vector<Vec3>& x, const std::vector<double>& radius,
                             const std::vector<Lattice3>& image, const LeesEdwardsBox& box) {
  const std::size_t n = x.size();
  maxRadius_ = 0.0;
  for (double r : radius) maxRadius_ = std::max(maxRadius_, r);
  const Vec3& L = box.lengths();
  const double cutoff = 2.0 * maxRadius_ + skin_;
  const CellGrid grid = makeGrid(L, cutoff);
  explicit_ = L.minCoeff() < 2.0 * cutoff;
  sortIntoCells(x, grid, cellOf_, cellStart_, cellItems_);
  if (image.size() == n)
    imageAtBuild_ = image;
  else
    imageAtBuild_.assign(n, Lattice3::Zero());
  turnsAtBuild_ = box.offsetTurns();

  offsets_.assign(n + 1, 0);
  neighbors_.clear();
  codes_.clear();
  std::vector<StencilCell> stencil;
  stencil.reserve(64);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> row;  // (j, image code)
  const double offsetCells = box.offset() / grid.w.x();
  for (std::size_t i = 0; i < n; ++i) {
    stencilOf(cellOf_[i], grid, offsetCells, stencil);
    row.clear();
    for (const StencilCell& sc : stencil) {
      const int mx = imageX(sc.code), my = imageY(sc.code), mz = imageZ(sc.code);
      const Vec3 shift(mx * L.x() + my * box.offset(), my * L.y(), mz * L.z());
      for (std::uint32_t k = cellStart_[sc.cell]; k < cellStart_[sc.cell + 1]; ++k) {
        const std::uint32_t j = cellItems_[k];
        // Each pair once, in row i if i < j and i + j is odd or i > j and i + j is even:
        // every row holds about half of its grain's partners, so a static split of the
        // rows over threads is balanced (a plain j > i list gives row 0 all its partners
        // and the last row none). A grain never reaches its own image (L >= cutoff).
        if (j == i || ((j > i) != (((i + j) & 1u) == 1))) continue;
        const Vec3 d = x[j] - x[i] + shift;
        const double rc = radius[i] + radius[j] + skin_;
        if (d.squaredNorm() < rc * rc) row.emplace_back(j, sc.code);
      }
    }
    std::sort(row.begin(), row.end());
    for (const auto& [j, code] : row) {
      neighbors_.push_back(j);
      codes_.push_back(code);
    }
    offsets_[i + 1] = static_cast<std::uint32_t>(neighbors_.size());
  }
  // Image keys: K = (M_x − M_y turns, M_y, M_z) − I_j + I_i (docs/dem.md "Small boxes").
  keys_.resize(neighbors_.size());
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t k = offsets_[i]; k < offsets_[i + 1]; ++k) {
      const std::uint32_t c = codes_[k];
      keys_[k] = Lattice3(imageX(c) - imageY(c) * turnsAtBuild_, imageY(c), imageZ(c)) -
                 imageAtBuild_[neighbors_[k]] + imageAtBuild_[i];
    }

  xAtBuild_ = x;
  lengthsAtBuild_ = L;
  offsetAtBuild_ = box.offset();
  shiftAtBuild_ = box.shift();
  shearRateAtBuild_ = box.shearRate();
  ++version_;
}

PairListView NeighborList::view(const Particles& p, const LeesEdwardsBox& box) {
  PairListView v;
  v.offsets = offsets_.data();
  v.neighbors = neighbors_.data();
  v.rows = offsets_.empty() ? 0 : offsets_.size() - 1;
  v.pairs = neighbors_.size();
  v.version = version_;
  v.imageKey = keys_.data();
  if (!explicit_) return v;
  const std::size_t n = p.size();
  if (n != imageAtBuild_.size()) throw InputError("neighbour list: the grain count changed since the build");
  // c_i = (J_x + J_y turns, J_y, J_z), J = I − I_build: the wraps since the build in the
  // frame of the current offset; X_i = x_i + Λ(c_i).
  const std::int64_t turns = box.offsetTurns();
  const Vec3& L = box.lengths();
  stepX_.resize(n);
  stepRow_.resize(n);
  const bool flags = p.image.size() == n;
  for (std::size_t i = 0; i < n; ++i) {
    const Lattice3 J = flags ? Lattice3(p.image[i] - imageAtBuild_[i]) : Lattice3(-imageAtBuild_[i]);
    const double cx = static_cast<double>(J.x() + J.y() * turns);
    const double cy = static_cast<double>(J.y()), cz = static_cast<double>(J.z());
    stepX_[i] = p.x[i] + Vec3(cx * L.x() + cy * box.offset(), cy * L.y(), cz * L.z());
    stepRow_[i] = static_cast<int>(J.y());
  }
  v.imageCode = codes_.data();
  v.imagePositions = stepX_.data();
  v.imageRows = stepRow_.data();
  v.offsetTurns = static_cast<int>(turns - turnsAtBuild_);
  return v;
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
  s.image = imageAtBuild_;
  return s;
}

void NeighborList::restore(const Particles& p, const BuildState& s) {
  if (s.x.size() != p.size()) throw InputError("neighbour-list state: grain count differs from the particles");
  LeesEdwardsBox box(s.lengths, s.shearRate, s.offset);
  box.setShift(s.shift);
  buildFrom(s.x, p.radius, s.image, box);
  offsetAtBuild_ = s.offset;  // exactly as stored (the box constructor reduces modulo Lx)
  version_ = s.version;
}

}  // namespace granlc::dem
