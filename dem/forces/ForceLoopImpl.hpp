#pragma once
// The definition of ForceLoop::compute (dem/forces/ForceLoop.hpp), included by the .cpp
// of each pair visitor, which instantiates it once.
#include <cmath>

#include <fmt/format.h>
#include <omp.h>

#include "core/Error.hpp"
#include "dem/LeesEdwardsBox.hpp"
#include "dem/Particles.hpp"
#include "dem/forces/ForceLoop.hpp"

namespace granlc::dem {

template <class Pairs>
void ForceLoop<Pairs>::resizeBuffers(std::size_t n, int threads) {
  if (buffers_.size() != static_cast<std::size_t>(threads)) buffers_.resize(static_cast<std::size_t>(threads));
  for (std::size_t t = 1; t < buffers_.size(); ++t) {
    buffers_[t].force.resize(n);
    buffers_[t].torque.resize(n);
  }
}

template <class Pairs>
void ForceLoop<Pairs>::addBuffers(Particles& p) {
  if (buffers_.size() <= 1) return;
#pragma omp for schedule(static)
  for (long ii = 0; ii < static_cast<long>(p.size()); ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    for (std::size_t u = 1; u < buffers_.size(); ++u) {
      p.force[i] += buffers_[u].force[i];
      p.torque[i] += buffers_[u].torque[i];
    }
  }
}

template <class Pairs>
void ForceLoop<Pairs>::compute(Particles& p, const LeesEdwardsBox& box, const PairListView& list, double dt) {
  const std::size_t n = p.size();
  if (list.rows > n) throw InputError(std::string(Pairs::kName) + ": neighbour list has more rows than grains");
  if (!(std::isfinite(dt) && dt > 0.0)) throw ParameterError("dt", "finite and > 0", fmt::format("{}", dt));
  Pairs::checkInputs(p);
  const int threads = std::max(1, omp_get_max_threads());
  this->prepare(p, box, list, threads);
  resizeBuffers(n, threads);

#pragma omp parallel num_threads(threads)
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    ThreadBuffer& buf = buffers_[t];
    Vec3* F = t == 0 ? p.force.data() : buf.force.data();
    Vec3* T = t == 0 ? p.torque.data() : buf.torque.data();
    std::fill(F, F + n, Vec3::Zero());
    std::fill(T, T + n, Vec3::Zero());
    ContactStatistics s;
    typename Pairs::ThreadStatistics extra{};
    const std::size_t nth = static_cast<std::size_t>(threads), rows = list.rows;
    this->visitRows(rows * t / nth, rows * (t + 1) / nth, p, box, list, dt, F, T, s, extra);
    buf.stats = s;
    buf.extra = extra;
#pragma omp barrier  // every thread's buffer is complete
    addBuffers(p);
  }

  stats_ = ContactStatistics{};
  typename Pairs::ThreadStatistics total{};
  for (const ThreadBuffer& b : buffers_) {
    stats_ += b.stats;
    total += b.extra;
  }
  this->finish(total);
}

}  // namespace granlc::dem
