#include "dem/io/LammpsDumpWriter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <numeric>

#include <fmt/format.h>

#include "core/Error.hpp"
#include "dem/LeesEdwardsBox.hpp"
#include "dem/Particles.hpp"

namespace granlc::dem {
namespace {

void writeAll(const std::string& path, const char* mode, const fmt::memory_buffer& buf) {
  std::FILE* f = std::fopen(path.c_str(), mode);
  if (!f) throw InputError(fmt::format("dump: cannot open '{}' for writing", path));
  const std::size_t n = std::fwrite(buf.data(), 1, buf.size(), f);
  const int closed = std::fclose(f);
  if (n != buf.size() || closed != 0) throw InputError(fmt::format("dump: cannot write '{}'", path));
}

}  // namespace

LammpsDumpWriter::LammpsDumpWriter(std::string path, bool append) : path_(std::move(path)) {
  if (path_.empty()) throw InputError("dump: the file name is empty");
  fmt::memory_buffer empty;
  writeAll(path_, append ? "ab" : "wb", empty);
}

double LammpsDumpWriter::tilt(const LeesEdwardsBox& box) {
  const double Lx = box.lengths().x();
  double t = std::fmod(box.offset(), Lx);
  if (t < 0.0) t += Lx;
  if (t >= 0.5 * Lx) t -= Lx;
  return t;
}

void LammpsDumpWriter::writeFrame(std::int64_t step, double time, const Particles& p,
                                  const LeesEdwardsBox& box, const std::vector<int>& types) {
  const std::size_t n = p.size();
  if (!types.empty() && types.size() != n)
    throw InputError(fmt::format("dump: {} types given for {} grains", types.size(), n));
  const Vec3& L = box.lengths();
  const double xy = tilt(box);

  order_.resize(n);
  std::iota(order_.begin(), order_.end(), std::size_t{0});
  std::sort(order_.begin(), order_.end(), [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });

  fmt::memory_buffer out;
  auto it = std::back_inserter(out);
  fmt::format_to(it, "ITEM: TIME\n{:.17g}\nITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n{}\n", time, step, n);
  fmt::format_to(it, "ITEM: BOX BOUNDS xy xz yz pp pp pp\n{:.17g} {:.17g} {:.17g}\n{:.17g} {:.17g} 0\n{:.17g} {:.17g} 0\n",
                 std::min(0.0, xy), L.x() + std::max(0.0, xy), xy, 0.0, L.y(), 0.0, L.z());
  fmt::format_to(it, "ITEM: ATOMS id type x y z quatw quati quatj quatk shapex shapey shapez vx vy vz omegax omegay omegaz\n");
  for (const std::size_t i : order_) {
    const Vec3& x = p.x[i];
    // into the tilted cell at this height: x' ∈ [left, left + Lx)
    const double left = xy * x.y() / L.y();
    double xs = x.x() - left;
    xs -= std::floor(xs / L.x()) * L.x();
    if (xs >= L.x()) xs -= L.x();
    xs += left;
    const Quat& q = p.q[i];
    const Vec3 shape = 2.0 * p.semiAxes[i];
    const Vec3& v = p.v[i];
    const Vec3& w = p.omega[i];
    fmt::format_to(it, "{} {} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n",
                   p.id[i], types.empty() ? 1 : types[i], xs, x.y(), x.z(), q.w(), q.x(), q.y(), q.z(),
                   shape.x(), shape.y(), shape.z(), v.x(), v.y(), v.z(), w.x(), w.y(), w.z());
  }
  writeAll(path_, "ab", out);
  ++frames_;
}

}  // namespace granlc::dem
